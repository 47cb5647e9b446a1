#pragma once
// What flattenSurfaces (model/document.h) and the FE assembly (model/fe_assembly.h) share: the
// kept faces of the named surfaces, their vertices numbered as one node list with the nodes of
// different surfaces that meet merged, and a group per kept region. One implementation, so
// that a Tri3 deck and an exported mesh have the same nodes, node order and groups.
#include <string>
#include <unordered_map>
#include <vector>

#include "model/document.h"

namespace shellforge::detail {

// Points bucketed by a grid of cell size 4 x mergeDistance, each with an id and the surface
// that owns it; find() gives the first one of another surface within mergeDistance.
class PointBuckets {
public:
    explicit PointBuckets(double mergeDistance);
    void insert(const Vec3& p, int id, int owner);
    // The id of a point of an owner other than `owner` within mergeDistance of p, else -1.
    // `pointOf(id)` gives a stored point's position.
    template <class PointOf>
    int find(const Vec3& p, int owner, const PointOf& pointOf) const;

private:
    struct Key {
        long long x, y, z;
        bool operator==(const Key&) const = default;
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            return std::size_t(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
        }
    };
    Key keyOf(const Vec3& p) const;

    double m_distance, m_cell;
    std::unordered_map<Key, std::vector<std::pair<int, int>>, KeyHash> m_buckets;  // id, owner
};

template <class PointOf>
int PointBuckets::find(const Vec3& p, int owner, const PointOf& pointOf) const {
    const Key k = keyOf(p);
    for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
            for (long long dz = -1; dz <= 1; ++dz) {
                auto it = m_buckets.find(Key{k.x + dx, k.y + dy, k.z + dz});
                if (it == m_buckets.end()) continue;
                for (auto [id, by] : it->second)
                    if (by != owner && (pointOf(id) - p).norm() <= m_distance) return id;
            }
    return -1;
}

struct FlatGroup {
    int surface = 0;  // index into Evaluation::surfaces
    int region = 0;    // index into that surface's regions()
    std::string name;  // "<surface>_r<id>"
};

struct FlatFace {
    int surface = 0;  // index into Evaluation::surfaces
    int face = 0;     // face index in that surface's mesh
    int group = 0;    // index into FlatSurfaces::groups
};

struct FlatSurfaces {
    std::vector<Vec3> nodes;
    std::vector<FlatGroup> groups;  // surface by surface, regions in order, removed ones left out
    std::vector<FlatFace> faces;    // surface by surface, faces in mesh order
    // vertexNode[s][v]: the node of vertex v of Evaluation::surfaces[s], -1 when it is in no
    // kept face (every surface has an entry, empty when it is left out).
    std::vector<std::vector<int>> vertexNode;
};

// Nodes are numbered in the order the faces first use them. Only vertices on boundary or
// trimming edges are merge candidates, so this is linear in size.
FlatSurfaces flattenKeptFaces(const Evaluation& evaluation, const std::vector<std::string>& names,
                              double mergeDistance);

}  // namespace shellforge::detail
