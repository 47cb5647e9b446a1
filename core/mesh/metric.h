#pragma once
// Riemannian metrics of mesh generation (Lee, metric surface mesh generation; README
// References): a symmetric positive definite matrix M measures a vector d as sqrt(d^T M d), and
// unit length in M is the wanted element size. A size field gives Metric3 in space; a
// surface's chart sees Metric2 = J^T M3 J with J = [S_u S_v], so lengths and angles can be
// measured in (u,v). All functions are pure, never throw, and return finite values for finite
// SPD input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "geometry/types.h"

namespace shellforge {

using Metric2 = Eigen::Matrix2d;
using Metric3 = Eigen::Matrix3d;

// I / h^2: size h in every direction (h > 0).
Metric3 isotropicMetric3(double h);
// Size hAlong along `direction` (need not be unit, not zero) and hAcross across it.
Metric3 anisotropicMetric3(const Vec3& direction, double hAlong, double hAcross);
// The metric in a chart: J^T m J, J = [su sv].
Metric2 surfaceMetric(const Metric3& m, const Vec3& su, const Vec3& sv);

// Metric intersection by simultaneous reduction: the largest metric whose unit ball lies in
// both unit balls, so in every direction the smaller of the two sizes (up to the reduction's
// approximation off the common eigenvectors) wins. Symmetric in its arguments. When one unit
// ball holds the other (to rounding), the metric of the smaller is returned as it is, bit for
// bit: intersecting with a metric that asks for no smaller size is a no-op.
Metric2 intersectMetrics(const Metric2& a, const Metric2& b);
Metric3 intersectMetrics(const Metric3& a, const Metric3& b);

// The metric with every size of m clamped to [hMin, hMax] (eigenvalues to [1/hMax^2, 1/hMin^2]).
Metric2 clampSizes(const Metric2& m, double hMin, double hMax);
Metric3 clampSizes(const Metric3& m, double hMin, double hMax);

// Bounds the variation of per-vertex metrics over a triangle mesh in space (H-correction,
// Borouchaki et al.): along every edge the size in any direction grows by at most the factor
// `growth` (> 1) per unit of metric length, the larger side shrunk, until no edge changes. In
// space rather than in a chart, so a chart's own distortion (a polar chart, a curved patch) is
// not taken for a change of size. Returns how many vertices got a size more than 1% smaller in
// some direction. O(edges x iterations).
std::size_t limitMetricGrowth(std::vector<Metric3>& metrics, const std::vector<Vec3>& points,
                              const std::vector<std::array<int, 3>>& triangles, double growth);

// Length of d in m.
inline double metricLength(const Metric2& m, const Vec2& d) { return std::sqrt(std::max(0.0, d.dot(m * d))); }
inline double metricLength(const Metric3& m, const Vec3& d) { return std::sqrt(std::max(0.0, d.dot(m * d))); }
// Length of the chart segment d between two points with metrics ma and mb: the length in each
// end's metric, l_a and l_b, combined as (l_a - l_b) / ln(l_a / l_b) (exact for a size that
// varies geometrically along the segment; the mean when they are equal).
double metricEdgeLength(const Metric2& ma, const Metric2& mb, const Vec2& d);

// The metric shape quality alpha~ of a chart triangle p with metrics m at its vertices: the
// smallest over the vertices i of
//   2 sqrt(3) sqrt(det m_i) det[p1 - p0, p2 - p0] / (l01^2 + l12^2 + l20^2)   (lengths in m_i),
// 1 for a triangle equilateral in the metric, <= 0 for one turned over (clockwise) in the chart.
double metricAlpha(const std::array<Vec2, 3>& p, const std::array<Metric2, 3>& m);

}  // namespace shellforge
