#pragma once
// Stages 1 and 2 of the intersection of two meshed surfaces (Coelho, Gattass and de
// Figueiredo's intersection of parametric meshes; see README References): the points where the
// edges of each mesh cross the faces of the other, linked into curves, interpolated by cubic
// splines, resampled with spacing proportional to the local edge length and relaxed onto both
// exact surfaces. The meshes are read only.
#include <array>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/surface.h"
#include "mesh/shell_mesh.h"
#include "geometry/warning_place.h"

namespace shellforge {

// One side of the operation: a surface and its current mesh (read only), whose vertices carry
// the surface's (u,v). `name` is used in messages.
struct SurfaceMeshRef {
    std::string name;
    const Surface* surface = nullptr;
    const ShellMesh* mesh = nullptr;
};

// Where an open curve ends: on a boundary or trimming edge of one of the two meshes. If both
// meshes have such an edge there (their boundaries meet), mesh A's is given.
struct CurveEnd {
    int mesh = -1;   // 0: the curve leaves mesh A across its edge `edge`; 1: mesh B
    int edge = -1;   // edge index in that mesh
    double t = 0.0;  // position along the edge from its halfedge 0's from-vertex
};

struct CurveNode {
    Vec3 position = Vec3::Zero();  // SA(uvA), within tolerance of SB(uvB)
    Vec2 uvA = Vec2::Zero();       // continuous along the curve: unwrapped across periodic seams
    Vec2 uvB = Vec2::Zero();
};

struct IntersectionCurve {
    bool closed = false;
    // Resampled, relaxed nodes in order. Closed curves do not repeat the first node at the end.
    // Open curves start and end exactly on the edges given by `ends` (those two nodes are the
    // intersection points found on the edges, not relaxed). Nodes are spaced evenly in units of
    // options.spacing x the local edge length (the smaller of the two meshes' mean edge length
    // around each stretch): at least 3 nodes on a closed curve, 2 pieces on an open one.
    // (u,v) are continuous from node to node: the first node's periodic parameters lie in [0,1)
    // and the others follow without wrapping, so a closed curve that winds around a periodic
    // direction ends about one period away from its start (the seam is crossed once, not
    // jumped). Write (u,v) into a mesh with ShellMesh's wrapping (uvNear) as usual.
    std::vector<CurveNode> nodes;
    std::array<CurveEnd, 2> ends;
    // Faces of each mesh the curve passes through (from the linked intersection points), each
    // once: the seeds of the band to re-mesh. Where the curve runs along an edge, both faces of
    // the edge are listed.
    std::vector<int> facesA, facesB;
    double length = 0.0;  // of the polyline through the nodes
    // Of the cubic spline (Foley-Nielson) through the nodes: the curve's own length to ~1e-6
    // relative at the default spacing, where the polyline falls short by ~(h / radius)^2 / 24.
    double arcLength = 0.0;
    double maxGap = 0.0;  // max |SA(uvA) - SB(uvB)| over the nodes
};

struct IntersectionOptions {
    double tolerance = 1e-9;  // absolute, model units
    double spacing = 1.0;     // factor on the local edge length for the node spacing
};

struct IntersectionCurves {
    std::vector<IntersectionCurve> curves;  // empty if the surfaces do not meet
    std::vector<std::string> warnings;
    std::vector<WarningPlace> warningPlaces;  // where those warnings that have a point are
    int candidatePairs = 0;      // edge-face pairs tested (from the R-tree queries)
    int intersectionPoints = 0;  // distinct raw points found
    double pointsSeconds = 0.0;  // stage 1: culling, edge x surface solves, canonical points
    double curvesSeconds = 0.0;  // stage 2: segments, polylines, splines, relaxed nodes
};

// The surfaces cannot be intersected as asked. The message names both surfaces and where
// (a point), and for a too coarse mesh how many more segments would do.
class IntersectionError : public Error {
public:
    using Error::Error;
};

// A mesh too coarse for the curve's topology, with where, so that a caller can refine there
// and try again (intersectSurfaces does): per mesh (0: A, 1: B), the inner edges the curve
// crosses twice with a real excursion in between, and the faces of face pairs it passes twice.
// Indices into the meshes as they were during the call. The message is the one of the first
// place found.
class CoarseMeshError : public IntersectionError {
public:
    CoarseMeshError(const std::string& what, std::array<std::vector<int>, 2> edgesCrossedTwice,
                    std::array<std::vector<int>, 2> facesPassedTwice)
        : IntersectionError(what), edges(std::move(edgesCrossedTwice)),
          faces(std::move(facesPassedTwice)) {}
    std::array<std::vector<int>, 2> edges, faces;
};

// The intersection curves of a and b. Surfaces that do not meet, or only touch at isolated
// points, give no curve and a warning. Points where the curve passes exactly through a mesh
// vertex or along a mesh edge are found once, not zero or two times.
// Throws IntersectionError (naming both surfaces and a point near the trouble) for a missing
// surface or mesh, coincident or overlapping surfaces, tangency with no transversal curve,
// meshes too coarse for the curve's topology, and a spacing so small that a curve would take
// more than 4096 nodes per mesh edge it crosses (the bound on a curve's size, so that no input
// grows it without end); nothing is changed, so nothing is left to undo.
// The meshes are read from a second thread too when they are large: no one may edit them
// during the call.
//
// What is accepted and refused, precisely:
// - Too coarse (CoarseMeshError, listing every such place): an inner edge crossed twice is refused only if the curve strays beyond the
//   edge between the two crossings by more than 5% of their distance (the message names the
//   mesh, the edge length, where, and about how many times more segments); a shallower double
//   crossing - the curve running nearly along an edge, which happens at any resolution - is
//   accepted. Boundary and trimming edges may be crossed any number of times.
// - Two passes through one pair of faces (fA, fB) - the curve leaving and re-entering, or two
//   curves through the same face pair - are refused. A face of one mesh crossed by two curves
//   that lie in different faces of the other mesh is accepted: the curves are told apart.
// - Curves that touch or branch (a point joined to three or more others), or a curve that
//   stops inside both meshes, are refused naming the point (tangency or too coarse).
// - A closed curve that crosses no edge of either mesh (inside one face of each) cannot be
//   seen; one inside a single face of one mesh is found from the other mesh's edges.
// - Tangential contact (parallel normals) beside transversal curves only adds a warning.
// - Deleted faces and edges (meshes edited without garbage collection) are ignored.
// Complexity: one pass over the edges of both meshes (linear, memory bound), then work
// proportional to the edges near the other mesh (an R-tree query per 32 of them and Newton
// solves against the faces returned) and to the curves' nodes.
IntersectionCurves findIntersectionCurves(const SurfaceMeshRef& a, const SurfaceMeshRef& b,
                                          const IntersectionOptions& options);

}  // namespace shellforge
