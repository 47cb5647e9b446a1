#include "mesh/size_field.h"

#include <algorithm>
#include <array>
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
using SegmentEntry = std::pair<BgSegment, int>;  // the chord of piece `second`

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
// the first metric unchanged when the second contains it). -1 when the attractor never asks
// for less than hCap.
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

// One piece of a curve's polyline: the parameter range, the chord, the curve's one-sided
// derivatives at its ends, and a bound on how far the curve strays from the chord.
struct Piece {
    double t0 = 0.0, t1 = 0.0;
    Vec3 a, b;
    Vec3 derivativeA, derivativeB;
    double sagitta = 0.0;
};

// A polyline of the curve fine enough that the closest point of the curve lies on a piece whose
// chord is within the piece's sagitta of the distance, plus the chords' R-tree when there are
// many.
struct CurvePolyline {
    const Curve* curve = nullptr;
    std::vector<Piece> pieces;  // in order along the curve, from t = 0 to t = 1
    double maxSagitta = 0.0;
    Box3 box;                   // the samples' bounding box
    bgi::rtree<SegmentEntry, bgi::rstar<16>> tree;  // empty when the polyline is short

    explicit CurvePolyline(const Curve& c) : curve(&c) {
        std::vector<double> spans{0.0};
        for (double b : c.breakPoints())
            if (b > spans.back() && b < 1.0) spans.push_back(b);
        spans.push_back(1.0);
        const auto at = [&](std::size_t s, int k) {
            return k == kInitialPiecesPerSpan ? spans[s + 1]
                                              : spans[s] + (spans[s + 1] - spans[s]) * k / kInitialPiecesPerSpan;
        };
        // The curve's size, for the degenerate-piece cut-off.
        Vec3 lo = c.point(0.0), hi = lo;
        for (std::size_t s = 0; s + 1 < spans.size(); ++s)
            for (int k = 0; k <= kInitialPiecesPerSpan; ++k) {
                const Vec3 q = c.point(at(s, k));
                lo = lo.cwiseMin(q);
                hi = hi.cwiseMax(q);
            }
        // Pieces shorter than this are not split further (the curve's scale, not a bare number).
        const double shortest = (hi - lo).norm() * 1e-9;

        for (std::size_t s = 0; s + 1 < spans.size(); ++s)
            for (int k = 0; k < kInitialPiecesPerSpan; ++k)
                refine(at(s, k), c.point(at(s, k)), at(s, k + 1), c.point(at(s, k + 1)), shortest, 0);

        box.min = box.max = pieces.front().a;
        for (const Piece& piece : pieces) {
            box.min = box.min.cwiseMin(piece.b);
            box.max = box.max.cwiseMax(piece.b);
            maxSagitta = std::max(maxSagitta, piece.sagitta);
        }
        if (pieces.size() >= kTreeThreshold) {
            std::vector<SegmentEntry> entries;
            entries.reserve(pieces.size());
            for (std::size_t i = 0; i < pieces.size(); ++i)
                entries.emplace_back(BgSegment(toBg(pieces[i].a), toBg(pieces[i].b)), static_cast<int>(i));
            tree = decltype(tree)(entries);  // packed (STR) construction
        }
    }

    // Appends the pieces of [t0, t1], splitting where the curve strays from the chord.
    void refine(double t0, const Vec3& a, double t1, const Vec3& b, double shortest, int depth) {
        const double m = 0.5 * (t0 + t1);
        const Vec3 pm = curve->point(m);
        const Vec3 pq1 = curve->point(0.5 * (t0 + m)), pq3 = curve->point(0.5 * (m + t1));
        const double chord = (b - a).norm();
        const double dev =
            std::max({distanceToSegment(pm, a, b), distanceToSegment(pq1, a, b), distanceToSegment(pq3, a, b)});
        // A loop closing on itself has a zero chord: split it by the midpoint's offset instead.
        const double reach = std::max({chord, (pm - a).norm(), (pm - b).norm()});
        const bool split = reach > shortest && dev > kMaxRelativeSagitta * reach && depth < 40 &&
                           static_cast<int>(pieces.size()) < kMaxSamples;
        if (split) {
            refine(t0, a, m, pm, shortest, depth + 1);
            refine(m, pm, t1, b, shortest, depth + 1);
            return;
        }
        // One-sided derivatives just inside the piece (its ends may be corners). The sampled
        // deviation underestimates the true one a little; twice it is a safe bound.
        const double inset = (t1 - t0) * 1e-9;
        pieces.push_back({t0, t1, a, b, curve->derivative(t0 + inset), curve->derivative(t1 - inset), 2.0 * dev});
    }

    struct Closest {
        double distance = std::numeric_limits<double>::infinity();
        double t = 0.0;
        int piece = 0;
    };

    // The closest point to p on the curve within piece i: its ends, and when the squared
    // distance has a minimum inside (g = (C - p).C' goes from - to +), a safeguarded Newton
    // solve of g(t) = 0 there.
    void closestOnPiece(const Vec3& p, int i, Closest& best) const {
        const Piece& piece = pieces[i];
        double lo = piece.t0, hi = piece.t1;
        const double dLo = (piece.a - p).norm(), dHi = (piece.b - p).norm();
        if (dLo < best.distance) best = {dLo, lo, i};
        if (dHi < best.distance) best = {dHi, hi, i};
        const double gLo = (piece.a - p).dot(piece.derivativeA), gHi = (piece.b - p).dot(piece.derivativeB);
        if (!(gLo < 0.0 && gHi > 0.0)) return;

        // Newton on g with g' = |C'|^2 + (C - p).C'', C'' from the derivatives at the last two
        // iterates. Safeguard as in rtsafe: a step leaving the bracket [lo, hi], or one not
        // shrinking to half the step before, becomes a bisection.
        double tPrev = lo;
        Vec3 d1Prev = piece.derivativeA;
        // Start at the projection onto the chord.
        const Vec3 ab = piece.b - piece.a;
        const double ab2 = ab.squaredNorm();
        double tk = ab2 > 0.0 ? lo + std::clamp((p - piece.a).dot(ab) / ab2, 0.0, 1.0) * (hi - lo) : lo;
        if (!(tk > lo && tk < hi)) tk = 0.5 * (lo + hi);
        const double tEps = 4.0 * std::numeric_limits<double>::epsilon();  // t in [0,1]
        double step = hi - lo;
        for (int iter = 0; iter < 100; ++iter) {
            const Vec3 c = curve->point(tk), d1 = curve->derivative(tk);
            const double dist = (c - p).norm();
            if (dist < best.distance) best = {dist, tk, i};
            const double g = (c - p).dot(d1);
            if (g == 0.0) break;
            if (g < 0.0) lo = tk; else hi = tk;
            double slope = d1.squaredNorm();
            if (tk != tPrev) slope += (c - p).dot(d1 - d1Prev) / (tk - tPrev);
            const double newton = g / slope;
            if (slope > 0.0 && std::abs(newton) <= tEps) break;  // at the root to rounding
            double next = tk - newton;
            if (!(slope > 0.0) || !(next > lo && next < hi) || std::abs(2.0 * g) > std::abs(step * slope))
                next = 0.5 * (lo + hi);
            step = next - tk;
            if (std::abs(step) <= tEps || hi - lo <= tEps) break;
            tPrev = tk;
            d1Prev = d1;
            tk = next;
        }
    }

    // Distance from p to the curve and the closest point's parameter. With `cutoff` >= 0 the
    // caller needs nothing farther than that, and gets an infinite distance beyond it.
    // A piece j can hold a point closer than the best found only if its chord is within
    // best + sagitta_j: the nearest chord is searched first, then those.
    Closest closest(const Vec3& p, double cutoff) const {
        Closest best;
        // Distance to the bounding box, less the sagitta: a lower bound of the distance.
        const Vec3 outside = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
        if (cutoff >= 0.0 && outside.norm() - maxSagitta > cutoff) return best;
        const auto chordDistance = [&](int i) { return distanceToSegment(p, pieces[i].a, pieces[i].b); };

        if (tree.empty()) {
            std::array<double, kTreeThreshold> distance;
            int nearest = 0;
            for (std::size_t i = 0; i < pieces.size(); ++i) {
                distance[i] = chordDistance(static_cast<int>(i));
                if (distance[i] < distance[nearest]) nearest = static_cast<int>(i);
            }
            if (cutoff >= 0.0 && distance[nearest] - maxSagitta > cutoff) return best;
            closestOnPiece(p, nearest, best);
            for (std::size_t i = 0; i < pieces.size(); ++i)
                if (static_cast<int>(i) != nearest && distance[i] - pieces[i].sagitta <= best.distance)
                    closestOnPiece(p, static_cast<int>(i), best);
            return best;
        }

        // The few nearest chords in increasing distance; rarely (a point near many pieces) more
        // may qualify, and a box query finds them.
        constexpr unsigned kNearest = 8;
        std::array<std::pair<double, int>, kNearest> nearest;
        unsigned found = 0;
        tree.query(bgi::nearest(toBg(p), kNearest), boost::make_function_output_iterator([&](const SegmentEntry& e) {
                       nearest[found++] = {chordDistance(e.second), e.second};
                   }));
        for (unsigned k = 1; k < found; ++k)  // insertion sort of <= 8
            for (unsigned j = k; j > 0 && nearest[j] < nearest[j - 1]; --j) std::swap(nearest[j], nearest[j - 1]);
        if (cutoff >= 0.0 && nearest[0].first - maxSagitta > cutoff) return best;
        for (unsigned k = 0; k < found; ++k) {
            const auto [distance, i] = nearest[k];
            if (distance - maxSagitta > best.distance) return best;  // so is every farther chord
            if (k == 0 || distance - pieces[i].sagitta <= best.distance) closestOnPiece(p, i, best);
        }
        if (found < kNearest) return best;
        const double reach = best.distance + maxSagitta;
        const BgBox around(toBg(p - Vec3::Constant(reach)), toBg(p + Vec3::Constant(reach)));
        tree.query(bgi::intersects(around), boost::make_function_output_iterator([&](const SegmentEntry& e) {
                       const int i = e.second;
                       for (unsigned k = 0; k < found; ++k)
                           if (nearest[k].second == i) return;
                       if (chordDistance(i) - pieces[i].sagitta <= best.distance) closestOnPiece(p, i, best);
                   }));
        return best;
    }

    // Unit tangent at t, falling back on the chord's direction where the derivative vanishes.
    Vec3 tangent(double tc, int piece) const {
        const Vec3 d = curve->derivative(tc);
        if (d.squaredNorm() > 0.0 && d.allFinite()) return d.normalized();
        const Vec3 chord = pieces[piece].b - pieces[piece].a;
        return chord.squaredNorm() > 0.0 ? chord.normalized() : Vec3(1, 0, 0);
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
        m = intersectMetrics(m, anisotropicMetric3(line.tangent(c.t, c.piece), hAlong, hAcross));
    }

    if (s.min || s.max)
        m = clampSizes(m, s.min.value_or(0.0), s.max.value_or(std::numeric_limits<double>::infinity()));
    return m;
}

}  // namespace shellforge
