// Constrained Delaunay triangulation of a polygonal domain, without Steiner points.
//
// Algorithm:
//   1. Validate the input (counts, indices, finite coordinates, coincident points, closed loops).
//   2. Delaunay triangulation of all points plus three far "enclosing" vertices: incremental
//      insertion in Hilbert-curve order, point location by a stochastic visibility walk from the
//      previous insertion, Lawson flips after each insertion.
//   3. Every boundary and constraint edge is inserted by removing the triangles it crosses and
//      re-triangulating the two pseudo-polygons on either side (Anglada's algorithm). The walk
//      along the edge detects crossings with earlier edges and points lying on the edge.
//   4. A global Lawson pass over the unconstrained edges makes the result constrained Delaunay
//      whatever the order of insertions was.
//   5. The domain is flooded from the left side of every boundary edge without crossing boundary
//      edges (constraints are crossed freely); whatever the flood does not reach is dropped.
//
// Every topological decision goes through orientation() and inCircle(), which are exact, so the
// triangulation is valid for any input that passes validation, however degenerate.
#include "mesh/constrained_triangulation.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace shellforge {
namespace {

// ---------------------------------------------------------------------------------------------
// Messages.

std::string number(double x) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);  // shortest round trip
    return std::string(buffer, result.ptr);
}

std::string coordinates(const Vec2& p) { return "(" + number(p.x()) + ", " + number(p.y()) + ")"; }

// ---------------------------------------------------------------------------------------------
// Triangulation data structure: triangles with counter-clockwise vertices v[0..2]; n[k] is the
// triangle across the edge opposite v[k] (from v[k+1] to v[k+2]), -1 outside the enclosing
// triangle; flags[k] describe that edge.

constexpr std::uint8_t kConstrained = 1;  // a boundary or constraint edge: never flipped
constexpr std::uint8_t kBoundary = 2;     // a boundary edge: the flood does not cross it

inline int next3(int k) { return k == 2 ? 0 : k + 1; }
inline int prev3(int k) { return k == 0 ? 2 : k - 1; }

inline std::uint64_t directedKey(int from, int to) {
    return (std::uint64_t(std::uint32_t(from)) << 32) | std::uint32_t(to);
}
inline std::uint64_t undirectedKey(int a, int b) {
    return a < b ? directedKey(a, b) : directedKey(b, a);
}

struct Triangle {
    std::array<int, 3> v{};
    std::array<int, 3> n{-1, -1, -1};
    std::array<std::uint8_t, 3> flags{};
    bool alive = true;
    std::uint32_t stamp = 0;  // marks the triangles of the cavity being re-triangulated
};

// An edge that must appear in the result: one per undirected boundary or constraint edge.
struct Segment {
    int a = 0;
    int b = 0;
    bool boundary = false;  // from domain.boundary (else from domain.constraints)
    int input = 0;          // its index in that list
};

class Triangulator {
public:
    explicit Triangulator(const PlanarDomain& domain)
        : domain_(domain), n_(int(domain.points.size())) {}

    std::vector<std::array<int, 3>> run() {
        validateInput();
        buildDelaunay();
        for (int s = 0; s < int(segments_.size()); ++s) insertSegment(s);
        restoreDelaunay();
        return collectDomain();
    }

private:
    // ----- messages
    std::string pointText(int i) const {
        return "point " + std::to_string(i) + " " + coordinates(domain_.points[std::size_t(i)]);
    }
    std::string boundaryText(int e) const {
        const auto& [a, b] = domain_.boundary[std::size_t(e)];
        return "boundary edge " + std::to_string(e) + " (" + pointText(a) + " -> " + pointText(b) +
               ")";
    }
    std::string constraintText(int c) const {
        const auto& [a, b] = domain_.constraints[std::size_t(c)];
        return "constraint " + std::to_string(c) + " (" + pointText(a) + " - " + pointText(b) + ")";
    }
    std::string segmentText(int s) const {
        const Segment& seg = segments_[std::size_t(s)];
        return seg.boundary ? boundaryText(seg.input) : constraintText(seg.input);
    }

    // ----- validation
    void validateInput() {
        const auto& points = domain_.points;
        if (n_ < 3) {
            throw TriangulationError("a domain needs at least 3 points, got " + std::to_string(n_));
        }
        for (int i = 0; i < n_; ++i) {
            const Vec2& p = points[std::size_t(i)];
            if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
                throw TriangulationError("point " + std::to_string(i) +
                                         " has a non-finite coordinate " + coordinates(p));
            }
        }
        std::vector<int> order(static_cast<std::size_t>(n_));
        std::iota(order.begin(), order.end(), 0);
        auto less = [&](int i, int j) {
            const Vec2 &p = points[std::size_t(i)], &q = points[std::size_t(j)];
            return p.x() < q.x() ||
                   (p.x() == q.x() && (p.y() < q.y() || (p.y() == q.y() && i < j)));
        };
        std::sort(order.begin(), order.end(), less);
        for (std::size_t k = 1; k < order.size(); ++k) {
            if (points[std::size_t(order[k - 1])] == points[std::size_t(order[k])]) {
                throw TriangulationError("points " + std::to_string(order[k - 1]) + " and " +
                                         std::to_string(order[k]) + " coincide at " +
                                         coordinates(points[std::size_t(order[k])]));
            }
        }

        auto checkEdge = [&](const std::string& kind, int e, const std::array<int, 2>& edge) {
            for (int end : edge) {
                if (end < 0 || end >= n_) {
                    throw TriangulationError(kind + " " + std::to_string(e) + " refers to point " +
                                             std::to_string(end) + ", but there are " +
                                             std::to_string(n_) + " points");
                }
            }
            if (edge[0] == edge[1]) {
                throw TriangulationError(kind + " " + std::to_string(e) + " joins " +
                                         pointText(edge[0]) + " to itself");
            }
        };
        if (domain_.boundary.empty()) throw TriangulationError("the domain has no boundary edges");

        std::vector<int> out(std::size_t(n_), 0), in(std::size_t(n_), 0);
        std::unordered_map<std::uint64_t, int> directed;
        for (int e = 0; e < int(domain_.boundary.size()); ++e) {
            const auto& edge = domain_.boundary[std::size_t(e)];
            checkEdge("boundary edge", e, edge);
            const auto [it, inserted] = directed.emplace(directedKey(edge[0], edge[1]), e);
            if (!inserted) {
                throw TriangulationError(boundaryText(e) + " repeats " + boundaryText(it->second));
            }
            ++out[std::size_t(edge[0])];
            ++in[std::size_t(edge[1])];
        }
        for (int i = 0; i < n_; ++i) {
            if (out[std::size_t(i)] != in[std::size_t(i)]) {
                throw TriangulationError("the boundary loops do not close at " + pointText(i) +
                                         ": " + std::to_string(out[std::size_t(i)]) +
                                         " boundary edge(s) leave it and " +
                                         std::to_string(in[std::size_t(i)]) + " enter it");
            }
        }
        for (int c = 0; c < int(domain_.constraints.size()); ++c) {
            checkEdge("constraint", c, domain_.constraints[std::size_t(c)]);
        }

        // One segment per undirected edge. A boundary edge listed in both directions is a slit
        // with the domain on both sides; a constraint repeating a boundary edge adds nothing.
        for (int e = 0; e < int(domain_.boundary.size()); ++e) {
            const auto& [a, b] = domain_.boundary[std::size_t(e)];
            if (segmentOf_.emplace(undirectedKey(a, b), int(segments_.size())).second) {
                segments_.push_back({a, b, true, e});
            }
        }
        for (int c = 0; c < int(domain_.constraints.size()); ++c) {
            const auto& [a, b] = domain_.constraints[std::size_t(c)];
            if (segmentOf_.emplace(undirectedKey(a, b), int(segments_.size())).second) {
                segments_.push_back({a, b, false, c});
            }
        }
        boundaryDirected_ = std::move(directed);
    }

    // ----- triangle storage
    int newTriangle() {
        if (!free_.empty()) {
            const int t = free_.back();
            free_.pop_back();
            tris_[std::size_t(t)] = Triangle{};
            return t;
        }
        tris_.emplace_back();
        return int(tris_.size()) - 1;
    }

    void freeTriangle(int t) {
        tris_[std::size_t(t)].alive = false;
        free_.push_back(t);
    }

    void setTriangle(int t, std::array<int, 3> v, std::array<int, 3> n,
                     std::array<std::uint8_t, 3> flags) {
        Triangle& T = tris_[std::size_t(t)];
        T.v = v;
        T.n = n;
        T.flags = flags;
        T.alive = true;
        for (int x : v) vertexTriangle_[std::size_t(x)] = t;
    }

    // Index k of the edge {x, y} of triangle t (the edge opposite v[k]).
    int edgeIndex(int t, int x, int y) const {
        const Triangle& T = tris_[std::size_t(t)];
        for (int k = 0; k < 3; ++k) {
            const int p = T.v[std::size_t(next3(k))], q = T.v[std::size_t(prev3(k))];
            if ((p == x && q == y) || (p == y && q == x)) return k;
        }
        throw std::logic_error("triangulateDomain: triangle does not have the expected edge");
    }

    int vertexIndex(int t, int x) const {
        const Triangle& T = tris_[std::size_t(t)];
        for (int k = 0; k < 3; ++k) {
            if (T.v[std::size_t(k)] == x) return k;
        }
        throw std::logic_error("triangulateDomain: triangle does not have the expected vertex");
    }

    // Points the neighbour across edge {x, y} back at t (nothing outside the enclosing triangle).
    void relink(int neighbour, int x, int y, int t) {
        if (neighbour < 0) return;
        tris_[std::size_t(neighbour)].n[std::size_t(edgeIndex(neighbour, x, y))] = t;
    }

    void markEdge(int t, int k, std::uint8_t flag) {
        Triangle& T = tris_[std::size_t(t)];
        T.flags[std::size_t(k)] |= flag;
        const int u = T.n[std::size_t(k)];
        if (u >= 0) {
            const int j = edgeIndex(u, T.v[std::size_t(next3(k))], T.v[std::size_t(prev3(k))]);
            tris_[std::size_t(u)].flags[std::size_t(j)] |= flag;
        }
    }

    const Vec2& P(int i) const { return pts_[std::size_t(i)]; }

    std::uint32_t nextRandom() {  // xorshift: reproducible, and enough to break walk cycles
        rng_ ^= rng_ << 13;
        rng_ ^= rng_ >> 17;
        rng_ ^= rng_ << 5;
        return rng_;
    }

    // Flips the edge opposite vertex k of t = (a, b, c), whose neighbour is (d, c, b). Afterwards
    // t = (a, b, d) and the neighbour u = (a, d, c); returns u.
    int flip(int t, int k) {
        const Triangle T = tris_[std::size_t(t)];
        const int a = T.v[std::size_t(k)], b = T.v[std::size_t(next3(k))],
                  c = T.v[std::size_t(prev3(k))];
        const int u = T.n[std::size_t(k)];
        const Triangle U = tris_[std::size_t(u)];
        const int j = edgeIndex(u, b, c);
        const int d = U.v[std::size_t(j)];
        // U = (d, c, b) starting at j.
        const int nBD = U.n[std::size_t(next3(j))], nDC = U.n[std::size_t(prev3(j))];
        const std::uint8_t fBD = U.flags[std::size_t(next3(j))],
                           fDC = U.flags[std::size_t(prev3(j))];
        const int nCA = T.n[std::size_t(next3(k))], nAB = T.n[std::size_t(prev3(k))];
        const std::uint8_t fCA = T.flags[std::size_t(next3(k))],
                           fAB = T.flags[std::size_t(prev3(k))];
        setTriangle(t, {a, b, d}, {nBD, u, nAB}, {fBD, 0, fAB});
        setTriangle(u, {a, d, c}, {nDC, nCA, t}, {fDC, fCA, 0});
        relink(nBD, b, d, t);
        relink(nCA, c, a, u);
        return u;
    }

    // ----- Delaunay triangulation of the points
    void buildDelaunay() {
        pts_ = domain_.points;
        double minX = pts_[0].x(), maxX = minX, minY = pts_[0].y(), maxY = minY;
        for (const Vec2& p : domain_.points) {
            minX = std::min(minX, p.x());
            maxX = std::max(maxX, p.x());
            minY = std::min(minY, p.y());
            maxY = std::max(maxY, p.y());
        }
        const double cx = 0.5 * (minX + maxX), cy = 0.5 * (minY + maxY);
        const double span = std::max(maxX - minX, maxY - minY);
        // Far enough that it never gets in the way; the predicates are exact, so its size costs
        // no precision. It is removed by the flood (it is outside every boundary loop).
        pts_.emplace_back(cx - 40.0 * span, cy - 30.0 * span);
        pts_.emplace_back(cx + 40.0 * span, cy - 30.0 * span);
        pts_.emplace_back(cx, cy + 40.0 * span);
        vertexTriangle_.assign(std::size_t(n_ + 3), -1);
        tris_.reserve(std::size_t(2 * n_ + 16));
        const int root = newTriangle();
        setTriangle(root, {n_, n_ + 1, n_ + 2}, {-1, -1, -1}, {0, 0, 0});
        for (int i = 0; i < n_; ++i) {
            if (orientation(P(n_), P(n_ + 1), P(i)) <= 0 ||
                orientation(P(n_ + 1), P(n_ + 2), P(i)) <= 0 ||
                orientation(P(n_ + 2), P(n_), P(i)) <= 0) {
                throw std::logic_error("triangulateDomain: enclosing triangle too small");
            }
        }

        int hint = root;
        for (int p : insertionOrder()) hint = insertPoint(p, hint);
    }

    // Points along a Hilbert curve, so that each walk starts next to where the last one ended.
    std::vector<int> insertionOrder() const {
        double minX = P(0).x(), maxX = minX, minY = P(0).y(), maxY = minY;
        for (int i = 0; i < n_; ++i) {
            minX = std::min(minX, P(i).x());
            maxX = std::max(maxX, P(i).x());
            minY = std::min(minY, P(i).y());
            maxY = std::max(maxY, P(i).y());
        }
        const double span = std::max(maxX - minX, maxY - minY);
        constexpr std::uint32_t kSide = 1u << 16;
        std::vector<std::pair<std::uint64_t, int>> keyed(static_cast<std::size_t>(n_));
        for (int i = 0; i < n_; ++i) {
            auto cell = [&](double x, double lo) {
                const double t = span > 0 ? (x - lo) / span : 0.0;
                return std::min(kSide - 1, std::uint32_t(std::max(0.0, t) * (kSide - 1)));
            };
            keyed[std::size_t(i)] = {
                hilbertIndex(cell(P(i).x(), minX), cell(P(i).y(), minY), kSide), i};
        }
        std::sort(keyed.begin(), keyed.end());
        std::vector<int> order;
        order.reserve(keyed.size());
        for (const auto& entry : keyed) order.push_back(entry.second);
        return order;
    }

    // Position of cell (x, y) along the Hilbert curve filling a side x side grid: descend the
    // quadrants, each level rotating/reflecting the sub-square so the curve stays continuous.
    static std::uint64_t hilbertIndex(std::uint32_t x, std::uint32_t y, std::uint32_t side) {
        std::uint64_t index = 0;
        for (std::uint32_t half = side / 2; half > 0; half /= 2) {
            const std::uint32_t qx = (x & half) ? 1 : 0, qy = (y & half) ? 1 : 0;
            index += std::uint64_t(half) * half * ((3 * qx) ^ qy);
            if (qy == 0) {
                if (qx == 1) {
                    x = side - 1 - x;
                    y = side - 1 - y;
                }
                std::swap(x, y);
            }
        }
        return index;
    }

    // A triangle containing point p (inside or on its boundary): a visibility walk from start
    // that tries the edges in random order (so it cannot cycle) and never re-tests the edge it
    // came through.
    int locate(int p, int start) {
        const Vec2& q = P(p);
        int t = start, previous = -1;
        const long maxSteps = 8L * long(tris_.size()) + 64;
        for (long step = 0; step < maxSteps; ++step) {
            const Triangle& T = tris_[std::size_t(t)];
            const int first = int(nextRandom() % 3);
            int target = -1;
            for (int j = 0; j < 3; ++j) {
                const int k = (first + j) % 3;
                const int neighbour = T.n[std::size_t(k)];
                if (previous >= 0 && neighbour == previous) continue;
                if (orientation(P(T.v[std::size_t(next3(k))]), P(T.v[std::size_t(prev3(k))]), q) <
                    0) {
                    target = neighbour;
                    if (target < 0) {
                        throw std::logic_error(
                            "triangulateDomain: walk left the enclosing triangle");
                    }
                    break;
                }
            }
            if (target < 0) return t;
            previous = t;
            t = target;
        }
        // Unreachable with exact predicates; a scan keeps a bug from becoming a hang.
        for (int s = 0; s < int(tris_.size()); ++s) {
            const Triangle& T = tris_[std::size_t(s)];
            if (T.alive && orientation(P(T.v[0]), P(T.v[1]), q) >= 0 &&
                orientation(P(T.v[1]), P(T.v[2]), q) >= 0 &&
                orientation(P(T.v[2]), P(T.v[0]), q) >= 0) {
                return s;
            }
        }
        throw std::logic_error("triangulateDomain: point location failed");
    }

    int insertPoint(int p, int hint) {
        const int t = locate(p, hint);
        const Triangle& T = tris_[std::size_t(t)];
        std::array<int, 3> side{};
        int zeros = 0, zeroEdge = -1;
        for (int k = 0; k < 3; ++k) {
            side[std::size_t(k)] =
                orientation(P(T.v[std::size_t(next3(k))]), P(T.v[std::size_t(prev3(k))]), P(p));
            if (side[std::size_t(k)] == 0) {
                ++zeros;
                zeroEdge = k;
            }
        }
        std::vector<int> stack;
        if (zeros >= 2) {  // on a vertex; validation already rejected coincident points
            int vertex = -1;
            for (int k = 0; k < 3; ++k) {
                if (side[std::size_t(k)] != 0) vertex = T.v[std::size_t(k)];
            }
            throw TriangulationError("points " + std::to_string(p) + " and " +
                                     std::to_string(vertex) + " coincide at " + coordinates(P(p)));
        } else if (zeros == 1) {
            splitEdge(t, zeroEdge, p, stack);
        } else {
            splitTriangle(t, p, stack);
        }
        // Lawson: every triangle on the stack has p as v[0]; check the edge opposite p.
        while (!stack.empty()) {
            const int s = stack.back();
            stack.pop_back();
            const Triangle& S = tris_[std::size_t(s)];
            const int u = S.n[0];
            if (u < 0 || (S.flags[0] & kConstrained)) continue;
            const int d = tris_[std::size_t(u)].v[std::size_t(edgeIndex(u, S.v[1], S.v[2]))];
            if (inCircle(P(S.v[0]), P(S.v[1]), P(S.v[2]), P(d)) > 0) {
                const int w = flip(s, 0);
                stack.push_back(s);
                stack.push_back(w);
            }
        }
        return vertexTriangle_[std::size_t(p)];
    }

    // p strictly inside t = (a, b, c): three triangles (p, b, c), (p, c, a), (p, a, b).
    void splitTriangle(int t, int p, std::vector<int>& stack) {
        const Triangle T = tris_[std::size_t(t)];
        const int a = T.v[0], b = T.v[1], c = T.v[2];
        const int t1 = newTriangle(), t2 = newTriangle();
        setTriangle(t, {p, b, c}, {T.n[0], t1, t2}, {T.flags[0], 0, 0});
        setTriangle(t1, {p, c, a}, {T.n[1], t2, t}, {T.flags[1], 0, 0});
        setTriangle(t2, {p, a, b}, {T.n[2], t, t1}, {T.flags[2], 0, 0});
        relink(T.n[1], c, a, t1);
        relink(T.n[2], a, b, t2);
        stack.insert(stack.end(), {t, t1, t2});
    }

    // p on the edge opposite vertex k of t = (a, b, c), whose neighbour is (d, c, b): four
    // triangles (p, c, a), (p, a, b), (p, b, d), (p, d, c).
    void splitEdge(int t, int k, int p, std::vector<int>& stack) {
        const Triangle T = tris_[std::size_t(t)];
        const int a = T.v[std::size_t(k)], b = T.v[std::size_t(next3(k))],
                  c = T.v[std::size_t(prev3(k))];
        const int u = T.n[std::size_t(k)];
        if (u < 0) throw std::logic_error("triangulateDomain: point on the enclosing triangle");
        const Triangle U = tris_[std::size_t(u)];
        const int j = edgeIndex(u, b, c);
        const int d = U.v[std::size_t(j)];
        const std::uint8_t split = T.flags[std::size_t(k)];  // carried onto both halves
        const int nCA = T.n[std::size_t(next3(k))], nAB = T.n[std::size_t(prev3(k))];
        const std::uint8_t fCA = T.flags[std::size_t(next3(k))],
                           fAB = T.flags[std::size_t(prev3(k))];
        const int nBD = U.n[std::size_t(next3(j))], nDC = U.n[std::size_t(prev3(j))];
        const std::uint8_t fBD = U.flags[std::size_t(next3(j))],
                           fDC = U.flags[std::size_t(prev3(j))];
        const int t1 = t, t2 = newTriangle(), t3 = u, t4 = newTriangle();
        setTriangle(t1, {p, c, a}, {nCA, t2, t4}, {fCA, 0, split});
        setTriangle(t2, {p, a, b}, {nAB, t3, t1}, {fAB, split, 0});
        setTriangle(t3, {p, b, d}, {nBD, t4, t2}, {fBD, 0, split});
        setTriangle(t4, {p, d, c}, {nDC, t1, t3}, {fDC, split, 0});
        relink(nCA, c, a, t1);
        relink(nAB, a, b, t2);
        relink(nBD, b, d, t3);
        relink(nDC, d, c, t4);
        stack.insert(stack.end(), {t1, t2, t3, t4});
    }

    // ----- segment insertion
    static bool sameDirection(const Vec2& a, const Vec2& p, const Vec2& b) {
        auto compare = [](double x, double y) { return (x > y) - (x < y); };
        return compare(p.x(), a.x()) == compare(b.x(), a.x()) &&
               compare(p.y(), a.y()) == compare(b.y(), a.y());
    }

    [[noreturn]] void throwThrough(int s, int point) const {
        const Segment& seg = segments_[std::size_t(s)];
        throw TriangulationError(segmentText(s) + " passes through " + pointText(point), {point, seg.a, seg.b});
    }

    // Segment insertion in four steps: where the segment leaves its first end, the walk along
    // it through the triangles it crosses (the cavity), the cavity taken out, and the two
    // pseudo-polygons on either side of the segment triangulated into it.
    void insertSegment(int s) {
        const Segment seg = segments_[std::size_t(s)];
        const std::uint8_t flag = kConstrained | (seg.boundary ? kBoundary : 0);
        const SegmentStart start = segmentStart(s);
        if (start.edge >= 0) return markEdge(start.triangle, start.edge, flag);  // already there
        SegmentCavity cavity = walkAlong(s, start);
        const std::vector<RimEdge> rim = takeOutCavity(cavity.crossed);
        std::vector<std::array<int, 3>> pieces;
        triangulatePseudoPolygon(cavity.leftChain, pieces);
        std::reverse(cavity.rightChain.begin(), cavity.rightChain.end());  // left of b->a
        triangulatePseudoPolygon(cavity.rightChain, pieces);
        const std::vector<int> ids = fillCavity(pieces, rim);
        // The first piece of the left polygon is (a, b, c): a-b is its edge 2.
        markEdge(ids[0], 2, flag);
    }

    // The triangle around segment s's end a whose corner at a contains the direction to b:
    // either a-b is one of its edges already, or the segment leaves a through it, between its
    // two other vertices.
    struct SegmentStart {
        int triangle = -1;
        int edge = -1;              // >= 0: a-b is this edge of the triangle
        int left = -1, right = -1;  // else: the vertices on the segment's left and right
    };
    SegmentStart segmentStart(int s) const {
        const int a = segments_[std::size_t(s)].a, b = segments_[std::size_t(s)].b;
        int t = vertexTriangle_[std::size_t(a)];
        for (std::size_t guard = 0; guard <= tris_.size(); ++guard) {
            const Triangle& T = tris_[std::size_t(t)];
            const int i = vertexIndex(t, a);
            const int p = T.v[std::size_t(next3(i))], q = T.v[std::size_t(prev3(i))];
            if (p == b) return {t, prev3(i), -1, -1};
            if (q == b) return {t, next3(i), -1, -1};
            const int sideP = orientation(P(a), P(p), P(b));
            if (sideP == 0 && sameDirection(P(a), P(p), P(b))) throwThrough(s, p);
            const int sideQ = orientation(P(a), P(q), P(b));
            if (sideQ == 0 && sameDirection(P(a), P(q), P(b))) throwThrough(s, q);
            if (sideP > 0 && sideQ < 0) return {t, -1, q, p};
            t = T.n[std::size_t(next3(i))];  // counter-clockwise around a
        }
        throw std::logic_error("triangulateDomain: no triangle around a segment's end");
    }

    // The triangles segment s crosses, from its start to b, and the vertices on its left and
    // right from a to b (the two pseudo-polygons' chains). Throws TriangulationError when the
    // segment crosses a boundary or constraint edge or passes through a point.
    struct SegmentCavity {
        std::vector<int> crossed;
        std::vector<int> leftChain, rightChain;
    };
    SegmentCavity walkAlong(int s, const SegmentStart& start) const {
        const int a = segments_[std::size_t(s)].a, b = segments_[std::size_t(s)].b;
        int left = start.left, right = start.right;
        SegmentCavity cavity{{start.triangle}, {a, left}, {a, right}};
        int current = start.triangle;
        for (;;) {
            const Triangle& C = tris_[std::size_t(current)];
            const int k = edgeIndex(current, left, right);
            if (C.flags[std::size_t(k)] & kConstrained) {
                const int other = segmentOf_.at(undirectedKey(left, right));
                const Segment& o = segments_[std::size_t(other)];
                throw TriangulationError(segmentText(s) + " crosses " + segmentText(other), {a, b, o.a, o.b});
            }
            const int next = C.n[std::size_t(k)];
            if (next < 0)
                throw std::logic_error("triangulateDomain: segment left the triangulation");
            const int w = tris_[std::size_t(next)].v[std::size_t(edgeIndex(next, left, right))];
            cavity.crossed.push_back(next);
            if (w == b) break;
            const int side = orientation(P(a), P(b), P(w));
            if (side == 0) throwThrough(s, w);
            if (side > 0) {
                left = w;
                cavity.leftChain.push_back(w);
            } else {
                right = w;
                cavity.rightChain.push_back(w);
            }
            current = next;
        }
        cavity.leftChain.push_back(b);
        cavity.rightChain.push_back(b);
        return cavity;
    }

    // An edge of a cavity's rim, keyed by its direction as seen from inside the cavity.
    struct RimEdge {
        std::uint64_t key;
        int outside;  // the triangle beyond it (-1 outside the enclosing triangle)
        std::uint8_t flags;
    };
    // Frees the `crossed` triangles and returns the cavity's rim (their edges whose neighbour
    // is not crossed), sorted by key.
    std::vector<RimEdge> takeOutCavity(const std::vector<int>& crossed) {
        ++stamp_;
        for (int c : crossed) tris_[std::size_t(c)].stamp = stamp_;
        std::vector<RimEdge> rim;
        for (int c : crossed) {
            const Triangle& C = tris_[std::size_t(c)];
            for (int k = 0; k < 3; ++k) {
                const int nb = C.n[std::size_t(k)];
                if (nb >= 0 && tris_[std::size_t(nb)].stamp == stamp_) continue;
                rim.push_back({directedKey(C.v[std::size_t(next3(k))], C.v[std::size_t(prev3(k))]),
                               nb, C.flags[std::size_t(k)]});
            }
        }
        for (int c : crossed) freeTriangle(c);
        std::sort(rim.begin(), rim.end(),
                  [](const RimEdge& x, const RimEdge& y) { return x.key < y.key; });
        return rim;
    }

    // The cavity's new triangles `pieces`, glued in: each new edge either lies on the rim
    // (linked to the outside, with the rim edge's flags) or is shared by two new triangles.
    // Returns their ids, in the order of `pieces`.
    std::vector<int> fillCavity(const std::vector<std::array<int, 3>>& pieces,
                                const std::vector<RimEdge>& rim) {
        std::vector<int> ids;
        ids.reserve(pieces.size());
        for (const auto& piece : pieces) {
            if (orientation(P(piece[0]), P(piece[1]), P(piece[2])) <= 0) {
                throw std::logic_error("triangulateDomain: cavity triangle not counter-clockwise");
            }
            const int id = newTriangle();
            setTriangle(id, piece, {-1, -1, -1}, {0, 0, 0});
            ids.push_back(id);
        }
        struct Inner {
            std::uint64_t key;
            int tri;
            int edge;
        };
        std::vector<Inner> inner;
        for (int id : ids) {
            for (int k = 0; k < 3; ++k) {
                Triangle& N = tris_[std::size_t(id)];
                const int from = N.v[std::size_t(next3(k))], to = N.v[std::size_t(prev3(k))];
                const std::uint64_t key = directedKey(from, to);
                const auto it =
                    std::lower_bound(rim.begin(), rim.end(), key,
                                     [](const RimEdge& r, std::uint64_t x) { return r.key < x; });
                if (it != rim.end() && it->key == key) {
                    N.n[std::size_t(k)] = it->outside;
                    N.flags[std::size_t(k)] = it->flags;
                    relink(it->outside, from, to, id);
                } else {
                    inner.push_back({key, id, k});
                }
            }
        }
        std::sort(inner.begin(), inner.end(),
                  [](const Inner& x, const Inner& y) { return x.key < y.key; });
        for (const Inner& half : inner) {
            const std::uint64_t reverse = (half.key << 32) | (half.key >> 32);
            const auto it =
                std::lower_bound(inner.begin(), inner.end(), reverse,
                                 [](const Inner& r, std::uint64_t x) { return r.key < x; });
            if (it == inner.end() || it->key != reverse) {
                throw std::logic_error("triangulateDomain: cavity re-triangulation left a gap");
            }
            tris_[std::size_t(half.tri)].n[std::size_t(half.edge)] = it->tri;
        }
        return ids;
    }

    // Triangulates the pseudo-polygon chain[0], ..., chain.back() closed by the edge from
    // chain.back() to chain[0], all inner vertices strictly left of chain[0] -> chain.back():
    // the vertex c whose circle with the base contains no other chain vertex forms a triangle
    // with the base, and the two sub-chains on either side of it are done the same way. The
    // result is the constrained Delaunay triangulation of the polygon (Anglada).
    void triangulatePseudoPolygon(const std::vector<int>& chain,
                                  std::vector<std::array<int, 3>>& out) const {
        std::vector<std::pair<int, int>> ranges{{0, int(chain.size()) - 1}};
        while (!ranges.empty()) {
            const auto [lo, hi] = ranges.back();
            ranges.pop_back();
            if (hi - lo < 2) continue;
            const int first = chain[std::size_t(lo)], last = chain[std::size_t(hi)];
            int c = lo + 1;
            for (int i = lo + 2; i < hi; ++i) {
                if (inCircle(P(first), P(last), P(chain[std::size_t(c)]),
                             P(chain[std::size_t(i)])) > 0) {
                    c = i;
                }
            }
            out.push_back({first, last, chain[std::size_t(c)]});
            ranges.push_back({c, hi});
            ranges.push_back({lo, c});
        }
    }

    // ----- Delaunay restoration and domain extraction
    void restoreDelaunay() {
        std::vector<std::pair<int, int>> stack;
        for (int t = 0; t < int(tris_.size()); ++t) {
            if (!tris_[std::size_t(t)].alive) continue;
            for (int k = 0; k < 3; ++k) stack.emplace_back(t, k);
        }
        while (!stack.empty()) {
            const auto [t, k] = stack.back();
            stack.pop_back();
            const Triangle& T = tris_[std::size_t(t)];
            const int u = T.n[std::size_t(k)];
            if (!T.alive || u < 0 || (T.flags[std::size_t(k)] & kConstrained)) continue;
            const int d = tris_[std::size_t(u)].v[std::size_t(
                edgeIndex(u, T.v[std::size_t(next3(k))], T.v[std::size_t(prev3(k))]))];
            if (inCircle(P(T.v[0]), P(T.v[1]), P(T.v[2]), P(d)) > 0) {
                const int w = flip(t, k);
                // t = (a, b, d): edges b-d (0) and a-b (2); w = (a, d, c): d-c (0) and c-a (1).
                stack.emplace_back(t, 0);
                stack.emplace_back(t, 2);
                stack.emplace_back(w, 0);
                stack.emplace_back(w, 1);
            }
        }
    }

    // The triangle with the directed edge from -> to, and that edge's index in it.
    std::pair<int, int> findDirectedEdge(int from, int to) const {
        int t = vertexTriangle_[std::size_t(from)];
        for (std::size_t guard = 0; guard <= tris_.size(); ++guard) {
            const Triangle& T = tris_[std::size_t(t)];
            const int i = vertexIndex(t, from);
            if (T.v[std::size_t(next3(i))] == to) return {t, prev3(i)};
            t = T.n[std::size_t(next3(i))];
        }
        throw std::logic_error("triangulateDomain: an inserted edge is missing");
    }

    std::vector<std::array<int, 3>> collectDomain() const {
        // label[t]: the boundary edge whose flood reached t, -1 if none did.
        std::vector<int> label(tris_.size(), -1);
        std::vector<int> stack;
        for (int e = 0; e < int(domain_.boundary.size()); ++e) {
            const auto& [a, b] = domain_.boundary[std::size_t(e)];
            const int seed = findDirectedEdge(a, b).first;
            if (label[std::size_t(seed)] >= 0) continue;
            label[std::size_t(seed)] = e;
            stack.push_back(seed);
            while (!stack.empty()) {
                const int t = stack.back();
                stack.pop_back();
                const Triangle& T = tris_[std::size_t(t)];
                for (int k = 0; k < 3; ++k) {
                    if (T.v[std::size_t(k)] >= n_) {
                        throw TriangulationError(
                            "the region on the left of " + boundaryText(e) +
                            " is unbounded: outer loops must run counter-clockwise and holes "
                            "clockwise");
                    }
                }
                for (int k = 0; k < 3; ++k) {
                    const int u = T.n[std::size_t(k)];
                    if ((T.flags[std::size_t(k)] & kBoundary) || u < 0 ||
                        label[std::size_t(u)] >= 0) {
                        continue;
                    }
                    label[std::size_t(u)] = e;
                    stack.push_back(u);
                }
            }
        }
        for (int e = 0; e < int(domain_.boundary.size()); ++e) {
            const auto& [a, b] = domain_.boundary[std::size_t(e)];
            if (boundaryDirected_.count(directedKey(b, a))) continue;  // a slit: both sides in
            const int rightSide = findDirectedEdge(b, a).first;
            if (label[std::size_t(rightSide)] >= 0) {
                throw TriangulationError(
                    "the domain lies on both sides of " + boundaryText(e) +
                    ": a loop runs the wrong way (outer loops counter-clockwise, holes "
                    "clockwise) or the loops are not nested consistently");
            }
        }
        for (const Segment& seg : segments_) {
            if (seg.boundary) continue;
            if (label[std::size_t(findDirectedEdge(seg.a, seg.b).first)] < 0 ||
                label[std::size_t(findDirectedEdge(seg.b, seg.a).first)] < 0) {
                throw TriangulationError(constraintText(seg.input) + " lies outside the domain", {seg.a, seg.b});
            }
        }
        std::vector<bool> used(std::size_t(n_), false);
        std::vector<std::array<int, 3>> result;
        for (int t = 0; t < int(tris_.size()); ++t) {
            const Triangle& T = tris_[std::size_t(t)];
            if (!T.alive || label[std::size_t(t)] < 0) continue;
            result.push_back(T.v);
            for (int x : T.v) used[std::size_t(x)] = true;
        }
        for (int i = 0; i < n_; ++i) {
            if (!used[std::size_t(i)]) {
                throw TriangulationError(pointText(i) +
                                             " lies outside the domain (beyond the outer boundary or "
                                             "inside a hole); every point must be inside or on the "
                                             "boundary",
                                         {i});
            }
        }
        return result;
    }

    const PlanarDomain& domain_;
    const int n_;
    std::vector<Vec2> pts_;  // the input points, then the three enclosing vertices
    std::vector<Triangle> tris_;
    std::vector<int> free_;
    std::vector<int> vertexTriangle_;  // a live triangle around each vertex
    std::vector<Segment> segments_;
    std::unordered_map<std::uint64_t, int> segmentOf_;         // undirected edge -> segment
    std::unordered_map<std::uint64_t, int> boundaryDirected_;  // directed edge -> boundary index
    std::uint32_t stamp_ = 0;
    std::uint32_t rng_ = 0x9e3779b9u;
};

}  // namespace

std::vector<std::array<int, 3>> triangulateDomain(const PlanarDomain& domain) {
    return Triangulator(domain).run();
}

}  // namespace shellforge
