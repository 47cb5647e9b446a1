#pragma once
// The size field of the frontal mesher in model units: the metric wanted at a point in space.
// Plain spec (as the model file gives it, "mesh": {"type": "frontal", "size": ...}) plus the
// evaluator. Combination rule, in this order:
//   base   = the anisotropic zone holding the point (zones in file order, first wins; a zone
//            without a box holds every point), else the isotropic default size;
//   then intersected (mesh/metric.h) with the curvature size sqrt(8 chord / |k|max) -- the
//            size whose chord deviates by `chord` from a circle of radius 1/|k|max --, and with
//            every attractor: size h1 within `radius` of its point or curve, growing linearly at
//            the rate (growth - 1) beyond (so neighbouring elements differ by about the factor
//            growth), a curve attractor with its tangent direction sized `along` when given;
//   last   every size clamped to [min, max].
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/curve.h"
#include "geometry/types.h"
#include "mesh/face_index.h"  // Box3
#include "mesh/metric.h"

namespace shellforge {

struct PointAttractor {
    Vec3 point = Vec3::Zero();
    double size = 0.0;    // > 0
    double radius = 0.0;  // >= 0

    bool operator==(const PointAttractor&) const = default;
};

struct CurveAttractor {
    std::string curve;            // a model curve's name
    double size = 0.0;            // > 0: across the curve (and along it without `along`)
    double radius = 0.0;          // >= 0
    std::optional<double> along;  // > 0: the size along the curve's tangent

    bool operator==(const CurveAttractor&) const = default;
};

struct AnisotropicZone {
    Vec3 direction = Vec3(1, 0, 0);  // not zero
    double size = 0.0;               // > 0, along `direction`
    double across = 0.0;             // > 0
    std::optional<Box3> region;      // min <= max; unset: everywhere

    bool operator==(const AnisotropicZone& o) const {
        const auto same = [](const std::optional<Box3>& a, const std::optional<Box3>& b) {
            return a.has_value() == b.has_value() && (!a || (a->min == b->min && a->max == b->max));
        };
        return direction == o.direction && size == o.size && across == o.across && same(region, o.region);
    }
};

struct SizeFieldSpec {
    double defaultSize = 0.0;      // > 0 ("size": h is {"default": h})
    std::optional<double> min, max;  // > 0, min <= max
    double growth = 1.2;           // > 1
    std::optional<double> chord;   // > 0: curvature size
    std::vector<PointAttractor> points;
    std::vector<CurveAttractor> curves;
    std::vector<AnisotropicZone> anisotropic;

    bool isUniform() const { return !min && !max && !chord && points.empty() && curves.empty() && anisotropic.empty(); }
    bool operator==(const SizeFieldSpec&) const = default;
};

class SizeField {
public:
    // `attractorCurves[i]` is the curve of spec.curves[i] (not owned: must outlive the field).
    // Throws GeometryError when the spec breaks a bound noted above (the model reader checks
    // them first, with the file and JSON path) or the counts differ; the message names the
    // field as the spec does, e.g. "size field: points[1].radius must be >= 0, got -1" or
    // "curves[0] ('keel').along". Non-finite values break the bounds. Each curve attractor is
    // sampled into a polyline here (pieces turning ~5 degrees at most; an R-tree of them when
    // they are many): O(samples log samples).
    SizeField(SizeFieldSpec spec, std::vector<const Curve*> attractorCurves);
    ~SizeField();
    SizeField(SizeField&&) noexcept;
    SizeField& operator=(SizeField&&) noexcept;

    // The metric wanted at p on a surface whose largest absolute principal curvature there is
    // `maxCurvature` (0 for a plane; ignored without a chord; its sign does not matter; a
    // non-finite value is ignored). The curvature size stops at the diameter 2 / |k| (a chord
    // beyond half the radius). Thread-safe (const, no caches). Never throws.
    // O(attractors); a curve attractor's distance is found on a polyline of the curve refined by
    // a few Newton steps on the curve itself, to a relative accuracy of about 1e-9 (O(log n) in
    // the polyline's n pieces). Attractors too far to ask for less than the base's largest size
    // are skipped, which changes nothing (intersecting with them returns the metric unchanged).
    Metric3 metric(const Vec3& p, double maxCurvature = 0.0) const;
    // The smallest size the field can ask for anywhere (the min clamp, else the smallest of the
    // default, zone and attractor sizes); the curvature size is not bounded below by this
    // unless `min` is given. A `max` below all of those is the smallest size. O(1).
    double smallestSize() const;
    const SizeFieldSpec& spec() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace shellforge
