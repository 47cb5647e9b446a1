#pragma once
// Geometry behind meshFrontalSurface (mesh/frontal_surface.h): the charts a surface is meshed
// in, the projection of points onto a surface, the largest principal curvature, and the
// placement of nodes at unit metric length along a path in space.
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "geometry/surface.h"
#include "geometry/types.h"
#include "mesh/frontal_mesher.h"
#include "mesh/metric.h"
#include "mesh/size_field.h"

namespace shellforge::frontal_surface {

// A chart of (a part of) the unit square: chart point (x,y) <-> surface parameters (u,v).
// Identity: (x,y) = (u,v), periodic parameters unwrapped (beyond [0,1]). Polar: centred on a
// collapsed side (a pole, an apex), x = r cos(theta), y = r sin(theta) with r the parameter
// distance from that side and theta = theta0 + sigma * angle * s, s the parameter along it; S
// is smooth in (x,y) at a pole, so triangles around it do not degenerate. Log-polar (logScale >
// 0): r = exp(logScale * (q - logOrigin)) with q the parameter distance from the side, an annulus
// centred off the surface; a band that wraps around a periodic direction (the along parameter)
// is one planar domain in it, and with logScale = 2 pi |S_q| / |S_s| the chart is conformal
// (a cylinder's exactly), so the surface metric stays isotropic in it.
struct Chart {
    bool polar = false;
    int alongAxis = 0;      // polar: the parameter along the collapsed side (0: u, 1: v)
    bool atOne = false;     // polar: the collapsed side is at radial parameter 1 (else 0)
    bool periodic = false;  // polar: the along parameter is periodic (the chart is a disk)
    double angle = 0.0;     // polar: theta's range (2 pi for a disk, the apex angle otherwise)
    double sigma = 1.0;     // polar: +-1, chosen so the chart keeps the orientation of (u,v)
    double theta0 = 0.0;    // polar: theta at s = 0
    double logScale = 0.0;   // log-polar when > 0 (then the side is no centre: no pole)
    double logOrigin = 0.0;  // log-polar: the distance q from the side at chart radius 1

    // The polar chart centred on side `side` (0 bottom v=0, 1 right u=1, 2 top v=1, 3 left u=0).
    static Chart polarAt(int side, bool periodic, double angle);

    // The log-polar chart of a band that wraps around periodic direction `along` (0: u, 1: v;
    // its period 1), q measured from the side at 0 (or at 1 when `atOne`: the chart's orientation
    // and which of the band's loops is outermost), logScale making it conformal on average over
    // the parameter samples (|S| at each) but capped so that their radii span at most e^12 (a
    // longer band is then stretched by a constant factor along it), logOrigin the middle of
    // their q. O(samples).
    static Chart logPolarBand(const Surface& surface, int along, bool atOne, const std::vector<Vec2>& samples);

    Vec2 toChart(const Vec2& uv) const;
    // The parameters of a chart point: the along parameter of a disk in [0,1), of an identity
    // chart as given (unwrapped).
    Vec2 toParam(const Vec2& xy) const;
    // d(u,v)/d(x,y); at the centre of a polar chart (where it is infinite) evaluated at a small
    // relative distance from it, so that [S_u S_v] times it is the finite limit. `uvAt` gets
    // the parameters it was evaluated at.
    Eigen::Matrix2d paramJacobian(const Vec2& xy, Vec2* uvAt) const;
};

// The surface's tangent vectors in chart coordinates at chart point xy: [S_x S_y].
void chartDerivatives(const Surface& surface, const Chart& chart, const Vec2& xy, Vec3& sx, Vec3& sy);

// The size field's metric seen in a chart: J^T M3 J with J = [S_x S_y], the curvature size
// taken where the field has a chord. For the frontal surface's pieces and for remesh (identity
// chart).
class ChartMetric final : public MetricField2 {
public:
    ChartMetric(const Surface& surface, const SizeField& size, const Chart& chart);
    Metric2 at(const Vec2& p) const override;

private:
    const Surface& m_surface;
    const SizeField& m_size;
    Chart m_chart;
    bool m_curvature;
};

// The ring of free nodes a pole's fan wants, the pole at the chart's origin: k = max(3,
// round(phi / 60 deg)) nodes at unit metric distance from it, at even steps of the developed
// angle phi round it (the metric length of a small circle over its radius: 2 pi at a sphere's
// pole, less at a cone's apex). A fan of metric-equilateral triangles closes round the pole
// only with that many; left to the front, it closes with what the front brings (a hopper's
// apex: six triangles of alpha 0.7 to 0.8). `nearest` is the chart distance from the pole to the
// nearest other domain point: no seeds when the pole is within three unit lengths of it (the
// boundary then shapes the fan). O(64) metric evaluations.
std::vector<Vec2> poleSeeds(const MetricField2& metric, double nearest);

// The background of the next adaptive pass: the size field's metric at the previous mesh's
// vertices, intersected at boundary nodes (domain edges `boundary`) clearly finer than the field
// with their boundary edges' lengths (a curve shared with a finer surface, kept remesh nodes:
// the elements grade away from them), growth bounded in space (limitMetricGrowth), then mapped
// into the chart. Nothing when the bound corrects nothing: the passes have converged.
std::optional<BackgroundMetric> gradedBackground(const Chart& chart, const std::vector<std::array<int, 2>>& boundary,
                                                 const FrontalResult& previous, const SizeField& size,
                                                 const Surface& surface);

// The largest absolute principal curvature at (u,v) from a central-difference second fundamental
// form (points within a small relative distance of a collapsed or open side are moved inside,
// where the derivatives are regular). Never throws; 0 where the first form is singular.
double maxCurvature(const Surface& surface, Vec2 uv);

// The point of the surface nearest to p, found by damped Gauss-Newton from `start` (periodic
// parameters left unwrapped, the others kept in [0,1]), and its distance.
struct Projection {
    Vec2 uv = Vec2::Zero();
    double distance = 0.0;
};
Projection projectFrom(const Surface& surface, const Vec3& p, const Vec2& start, double tolerance);
// The same from the best of a grid of samples (the start of a curve).
Projection projectGlobal(const Surface& surface, const Vec3& p, double tolerance);
// Continuation: from `previous`, falling back to the grid search when that does not reach the
// surface within the tolerance; the result unwrapped next to `previous`.
Projection projectNear(const Surface& surface, const Vec3& p, const Vec2& previous, double tolerance);

// A path through space with the metric wanted along it: position and metric at path parameter
// t in [0,1]. Called in increasing t for the first samples, then anywhere.
using MetricPath = std::function<void(double t, Vec3& point, Metric3& metric)>;

// Parameters 0 = t_0 < ... < t_n = 1 at equal metric length, n = max(1, round(L)) (at least 3
// when `closed`), the length integrated over adaptively refined samples. Throws MeshingError
// naming `what` when n would exceed maxNodes or the metric is not finite.
std::vector<double> unitMetricNodes(const MetricPath& path, bool closed, std::size_t maxNodes,
                                    const std::string& what);

// Metric length of the 3D segment d between points with metrics ma and mb (metricEdgeLength's
// geometric mean law in space).
double metricEdgeLength3(const Metric3& ma, const Metric3& mb, const Vec3& d);

}  // namespace shellforge::frontal_surface
