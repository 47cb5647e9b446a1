#pragma once
// Constrained Delaunay triangulation of a polygonal domain in the plane, without Steiner points.
// Used to re-triangulate the band around a trimming curve in a surface's (u,v) chart.
#include <array>
#include <vector>

#include "geometry/error.h"
#include "geometry/predicates.h"  // orientation, inCircle: the triangulator's exact predicates
#include "geometry/types.h"

namespace shellforge {

struct PlanarDomain {
    std::vector<Vec2> points;
    // Directed edges (indices into points) with the domain on their left: outer loops counter-
    // clockwise, holes clockwise. Together they must form closed loops.
    std::vector<std::array<int, 2>> boundary;
    // Undirected edges inside the domain that must appear in the triangulation (a trimming
    // curve). They may end on boundary points or on other constraints' points.
    std::vector<std::array<int, 2>> constraints;
};

class TriangulationError : public Error {
public:
    using Error::Error;
    // `points`: the domain points the failure is at (a crossing's four ends, a segment's ends and
    // the point in its way, a point outside), so a caller can say where in its own terms.
    TriangulationError(const std::string& what, std::vector<int> points)
        : Error(what), m_points(std::move(points)) {}
    // Empty when the failure is not at particular points (loops that do not close, ...).
    const std::vector<int>& points() const { return m_points; }

private:
    std::vector<int> m_points;
};

// Triangles (counter-clockwise, indices into domain.points) that exactly cover the domain: every
// boundary and constraint edge is an edge of the result, every point is used (points strictly
// outside the domain are an error), and the triangulation is Delaunay except where constraints
// forbid it. Orientation and in-circle tests are exact (adaptive: floating point with an error
// bound, exact arithmetic when that is not enough), so the topology never depends on rounding.
// Throws TriangulationError (what is wrong, with point indices and coordinates) when loops do
// not close, constraints cross each other or a boundary edge, a constraint passes through a
// point that is not its end, two points coincide, a point has a non-finite coordinate, a loop
// runs the wrong way (the domain would be unbounded or on both sides of an edge), or a point
// or a constraint lies outside the domain. std::logic_error only on an internal bug.
// `domain` is only read. O(n log n) expected for n points in general position (Hilbert-curve
// insertion order), plus per boundary or constraint edge the triangles it crosses.
std::vector<std::array<int, 3>> triangulateDomain(const PlanarDomain& domain);

}  // namespace shellforge
