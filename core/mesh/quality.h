#pragma once
// Element quality of triangle meshes: the Lau-Lo shape measure alpha of a triangle and
// statistics over many triangles.
#include <array>
#include <cstddef>
#include <vector>

#include "geometry/types.h"

namespace shellforge {

class ShellMesh;

// The Lau-Lo alpha (Lau & Lo, see README References): the triangle's area compared with that
// of the equilateral triangle of the same mean squared edge length,
//   alpha(ABC) = 2 sqrt(3) |AB x AC| / (|AB|^2 + |BC|^2 + |CA|^2)
//              = 4 sqrt(3) area / (sum of the squared edge lengths).
// It lies in [0, 1]: 1 for an equilateral triangle, 0 for a degenerate one (collinear or
// coincident points, for which it returns exactly 0), and it is invariant under scaling,
// rotation and translation. Never throws; O(1).
double triangleAlpha(const Vec3& a, const Vec3& b, const Vec3& c);

// The same in a plane, signed: negative when a, b, c turn clockwise (an inverted triangle of a
// planar mesh), 0 for a degenerate one. |triangleAlpha2d| equals triangleAlpha of the points
// placed in 3D. Never throws; O(1).
double triangleAlpha2d(const Vec2& a, const Vec2& b, const Vec2& c);

// A fan at a corner between two fixed edges of lengths r and ratio r (ratio in (0, 1]) at an
// angle `angle` (radians), of m triangles whose spokes shrink geometrically (by ratio^(1/m),
// each triangle angle / m): the m up to `maxTriangles` whose triangles have the best alpha
// (the fewest on a tie), and that alpha. What a fan can do bounds every triangulation's
// triangles at the corner. Never throws; O(maxTriangles).
struct FanChoice {
    int triangles = 1;
    double alpha = 0.0;
};
FanChoice bestFan(double ratio, double angle, int maxTriangles);

struct QualityStats {
    std::size_t count = 0;
    double mean = 0.0, min = 0.0, max = 0.0, stddev = 0.0;  // all 0 when count == 0
    std::array<std::size_t, 10> histogram{};  // bin k holds alpha in [k/10, (k+1)/10), 1 in bin 9
};

// Count, mean, min, max, population standard deviation and histogram of `alphas` (values in
// [0, 1]; values outside fall in the first or last bin). The mean is clamped to [min, max]
// against rounding. All zero for an empty list. Never throws; O(n), two passes.
QualityStats qualityStats(const std::vector<double>& alphas);

// The statistics of the union of disjoint sets of values, from each set's statistics: counts
// and histograms add, min and max are the extremes, the mean and the population variance are
// pooled (sum of count * (stddev^2 + mean^2)). Equal to qualityStats() of the concatenated
// values up to rounding (the pooled variance loses a few digits where stddev << mean). Parts
// with count 0 are ignored; all zero when every part is empty. Never throws; O(parts).
QualityStats combineQuality(const std::vector<QualityStats>& parts);

// The mean 3D length of the mesh's edges that border a live face of a region not removed (each
// edge once): the uniform element size that gives about the same mesh, e.g. when a surface
// switches from the structured to the frontal mesher. 0 when there is no such edge. Never
// throws; O(edges).
double meanEdgeLength(const ShellMesh& mesh);

}  // namespace shellforge
