#pragma once
// Edge and vertex structure of an indexed triangle set, for the facet repair: neighbours across
// edges, orientation by components, non-manifold vertices and boundary loops. Flat arrays (a
// few tens of bytes per face), no per-face allocation. Triangles are assumed free of repeated
// vertices and duplicates (the repair removes them first).
#include <array>
#include <functional>
#include <vector>

#include "geometry/types.h"

namespace shellforge::internal {

using Triangle = std::array<int, 3>;

constexpr int kBoundaryEdge = -1;     // across[f][i]: the edge has no other face
constexpr int kNonManifoldEdge = -2;  // across[f][i]: the edge has three faces or more

struct FacetTopology {
    std::vector<int> starOffsets, starFaces;  // faces around each vertex, ascending
    // Per face f and edge i (corner i to corner i+1): the one other face, or one of the above.
    std::vector<std::array<int, 3>> across;
    struct Edge {
        int a, b, face;  // vertices and the lowest face using it
    };
    std::vector<Edge> nonManifoldEdges;  // each once, ordered by their lowest face

    // Calls f(face) for each face using the edge a b (vertex indices).
    template <class F>
    void forEachFaceOfEdge(const std::vector<Triangle>& triangles, int a, int b, F&& f) const {
        for (int k = starOffsets[a]; k < starOffsets[a + 1]; ++k) {
            const Triangle& t = triangles[starFaces[k]];
            if (t[0] == b || t[1] == b || t[2] == b) f(starFaces[k]);
        }
    }
};

// O(n) in the faces times the usual number of faces at a vertex.
FacetTopology buildTopology(const std::vector<Triangle>& triangles, int vertexCount);

struct OrientationSummary {
    std::vector<int> component;  // per face: faces connected through manifold edges
    int components = 0;
    int facesFlipped = 0;
    int nonOrientableComponents = 0;
    int openComponents = 0;     // some edge not used by exactly two of the component's faces
    double closedVolume = 0.0;  // signed volume summed over the closed orientable components
};

// Orients each component consistently from its lowest face (breadth-first), then turns closed
// orientable components outward (positive volume measured from `reference`) and open ones to the
// orientation of most of their faces. Updates `triangles` and topology.across in place.
OrientationSummary orientComponents(std::vector<Triangle>& triangles, FacetTopology& topology,
                                    const std::vector<Vec3>& points, const Vec3& reference);

// Calls onDefect(vertex, a face at it) for each vertex whose faces form more than one group
// connected through the edges at the vertex. Returns their number.
int findNonManifoldVertices(const std::vector<Triangle>& triangles, const FacetTopology& topology,
                            const std::function<void(int, int)>& onDefect);

struct BoundarySummary {
    int edges = 0;
    int loops =
        0;  // closed chains (an open chain, possible next to non-manifold edges, counts too)
};

// Boundary edges chained into loops: from each unused edge in face order, a walk that takes at
// each vertex its lowest unused boundary edge until it is back at its start. O(boundary edges).
BoundarySummary findBoundaryLoops(const std::vector<Triangle>& triangles,
                                  const FacetTopology& topology, int vertexCount);

}  // namespace shellforge::internal
