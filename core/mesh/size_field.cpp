#include "mesh/size_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>

namespace shellforge {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

namespace {

using BgPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
using BgSegment = bg::model::segment<BgPoint>;
using SegmentEntry = std::pair<BgSegment, int>;  // segment i joins samples i and i + 1

BgPoint toBg(const Vec3& v) { return BgPoint(v.x(), v.y(), v.z()); }

// ---- validation -------------------------------------------------------------------------

std::string number(double x) {
    std::ostringstream s;
    s.precision(12);
    s << x;
    return s.str();
}

[[noreturn]] void fail(const std::string& field, const std::string& rule, const std::string& got) {
    throw GeometryError("size field: " + field + " must be " + rule + ", got " + got);
}

void requirePositive(double x, const std::string& field) {
    if (!(x > 0.0) || !std::isfinite(x)) fail(field, "> 0", number(x));
}

void requireNonNegative(double x, const std::string& field) {
    if (!(x >= 0.0) || !std::isfinite(x)) fail(field, ">= 0", number(x));
}

std::string vector3(const Vec3& v) {
    std::ostringstream s;
    s.precision(12);
    s << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
    return s.str();
}

void requireFinite(const Vec3& v, const std::string& field) {
    if (!v.allFinite()) fail(field, "finite", vector3(v));
}

void validate(const SizeFieldSpec& spec, const std::vector<const Curve*>& curves) {
    requirePositive(spec.defaultSize, "default");
    if (spec.min) requirePositive(*spec.min, "min");
    if (spec.max) requirePositive(*spec.max, "max");
    if (spec.min && spec.max && !(*spec.min <= *spec.max))
        fail("min", "<= max (" + number(*spec.max) + ")", number(*spec.min));
    if (!(spec.growth > 1.0) || !std::isfinite(spec.growth)) fail("growth", "> 1", number(spec.growth));
    if (spec.chord) requirePositive(*spec.chord, "chord");
    for (std::size_t i = 0; i < spec.points.size(); ++i) {
        const PointAttractor& a = spec.points[i];
        const std::string name = "points[" + std::to_string(i) + "]";
        requireFinite(a.point, name + ".point");
        requirePositive(a.size, name + ".size");
        requireNonNegative(a.radius, name + ".radius");
    }
    for (std::size_t i = 0; i < spec.curves.size(); ++i) {
        const CurveAttractor& a = spec.curves[i];
        const std::string name = "curves[" + std::to_string(i) + "] ('" + a.curve + "')";
        requirePositive(a.size, name + ".size");
        requireNonNegative(a.radius, name + ".radius");
        if (a.along) requirePositive(*a.along, name + ".along");
    }
    for (std::size_t i = 0; i < spec.anisotropic.size(); ++i) {
        const AnisotropicZone& z = spec.anisotropic[i];
        const std::string name = "anisotropic[" + std::to_string(i) + "]";
        requireFinite(z.direction, name + ".direction");
        if (!(z.direction.squaredNorm() > 0.0)) fail(name + ".direction", "a non-zero vector", vector3(z.direction));
        requirePositive(z.size, name + ".size");
        requirePositive(z.across, name + ".across");
        if (z.region) {
            requireFinite(z.region->min, name + ".region.min");
            requireFinite(z.region->max, name + ".region.max");
            if (!(z.region->min.array() <= z.region->max.array()).all())
                fail(name + ".region.min", "<= region.max " + vector3(z.region->max) + " in every coordinate",
                     vector3(z.region->min));
        }
    }
    if (curves.size() != spec.curves.size())
        throw GeometryError("size field: " + std::to_string(spec.curves.size()) + " curve attractors but " +
                            std::to_string(curves.size()) + " curves given");
    for (std::size_t i = 0; i < curves.size(); ++i)
        if (!curves[i])
            throw GeometryError("size field: curves[" + std::to_string(i) + "] ('" + spec.curves[i].curve +
                                "') has no curve (null)");
}

// ---- attractor sizes --------------------------------------------------------------------

// h(d): `size` within `radius`, then growing at the rate (growth - 1).
double grownSize(double size, double radius, double growth, double d) {
    return d <= radius ? size : size + (growth - 1.0) * (d - radius);
}

// The distance beyond which h(d) >= hCap: there the attractor cannot shrink a metric whose
// sizes are all <= hCap, and intersecting with it would change nothing (mesh/metric.h returns
// the first metric unchanged when the second contains it). Infinite-free: -1 when never.
double cutoffDistance(double size, double radius, double growth, double hCap) {
    if (size >= hCap) return -1.0;
    return radius + (hCap - size) / (growth - 1.0);
}

// ---- curve distance ---------------------------------------------------------------------

// Deviation of the curve's midpoint (and quarter points) from the chord, relative to the chord:
// about turning angle / 8 for an arc, so 0.01 keeps every piece under ~5 degrees of turning.
constexpr double kMaxRelativeSagitta = 0.01;
constexpr int kInitialPiecesPerSpan = 8;
constexpr int kMaxSamples = 1 << 17;
// Fewer segments than this are scanned one by one; more go into an R-tree.
constexpr std::size_t kTreeThreshold = 48;

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a + s * ab - p).norm();
}

// A polyline of the curve fine enough that the closest point on the curve lies on a segment
// whose distance is within the largest sagitta of the polyline's distance, plus the segments'
// R-tree when there are many.
struct CurvePolyline {
    const Curve* curve = nullptr;
    std::vector<double> t;      // sample parameters, increasing, t.front() == 0, t.back() == 1
    std::vector<Vec3> points;   // curve(t[i])
    double maxSagitta = 0.0;    // a bound on how far the curve strays from its segments
    double scale = 0.0;         // the polyline's bounding-box diagonal (a length of the input)
    Box3 box;                   // the samples' bounding box
    bgi::rtree<SegmentEntry, bgi::rstar<16>> tree;  // empty when the polyline is short

    explicit CurvePolyline(const Curve& c) : curve(&c) {
        std::vector<double> spans{0.0};
        for (double b : c.breakPoints())
            if (b > spans.back() && b < 1.0) spans.push_back(b);
        spans.push_back(1.0);
        // The curve's size, for the degenerate-piece cut-off.
        Vec3 lo = c.point(0.0), hi = lo;
        for (std::size_t s = 0; s + 1 < spans.size(); ++s)
            for (int k = 0; k <= kInitialPiecesPerSpan; ++k) {
                const Vec3 q = c.point(spans[s] + (spans[s + 1] - spans[s]) * k / kInitialPiecesPerSpan);
                lo = lo.cwiseMin(q);
                hi = hi.cwiseMax(q);
            }
        const double extent = (hi - lo).norm();
        // Pieces shorter than this are not split further (the curve's scale, not a bare number).
        const double shortest = extent * 1e-9;

        t.push_back(0.0);
        points.push_back(c.point(0.0));
        for (std::size_t s = 0; s + 1 < spans.size(); ++s)
            for (int k = 0; k < kInitialPiecesPerSpan; ++k) {
                const double a = spans[s] + (spans[s + 1] - spans[s]) * k / kInitialPiecesPerSpan;
                const double b = k + 1 == kInitialPiecesPerSpan
                                     ? spans[s + 1]
                                     : spans[s] + (spans[s + 1] - spans[s]) * (k + 1) / kInitialPiecesPerSpan;
                refine(a, points.back(), b, c.point(b), shortest, 0);
            }

        box.min = box.max = points.front();
        for (const Vec3& q : points) {
            box.min = box.min.cwiseMin(q);
            box.max = box.max.cwiseMax(q);
        }
        scale = (box.max - box.min).norm();
        if (segmentCount() >= kTreeThreshold) {
            std::vector<SegmentEntry> entries;
            entries.reserve(segmentCount());
            for (std::size_t i = 0; i < segmentCount(); ++i)
                entries.emplace_back(BgSegment(toBg(points[i]), toBg(points[i + 1])), static_cast<int>(i));
            tree = decltype(tree)(entries);  // packed (STR) construction
        }
    }

    std::size_t segmentCount() const { return points.size() - 1; }

    // Appends the samples of (a, b], splitting where the curve strays from the chord.
    void refine(double a, const Vec3& pa, double b, const Vec3& pb, double shortest, int depth) {
        const double m = 0.5 * (a + b);
        const Vec3 pm = curve->point(m);
        const Vec3 pq1 = curve->point(0.5 * (a + m)), pq3 = curve->point(0.5 * (m + b));
        const double chord = (pb - pa).norm();
        const double dev = std::max({distanceToSegment(pm, pa, pb), distanceToSegment(pq1, pa, pb),
                                     distanceToSegment(pq3, pa, pb)});
        // A loop closing on itself has a zero chord: split it by the midpoint's offset instead.
        const double reach = std::max(chord, std::max((pm - pa).norm(), (pm - pb).norm()));
        const bool split = reach > shortest && dev > kMaxRelativeSagitta * reach && depth < 40 &&
                           static_cast<int>(points.size()) < kMaxSamples;
        if (!split) {
            // The sampled deviation underestimates the true one a little; twice it is a safe bound.
            maxSagitta = std::max(maxSagitta, 2.0 * dev);
            t.push_back(b);
            points.push_back(pb);
            return;
        }
        refine(a, pa, m, pm, shortest, depth + 1);
        refine(m, pm, b, pb, shortest, depth + 1);
    }

    struct Closest {
        double distance = std::numeric_limits<double>::infinity();
        double t = 0.0;
        int segment = 0;
    };

    // The closest point to p on the curve within the parameter range of segment i: its ends,
    // and when the squared distance has a minimum inside (g = (C - p).C' goes from - to +), a
    // safeguarded Newton solve of g(t) = 0 there.
    void closestOnSegment(const Vec3& p, int i, Closest& best) const {
        double lo = t[i], hi = t[i + 1];
        const double dLo = (points[i] - p).norm(), dHi = (points[i + 1] - p).norm();
        if (dLo < best.distance) best = {dLo, lo, i};
        if (dHi < best.distance) best = {dHi, hi, i};
        // One-sided derivatives, taken just inside the piece (its ends may be corners).
        const double inset = (hi - lo) * 1e-9;
        Vec3 d1Lo = curve->derivative(lo + inset), d1Hi = curve->derivative(hi - inset);
        double gLo = (points[i] - p).dot(d1Lo), gHi = (points[i + 1] - p).dot(d1Hi);
        if (!(gLo < 0.0 && gHi > 0.0)) return;

        // Newton on g with g' = |C'|^2 + (C - p).C'', C'' from the derivatives at the last two
        // iterates; a step leaving the bracket [lo, hi] (or too slow to shrink it) bisects.
        double tPrev = lo;
        Vec3 d1Prev = d1Lo;
        // Start at the projection onto the chord.
        const Vec3 ab = points[i + 1] - points[i];
        const double ab2 = ab.squaredNorm();
        double tk = ab2 > 0.0 ? lo + std::clamp((p - points[i]).dot(ab) / ab2, 0.0, 1.0) * (hi - lo) : lo;
        if (!(tk > lo && tk < hi)) tk = 0.5 * (lo + hi);
        const double tEps = std::numeric_limits<double>::epsilon() * 4.0;
        double width = hi - lo;
        for (int iter = 0; iter < 100; ++iter) {
            const Vec3 c = curve->point(tk), d1 = curve->derivative(tk);
            const double dist = (c - p).norm();
            if (dist < best.distance) best = {dist, tk, i};
            const double g = (c - p).dot(d1);
            if (g == 0.0) break;
            if (g < 0.0) lo = tk; else hi = tk;
            if (hi - lo <= tEps * std::max(1.0, std::abs(tk))) break;
            double slope = d1.squaredNorm();
            if (tk != tPrev) slope += (c - p).dot((d1 - d1Prev) / (tk - tPrev));
            double next = slope > 0.0 ? tk - g / slope : 0.5 * (lo + hi);
            // Bisect when Newton leaves the bracket or the bracket did not halve in two steps.
            if (!(next > lo && next < hi) || (iter % 2 == 1 && hi - lo > 0.5 * width)) next = 0.5 * (lo + hi);
            if (iter % 2 == 1) width = hi - lo;
            if (std::abs(next - tk) <= tEps * std::max(1.0, std::abs(tk))) break;
            tPrev = tk;
            d1Prev = d1;
            tk = next;
        }
    }

    // Distance from p to the curve and the parameter of the closest point. `cutoff` >= 0: the
    // caller needs nothing farther than that, and may get an infinite distance beyond it.
    Closest closest(const Vec3& p, double cutoff) const {
        Closest best;
        // Distance to the bounding box, less the sagitta: a lower bound of the distance.
        const Vec3 outside = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
        if (cutoff >= 0.0 && outside.norm() - maxSagitta > cutoff) return best;

        if (tree.empty()) {
            // Short polyline: every segment near enough (distance to it within the sagitta bound
            // of the nearest) is searched.
            std::vector<double> segDist(segmentCount());
            double nearest = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < segmentCount(); ++i) {
                segDist[i] = distanceToSegment(p, points[i], points[i + 1]);
                nearest = std::min(nearest, segDist[i]);
            }
            if (cutoff >= 0.0 && nearest - maxSagitta > cutoff) return best;
            const double reach = nearest + 2.0 * maxSagitta;
            for (std::size_t i = 0; i < segmentCount(); ++i)
                if (segDist[i] <= reach) closestOnSegment(p, static_cast<int>(i), best);
            return best;
        }

        // The nearest segment gives an upper bound D of the distance (after the Newton solve);
        // any closer curve point lies on a segment within D + sagitta.
        const BgPoint q = toBg(p);
        int nearestSegment = -1;
        tree.query(bgi::nearest(q, 1), boost::make_function_output_iterator(
                                           [&](const SegmentEntry& e) { nearestSegment = e.second; }));
        const double nearest = distanceToSegment(p, points[nearestSegment], points[nearestSegment + 1]);
        if (cutoff >= 0.0 && nearest - maxSagitta > cutoff) return best;
        closestOnSegment(p, nearestSegment, best);
        const double reach = best.distance + maxSagitta;
        const BgBox around(toBg(p - Vec3::Constant(reach)), toBg(p + Vec3::Constant(reach)));
        tree.query(bgi::intersects(around), boost::make_function_output_iterator([&](const SegmentEntry& e) {
                       if (e.second == nearestSegment) return;
                       if (distanceToSegment(p, points[e.second], points[e.second + 1]) <= reach)
                           closestOnSegment(p, e.second, best);
                   }));
        return best;
    }

    // Unit tangent at t, falling back on the segment's direction where the derivative vanishes.
    Vec3 tangent(double tc, int segment) const {
        const Vec3 d = curve->derivative(tc);
        if (d.squaredNorm() > 0.0 && d.allFinite()) return d.normalized();
        const Vec3 s = points[segment + 1] - points[segment];
        return s.squaredNorm() > 0.0 ? s.normalized() : Vec3(1, 0, 0);
    }
};

bool holds(const Box3& box, const Vec3& p) {
    return (p.array() >= box.min.array()).all() && (p.array() <= box.max.array()).all();
}

}  // namespace

struct SizeField::Impl {
    SizeFieldSpec spec;
    std::vector<CurvePolyline> curves;  // one per spec.curves entry
    double smallest = 0.0;
};

SizeField::SizeField(SizeFieldSpec spec, std::vector<const Curve*> attractorCurves) : m_impl(std::make_unique<Impl>()) {
    validate(spec, attractorCurves);
    m_impl->spec = std::move(spec);
    const SizeFieldSpec& s = m_impl->spec;
    m_impl->curves.reserve(attractorCurves.size());
    for (const Curve* c : attractorCurves) m_impl->curves.emplace_back(*c);

    double smallest = s.defaultSize;
    for (const AnisotropicZone& z : s.anisotropic) smallest = std::min({smallest, z.size, z.across});
    for (const PointAttractor& a : s.points) smallest = std::min(smallest, a.size);
    for (const CurveAttractor& a : s.curves) smallest = std::min(smallest, std::min(a.size, a.along.value_or(a.size)));
    if (s.max) smallest = std::min(smallest, *s.max);
    m_impl->smallest = s.min ? *s.min : smallest;
}

SizeField::~SizeField() = default;
SizeField::SizeField(SizeField&&) noexcept = default;
SizeField& SizeField::operator=(SizeField&&) noexcept = default;

const SizeFieldSpec& SizeField::spec() const { return m_impl->spec; }
double SizeField::smallestSize() const { return m_impl->smallest; }

Metric3 SizeField::metric(const Vec3& p, double maxCurvature) const {
    const SizeFieldSpec& s = m_impl->spec;

    // Base: the first zone holding p, else the default. hCap is the largest size the base asks
    // for; intersections only shrink sizes, so no later metric exceeds it.
    Metric3 m;
    double hCap = s.defaultSize;
    const AnisotropicZone* zone = nullptr;
    for (const AnisotropicZone& z : s.anisotropic)
        if (!z.region || holds(*z.region, p)) {
            zone = &z;
            break;
        }
    if (zone) {
        m = anisotropicMetric3(zone->direction, zone->size, zone->across);
        hCap = std::max(zone->size, zone->across);
    } else {
        m = isotropicMetric3(s.defaultSize);
    }

    const double k = std::abs(maxCurvature);
    if (s.chord && k > 0.0 && std::isfinite(k)) {
        // sqrt(8 chord R), at most the diameter 2R (the chord would exceed the radius beyond).
        const double radius = 1.0 / k;
        const double h = std::sqrt(8.0 * std::min(*s.chord, 0.5 * radius) * radius);
        if (h < hCap) m = intersectMetrics(m, isotropicMetric3(h));
    }

    for (const PointAttractor& a : s.points) {
        const double cut = cutoffDistance(a.size, a.radius, s.growth, hCap);
        if (cut < 0.0) continue;
        const double d2 = (p - a.point).squaredNorm();
        if (d2 >= cut * cut) continue;
        m = intersectMetrics(m, isotropicMetric3(grownSize(a.size, a.radius, s.growth, std::sqrt(d2))));
    }

    for (std::size_t i = 0; i < s.curves.size(); ++i) {
        const CurveAttractor& a = s.curves[i];
        const double hAlong0 = a.along.value_or(a.size);
        const double cut = cutoffDistance(std::min(a.size, hAlong0), a.radius, s.growth, hCap);
        if (cut < 0.0) continue;
        const CurvePolyline& line = m_impl->curves[i];
        const CurvePolyline::Closest c = line.closest(p, cut);
        if (!(c.distance < cut)) continue;
        const double hAcross = grownSize(a.size, a.radius, s.growth, c.distance);
        if (!a.along) {
            m = intersectMetrics(m, isotropicMetric3(hAcross));
            continue;
        }
        const double hAlong = grownSize(*a.along, a.radius, s.growth, c.distance);
        m = intersectMetrics(m, anisotropicMetric3(line.tangent(c.t, c.segment), hAlong, hAcross));
    }

    if (s.min || s.max)
        m = clampSizes(m, s.min.value_or(0.0), s.max.value_or(std::numeric_limits<double>::infinity()));
    return m;
}

}  // namespace shellforge
