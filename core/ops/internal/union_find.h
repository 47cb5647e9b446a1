#pragma once
// Disjoint sets over 0..n-1 whose root is always the smallest member (so numbering regions by
// root follows the order of their first triangle: deterministic, as the Booleans' reports need;
// boost::disjoint_sets picks roots by rank instead). Path halving; O(alpha(n)) amortized.
#include <algorithm>
#include <numeric>
#include <vector>

namespace shellforge::boolean_internal {

struct UnionFind {
    std::vector<int> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[std::size_t(x)] != x)
            x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
        return x;
    }
    void join(int a, int b) {
        a = find(a), b = find(b);
        if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
    }
};

}  // namespace shellforge::boolean_internal
