#pragma once
// A fixed-capacity open-addressing hash set of non-negative ids whose keys the caller knows how
// to hash and compare (points by coordinates, faces by vertex triples, grid cells): one
// allocation for all entries, no per-entry node, linear probing. Lookups depend only on the keys,
// never on the probe order, so results built on it are deterministic.
#include <cstdint>
#include <vector>

namespace shellforge::internal {

inline std::uint64_t mixBits(std::uint64_t x) {  // splitmix64's finalizer
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

class IdHashTable {
public:
    // Room for `maxEntries` ids at a load of at most one half.
    explicit IdHashTable(std::size_t maxEntries) {
        std::size_t capacity = 16;
        while (capacity < 2 * maxEntries) capacity *= 2;
        m_slots.assign(capacity, -1);
        m_mask = capacity - 1;
    }

    // The id already stored whose key equals this one (`same(storedId)`), else stores `id` and
    // returns it. At most maxEntries distinct ids may be stored.
    template <class Same>
    int findOrInsert(std::uint64_t hash, int id, Same&& same) {
        for (std::size_t i = mixBits(hash) & m_mask;; i = (i + 1) & m_mask) {
            if (m_slots[i] < 0) {
                m_slots[i] = id;
                return id;
            }
            if (same(m_slots[i])) return m_slots[i];
        }
    }

    // The stored id whose key equals the probe's, or -1.
    template <class Same>
    int find(std::uint64_t hash, Same&& same) const {
        for (std::size_t i = mixBits(hash) & m_mask;; i = (i + 1) & m_mask) {
            if (m_slots[i] < 0) return -1;
            if (same(m_slots[i])) return m_slots[i];
        }
    }

private:
    std::vector<int> m_slots;
    std::size_t m_mask = 0;
};

}  // namespace shellforge::internal
