#include "geometry/stroke.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace shellforge {

StrokeClosure strokeClosure(const std::vector<Vec2>& points, double minGap, double relativeGap) {
    StrokeClosure closure;
    if (points.size() < 2) {
        closure.closed = true;
        return closure;
    }
    for (std::size_t i = 1; i < points.size(); ++i)
        closure.length += (points[i] - points[i - 1]).norm();
    // A hand overshoots the start: the gap is where the end passes nearest to it.
    closure.gap = (points.back() - points.front()).norm();
    for (std::size_t i = points.size() - 1 - (points.size() - 1) / 4; i < points.size(); ++i)
        closure.gap = std::min(closure.gap, (points[i] - points.front()).norm());
    closure.closed = !(closure.gap > std::max(minGap, relativeGap * closure.length));
    return closure;
}

void dropClosingPoints(std::vector<Vec3>& ring) {
    // Relative to the first segment: the scale of the stroke's own sampling.
    while (ring.size() > 3 &&
           (ring.back() - ring.front()).norm() < 1e-3 * (ring[1] - ring.front()).norm())
        ring.pop_back();
}

namespace {

template <class Point>
double polylineLength(const std::vector<Point>& p, bool closed) {
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) length += (p[i + 1] - p[i]).norm();
    if (closed && p.size() > 1) length += (p.front() - p.back()).norm();
    return length;
}

template <class Point>
std::vector<Point> resampleEvenlyImpl(const std::vector<Point>& input, bool closed,
                                      double spacing, int minPieces) {
    if (input.size() < 2) return input;
    const double total = polylineLength(input, closed);
    // Repeated points say nothing about the shape and make zero-length spans.
    std::vector<Point> p{input.front()};
    for (std::size_t i = 1; i < input.size(); ++i)
        if ((input[i] - p.back()).norm() > 1e-12 * total) p.push_back(input[i]);
    if (closed) {
        while (p.size() > 1 && (p.back() - p.front()).norm() <= 1e-12 * total) p.pop_back();
        p.push_back(p.front());
    }
    if (p.size() < 2) return input;
    std::vector<double> s(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
    const double length = s.back();
    const int pieces =
        std::max(std::max(minPieces, 1), int(std::lround(length / std::max(spacing, 1e-300))));
    std::vector<Point> out;
    std::size_t span = 0;
    const int count = closed ? pieces : pieces + 1;
    for (int k = 0; k < count; ++k) {
        if (!closed && k == pieces) {
            out.push_back(p.back());
            break;
        }
        const double t = length * k / pieces;
        while (span + 2 < p.size() && s[span + 1] < t) ++span;
        const double w = s[span + 1] > s[span] ? (t - s[span]) / (s[span + 1] - s[span]) : 0.0;
        out.push_back(Point((1.0 - w) * p[span] + w * p[span + 1]));
    }
    return out;
}

// Where segments ab and cd cross properly (both strictly inside), as the parameter on ab.
bool properCrossing(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, double& t) {
    const Vec2 r = b - a, q = d - c;
    const double denominator = r.x() * q.y() - r.y() * q.x();
    if (denominator == 0.0) return false;
    const Vec2 ac = c - a;
    t = (ac.x() * q.y() - ac.y() * q.x()) / denominator;
    const double u = (ac.x() * r.y() - ac.y() * r.x()) / denominator;
    return t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0;
}

// The points in the coordinates of their least-squares plane.
std::vector<Vec2> inBestPlane(const std::vector<Vec3>& points) {
    Vec3 centre = Vec3::Zero();
    for (const Vec3& p : points) centre += p;
    centre /= double(points.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const Vec3& p : points) covariance += (p - centre) * (p - centre).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
    // Eigenvalues ascending: the two largest span the plane.
    const Vec3 e1 = eigen.eigenvectors().col(2), e2 = eigen.eigenvectors().col(1);
    std::vector<Vec2> out;
    out.reserve(points.size());
    for (const Vec3& p : points) out.emplace_back((p - centre).dot(e1), (p - centre).dot(e2));
    return out;
}

}  // namespace

std::vector<Vec3> resampleEvenly(const std::vector<Vec3>& points, bool closed, double spacing,
                                 int minPieces) {
    return resampleEvenlyImpl(points, closed, spacing, minPieces);
}

std::vector<Vec2> resampleEvenly(const std::vector<Vec2>& points, bool closed, double spacing,
                                 int minPieces) {
    return resampleEvenlyImpl(points, closed, spacing, minPieces);
}

template <class Point>
void smoothPolyline(std::vector<Point>& points, bool closed, const std::vector<char>& fixed,
                    int passes, bool keepSize) {
    const std::size_t n = points.size();
    if (n < 3) return;
    auto isFixed = [&](std::size_t i) {
        return (!closed && (i == 0 || i + 1 == n)) || (i < fixed.size() && fixed[i]);
    };
    // Taubin's pair: the positive step smooths, the slightly larger negative one undoes the
    // shrinking of the low frequencies (pass band below ~1/10 of the sampling frequency).
    constexpr std::array<double, 2> kSteps{0.5, -0.53};
    std::vector<Point> next(points);
    for (int pass = 0; pass < passes; ++pass) {
        for (const double step : kSteps) {
            if (step < 0.0 && !keepSize) continue;
            for (std::size_t i = 0; i < n; ++i) {
                if (isFixed(i)) {
                    next[i] = points[i];
                    continue;
                }
                const Point& before = points[(i + n - 1) % n];
                const Point& after = points[(i + 1) % n];
                next[i] = points[i] + step * (0.5 * (before + after) - points[i]);
            }
            std::swap(points, next);
        }
    }
}

template void smoothPolyline<Vec2>(std::vector<Vec2>&, bool, const std::vector<char>&, int, bool);
template void smoothPolyline<Vec3>(std::vector<Vec3>&, bool, const std::vector<char>&, int, bool);

namespace {

// The points within `reach` (arc length) of the closing point: the window in stroke order across
// the close, from index tail up to n-1, then 0 up to head (the two parts never meet).
std::vector<std::size_t> closingWindow(const std::vector<Vec3>& ring, double reach,
                                       std::size_t& tailPart) {
    const std::size_t n = ring.size();
    std::vector<double> s(n, 0.0);
    for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + (ring[i] - ring[i - 1]).norm();
    std::size_t tail = n - 1;
    while (tail > n / 2 + 1 && s[n - 1] - s[tail - 1] <= reach) --tail;
    std::size_t head = 1;
    while (head + 1 < n / 2 && s[head + 1] <= reach) ++head;
    std::vector<std::size_t> window;
    for (std::size_t i = tail; i < n; ++i) window.push_back(i);
    tailPart = window.size();
    for (std::size_t i = 0; i <= head; ++i) window.push_back(i);
    return window;
}

// The ring from index `from` forwards (cyclically) to index `to`, after `first`.
std::vector<Vec3> cyclicRun(const std::vector<Vec3>& ring, const Vec3& first, std::size_t from,
                            std::size_t to) {
    std::vector<Vec3> out{first};
    for (std::size_t i = from;; i = (i + 1) % ring.size()) {
        out.push_back(ring[i]);
        if (i == to) break;
    }
    return out;
}

}  // namespace

std::vector<Vec3> trimClosingLoop(const std::vector<Vec3>& input, double reach,
                                  double touchDistance, bool* trimmed) {
    if (trimmed) *trimmed = false;
    std::vector<Vec3> ring = input;
    // Each cut shortens the ring; the bound keeps a pathological stroke from looping.
    for (int round = 0; round < 16 && ring.size() >= 6; ++round) {
        std::size_t tailPart = 0;
        const std::vector<std::size_t> w = closingWindow(ring, reach, tailPart);
        const std::vector<Vec2> plane = inBestPlane(ring);
        bool cut = false;
        // Segments (w[a], w[a+1]) and (w[b], w[b+1]) crossing: the loop w[a+1..b] between them
        // goes, the crossing takes its place; the ring then runs from w[b+1] round to w[a].
        // Crossings of two drawn segments come first, the smallest loop first; the closing
        // segment (last to first point, not drawn) runs back over an overshoot and crosses it
        // where nothing was drawn, so it counts only when no drawn segments cross.
        const std::size_t closing = tailPart - 1;  // w[closing] = n-1, w[closing+1] = 0
        std::size_t bestA = 0, bestB = 0;
        double bestT = 0.0;
        bool found = false, foundWithClosing = false;
        for (std::size_t a = 0; a + 1 < w.size(); ++a) {
            for (std::size_t b = a + 2; b + 1 < w.size(); ++b) {
                double t = 0.0;
                if (!properCrossing(plane[w[a]], plane[w[a + 1]], plane[w[b]], plane[w[b + 1]], t))
                    continue;
                const bool withClosing = a == closing || b == closing;
                const bool better = !found || (foundWithClosing && !withClosing) ||
                                    (foundWithClosing == withClosing && b - a < bestB - bestA);
                if (better)
                    bestA = a, bestB = b, bestT = t, found = true, foundWithClosing = withClosing;
            }
        }
        if (found) {
            const Vec3 crossing = ring[w[bestA]] + bestT * (ring[w[bestA + 1]] - ring[w[bestA]]);
            ring = cyclicRun(ring, crossing, w[bestB + 1], w[bestA]);
            cut = true;
        }
        if (!cut && touchDistance > 0.0) {
            // No crossing: a loop that comes back to within touchDistance of itself without
            // crossing (a curl drawn at the close, or one drawn so fast that it is a spike out
            // and back) is cut between the two points that touch, the largest such loop first.
            // Points along a smooth stroke have about their distance of stroke between them; a
            // loop has many times that (more than 3 times, and more than 2 x touchDistance).
            // Arc length runs in window order, through the closing segment.
            std::vector<double> arc(w.size(), 0.0);
            for (std::size_t k = 1; k < w.size(); ++k)
                arc[k] = arc[k - 1] + (ring[w[k]] - ring[w[k - 1]]).norm();
            std::size_t bestI = 0, bestJ = 0;
            double bestArc = 0.0;
            for (std::size_t i = 0; i < w.size(); ++i)
                for (std::size_t j = i + 2; j < w.size(); ++j)
                    if (const double d = (ring[w[i]] - ring[w[j]]).norm();
                        d < touchDistance && arc[j] - arc[i] > 3.0 * d &&
                        arc[j] - arc[i] > 2.0 * touchDistance && arc[j] - arc[i] > bestArc)
                        bestI = i, bestJ = j, bestArc = arc[j] - arc[i];
            if (bestArc > 0.0) {
                const Vec3 joint = 0.5 * (ring[w[bestI]] + ring[w[bestJ]]);
                const std::size_t before = bestI > 0 ? w[bestI - 1] : (w[0] + ring.size() - 1) % ring.size();
                const std::size_t after = bestJ + 1 < w.size() ? w[bestJ + 1] : (w.back() + 1) % ring.size();
                ring = cyclicRun(ring, joint, after, before);
                cut = true;
            }
        }
        if (!cut) {
            // No crossing: an end that ran on beside the start is cut where the two come
            // nearest, if that is nearer than the gap the stroke ends with.
            const std::size_t n = ring.size();
            const double gap = (ring[n - 1] - ring[0]).norm();
            double best = gap;
            std::size_t bestHead = 0, bestTail = n - 1;
            for (std::size_t a = 0; a < tailPart; ++a)
                for (std::size_t b = tailPart; b < w.size(); ++b) {
                    const double d = (ring[w[a]] - ring[w[b]]).norm();
                    if (d < best) best = d, bestTail = w[a], bestHead = w[b];
                }
            // Nearer by a margin, so a clean close is left alone.
            if ((bestHead != 0 || bestTail != n - 1) && best < 0.5 * gap &&
                bestTail > bestHead + 3) {
                std::vector<Vec3> next(ring.begin() + long(bestHead), ring.begin() + long(bestTail) + 1);
                ring = std::move(next);
                cut = true;
            }
        }
        if (!cut) break;
        if (trimmed) *trimmed = true;
    }
    return ring;
}

bool isEvenAndSmooth(const std::vector<Vec3>& ring, double maxSpacingRatio, double maxJitter) {
    const std::size_t n = ring.size();
    if (n < 5) return true;
    double shortest = std::numeric_limits<double>::infinity(), longest = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double l = (ring[(i + 1) % n] - ring[i]).norm();
        shortest = std::min(shortest, l), longest = std::max(longest, l), sum += l;
    }
    if (!(longest <= maxSpacingRatio * shortest)) return false;
    const double mean = sum / double(n);
    for (std::size_t i = 0; i < n; ++i) {
        auto at = [&](long k) { return ring[std::size_t((long(i) + k + 2 * long(n)) % long(n))]; };
        // A smooth curve's fourth difference is O(h (h kappa)^3): tiny at any sensible sampling.
        const Vec3 fourth = at(-2) - 4.0 * at(-1) + 6.0 * at(0) - 4.0 * at(1) + at(2);
        if (fourth.norm() > maxJitter * mean) return false;
    }
    return true;
}

ConditionedStroke conditionClosedStroke(const std::vector<Vec3>& input, double spacing,
                                        double tolerance) {
    ConditionedStroke out;
    std::vector<Vec3>& points = out.trimmed;
    for (const Vec3& p : input)
        if (points.empty() || (p - points.back()).norm() > tolerance) points.push_back(p);
    while (points.size() > 1 && (points.back() - points.front()).norm() <= tolerance)
        points.pop_back();
    out.points = points;
    if (points.size() < 4) return out;
    const double length = polylineLength(points, false);
    if (!(spacing > 0.0)) spacing = length / 32.0;
    points = trimClosingLoop(points, 0.15 * length, 0.5 * spacing, &out.trimmedClose);
    if (!out.trimmedClose && isEvenAndSmooth(points)) {
        out.points = points;
        return out;
    }
    // Fine first, so that the filter sees the stroke's shape and not its uneven sampling; four
    // passes at a quarter of the spacing remove wiggles shorter than about the spacing.
    std::vector<Vec3> fine = resampleEvenly(points, true, 0.25 * spacing, 16);
    smoothPolyline(fine, true, {}, 4);
    out.points = resampleEvenly(fine, true, spacing, 8);
    out.resampled = true;
    return out;
}

std::vector<std::size_t> strokeCorners(const std::vector<Vec2>& p, double reach,
                                       double angleDeg) {
    const std::size_t n = p.size();
    std::vector<std::size_t> corners;
    if (n < 3) return corners;
    std::vector<double> s(n, 0.0);
    for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
    const double length = s.back();
    auto pointAt = [&](double t) {
        t = std::clamp(t, 0.0, length);
        const auto it = std::upper_bound(s.begin(), s.end(), t);
        const std::size_t i = std::min<std::size_t>(
            std::size_t(std::max<long>(long(it - s.begin()) - 1, 0)), n - 2);
        const double span = s[i + 1] - s[i];
        const double w = span > 0.0 ? (t - s[i]) / span : 0.0;
        return Vec2((1.0 - w) * p[i] + w * p[i + 1]);
    };
    std::vector<double> turn(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const Vec2 in = p[i] - pointAt(s[i] - reach), out = pointAt(s[i] + reach) - p[i];
        if (in.norm() > 0.0 && out.norm() > 0.0)
            turn[i] = std::acos(std::clamp(in.normalized().dot(out.normalized()), -1.0, 1.0)) *
                      180.0 / std::numbers::pi;
    }
    for (std::size_t i = 1; i + 1 < n; ++i) {
        if (turn[i] < angleDeg || s[i] < 0.5 * reach || length - s[i] < 0.5 * reach) continue;
        bool sharpest = true;
        for (std::size_t j = i; j-- > 0 && s[i] - s[j] < reach && sharpest;)
            sharpest = turn[j] < turn[i] || (turn[j] == turn[i] && j > i);
        for (std::size_t j = i + 1; j < n && s[j] - s[i] < reach && sharpest; ++j)
            sharpest = turn[j] <= turn[i];
        if (!sharpest) continue;
        // Measured over `reach`, every point near a corner turns about as much: the corner is
        // the knee, the point farthest from the chord across it.
        const Vec2 a = pointAt(s[i] - reach), b = pointAt(s[i] + reach);
        const Vec2 chord = b - a;
        std::size_t knee = i;
        double farthest = -1.0;
        for (std::size_t j = 1; j + 1 < n; ++j) {
            if (std::abs(s[j] - s[i]) > 0.5 * reach) continue;
            const Vec2 d = p[j] - a;
            const double off = std::abs(chord.x() * d.y() - chord.y() * d.x());
            if (off > farthest) farthest = off, knee = j;
        }
        if (corners.empty() || knee > corners.back()) corners.push_back(knee);
    }
    return corners;
}

std::vector<Vec2> conditionOpenStroke(const std::vector<Vec2>& points, double spacing,
                                      double cornerAngleDeg, std::vector<char>& corner,
                                      bool* smoothed) {
    if (smoothed) *smoothed = false;
    std::vector<std::size_t> breaks{0};
    for (std::size_t c : strokeCorners(points, 2.0 * spacing, cornerAngleDeg)) breaks.push_back(c);
    breaks.push_back(points.size() - 1);
    std::vector<Vec2> out{points.front()};
    corner.assign(1, 0);
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
        const std::vector<Vec2> piece(points.begin() + long(breaks[k]),
                                      points.begin() + long(breaks[k + 1]) + 1);
        std::vector<Vec2> even = piece;
        if (piece.size() > 2) {
            if (smoothed) *smoothed = true;
            even = resampleEvenly(piece, false, 0.5 * spacing, 1);
            smoothPolyline(even, false, {}, 6, false);
            // Drawn straight (within kStraightness of its length from its chord): made straight.
            // A hand's straight side still leans a few degrees near its corners after
            // smoothing, and the sweep reads those leans as the profile's direction.
            const Vec2 a = even.front(), chord = even.back() - even.front();
            const double length = chord.norm();
            double farthest = 0.0;
            for (const Vec2& p : even) {
                const Vec2 d = p - a;
                farthest = std::max(farthest, std::abs(chord.x() * d.y() - chord.y() * d.x()));
            }
            constexpr double kStraightness = 0.04;
            if (length > 0.0 && farthest <= kStraightness * length * length)
                even = {even.front(), even.back()};
        }
        for (std::size_t j = 1; j < even.size(); ++j) {
            out.push_back(even[j]);
            corner.push_back(j + 1 == even.size() && k + 2 < breaks.size() ? 1 : 0);
        }
    }
    return out;
}

}  // namespace shellforge
