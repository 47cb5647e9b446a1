#pragma once
// The interactive faceted Boolean: operand b dragged (moved by a rigid motion) and a op b
// recomputed at each step. What does not change between steps is built once, in the
// constructor, and kept live:
//   - a bounding-volume hierarchy of each operand's triangles (topology fixed; b's boxes are
//     refitted to the moved points each step, O(n), instead of sorting and packing again);
//   - each operand's edge adjacency (which triangle is across each edge), so that regions are
//     found by joining untouched triangles through it and only the split triangles' edges are
//     matched anew (no per-step point-to-corner table over the whole mesh).
// Candidate triangle pairs come from one simultaneous descent of both hierarchies. Everything
// else (exact pair tests, re-triangulation, selection) is booleanMeshes' own code. Winding
// numbers for classification descend the same hierarchies: nodes far from the sample count
// by their vector area (a dipole), with a guaranteed bound on the error; when the bound does
// not decide the side (a sample near 0.5, as on an open shell), the exact sum over all
// triangles does, as booleanMeshes computes it. So a step gives what
// booleanMeshes(a, moved(b)) gives: the same kept triangles and volume; only the numbering of
// the new points and the order of the triangles may differ.
#include <array>
#include <string>
#include <vector>

#include "mesh/facet_mesh.h"
#include "ops/mesh_boolean.h"

namespace shellforge {

// p -> rotation p + translation. Any linear part is accepted (the live indexes only refit
// boxes); a rotation keeps them as tight as when built.
struct RigidMotion {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Vec3 translation = Vec3::Zero();
    Vec3 operator()(const Vec3& p) const { return rotation * p + translation; }
};

// `mesh` with every point moved by `motion` (same triangles). This is the arithmetic
// LiveBoolean::apply uses, so booleanMeshes(a, movedMesh(b, m)) is its from-scratch equal.
// Never throws (non-finite motions give non-finite points, which the Boolean rejects). O(n).
FacetMesh movedMesh(const FacetMesh& mesh, const RigidMotion& motion);

class LiveBoolean {
public:
    // Keeps copies of a and b (b in its own frame, the frame the motions of apply() start
    // from) and builds their indexes. Throws BooleanError as booleanMeshes does for a
    // non-finite coordinate or an index out of range; a failed construction leaves nothing.
    // Time: O(n log n) in the faces of both.
    LiveBoolean(FacetMesh a, FacetMesh b, std::array<std::string, 2> names = {"a", "b"});

    // a op movedMesh(b, motionB): the result booleanMeshes would give for it (see the file
    // comment), with times.index the refit and descent. Throws BooleanError as booleanMeshes
    // does (a non-finite moved point, a split triangle that cannot be re-triangulated); the
    // object stays usable for the next motion. Time: O(n) for the refit, the moved copy and
    // the linear passes of the selection, plus O(candidate pairs) for the descent and the
    // local work of booleanMeshes around the intersection; classification is
    // O(regions x faces) as in booleanMeshes.
    // With `pass` Preview the quality pass (remeshPlanarPatches) is skipped: the imprint's
    // triangles as they are, slivers included (result.quality all zero), for the steps of a
    // drag; the same kept surface and volume (up to rounding), closed and manifold when the
    // full result is. Final gives booleanMeshes' result exactly as above.
    enum class Pass { Final, Preview };
    BooleanResult apply(BooleanOperation op, const RigidMotion& motionB, Pass pass = Pass::Final);

    const FacetMesh& a() const { return m_a; }
    const FacetMesh& b() const { return m_b; }  // in its own frame

    // What each operand keeps between steps, for its own use and for tests.
    struct Hierarchy {
        struct Node {
            Vec3 lo, hi;
            int first = 0, count = 0;  // leaf: triangles order[first, first + count)
            int left = -1, right = -1;   // inner node: children (indices above this node's)
        };
        std::vector<Node> nodes;  // nodes[0] is the root; empty for a mesh without triangles
        std::vector<int> order;   // triangle indices, leaf by leaf
        std::vector<Vec3> triLo, triHi;  // per position in order: the triangle's box
        // Per node, for winding numbers far from it: the sum of its triangles' vector areas
        // (normal times area) and of their areas.
        std::vector<Vec3> vectorArea;
        std::vector<double> area;
    };
    struct Adjacency {
        // Per half-edge 3 t + k (corner k to k + 1): the half-edge 3 s + j running the same
        // edge in the other triangle when exactly two triangles have the edge, else -1.
        std::vector<int> mateHalfEdge;
        bool closed = false;       // every edge: two triangles, opposite directions
        bool nonManifold = false;  // some edge has three or more triangles
    };

private:
    FacetMesh m_a, m_b, m_movedB;
    std::array<std::string, 2> m_names;
    Hierarchy m_treeA, m_treeB;  // m_treeB's boxes: those of the last moved b
    Adjacency m_adjA, m_adjB;
    std::vector<int> m_weldB;    // of the last step: b's points in the shared point table
};

}  // namespace shellforge
