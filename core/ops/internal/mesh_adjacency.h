#pragma once
// Edge adjacency of a triangle mesh without a hash map: the corners at each point (compressed
// rows) and, per half-edge, the triangle across it. Built once by the Boolean and read by its
// quality pass and its closedness and component counts. Not a public API.
#include <array>
#include <cstdint>
#include <numeric>
#include <vector>

#include "mesh/facet_mesh.h"

namespace shellforge::boolean_internal {

// The corners at each point (compressed rows), with the corner's two neighbours in the
// triangle, so that finding the triangles on an edge reads one short contiguous row and never
// the triangle array. O(n) to build for n triangles; never throws but std::bad_alloc.
struct PointCorners {
    struct Corner {
        int corner;      // 3 t + k: corner k of triangle t
        int next, prev;  // the points at corners k + 1 and k + 2
    };
    std::vector<int> offset;
    std::vector<Corner> corners;
    PointCorners() = default;
    explicit PointCorners(const FacetMesh& m) : offset(m.points.size() + 1, 0) {
        for (const auto& t : m.triangles)
            for (int v : t) ++offset[std::size_t(v) + 1];
        std::partial_sum(offset.begin(), offset.end(), offset.begin());
        corners.resize(std::size_t(offset.back()));
        std::vector<int> fill(offset.begin(), offset.end() - 1);
        for (std::size_t t = 0; t < m.triangles.size(); ++t) {
            const auto& f = m.triangles[t];
            for (int k = 0; k < 3; ++k)
                corners[std::size_t(fill[std::size_t(f[std::size_t(k)])]++)] = Corner{
                    int(3 * t) + k, f[std::size_t((k + 1) % 3)], f[std::size_t((k + 2) % 3)]};
        }
    }
};

// Per half-edge 3 t + k (from corner k to k + 1 of triangle t): the other triangle on that edge
// when exactly two triangles have it, else -1; and whether the two run it in opposite
// directions. Each edge with two triangles is looked up once, from its first half-edge. The
// point corners it was found with are kept (the quality pass reads the triangles at a point).
struct EdgeMates {
    PointCorners pointCorners;
    std::vector<int> mate;
    std::vector<std::uint8_t> opposite;
};

// EdgeMates of `m`. O(n) for n triangles of bounded point degree; never throws but
// std::bad_alloc. Precondition: every index < m.points.size().
inline EdgeMates edgeMates(const FacetMesh& m) {
    EdgeMates out;
    out.pointCorners = PointCorners(m);
    const PointCorners& pc = out.pointCorners;
    out.mate.assign(3 * m.triangles.size(), -2);  // -2: not looked up yet
    out.opposite.assign(3 * m.triangles.size(), 0);
    for (std::size_t h = 0; h < out.mate.size(); ++h) {
        if (out.mate[h] != -2) continue;
        const auto& f = m.triangles[h / 3];
        const int u = f[h % 3], v = f[(h % 3 + 1) % 3];
        int count = 0, otherHalf = -1;
        bool reversed = false;
        for (int i = pc.offset[std::size_t(u)]; i < pc.offset[std::size_t(u) + 1]; ++i) {
            const PointCorners::Corner& c = pc.corners[std::size_t(i)];
            if (c.corner / 3 == int(h / 3)) continue;
            if (c.next == v) ++count, otherHalf = c.corner, reversed = false;  // u -> v as well
            if (c.prev == v) {  // v -> u: the half-edge from corner k + 2
                ++count, reversed = true;
                otherHalf = c.corner - c.corner % 3 + (c.corner % 3 + 2) % 3;
            }
        }
        if (count == 1) {
            out.mate[h] = otherHalf / 3;
            out.mate[std::size_t(otherHalf)] = int(h / 3);
            out.opposite[h] = out.opposite[std::size_t(otherHalf)] = reversed;
        } else {
            out.mate[h] = -1;
        }
    }
    return out;
}

}  // namespace shellforge::boolean_internal
