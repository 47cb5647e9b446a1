#include "ops/intersect_mixed.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>

#include <Eigen/Dense>

#include "geometry/format.h"
#include "geometry/stopwatch.h"
#include "mesh/constrained_triangulation.h"
#include "mesh/facet_shell.h"
#include "mesh/mesh_checkpoint.h"
#include "mesh/quality.h"
#include "ops/intersection_curves.h"
#include "ops/surface_newton.h"
#include "ops/trim_remesh.h"

namespace shellforge {
namespace {

using FH = TriMesh::FaceHandle;
using VH = TriMesh::VertexHandle;

using EdgeKey = std::uint64_t;
EdgeKey edgeKey(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// The faceted mesh as plain triangles (every live face, in face order), with the region of each
// triangle and its earlier trimming edges (point index pairs), so that a rebuild keeps them.
struct FacetInput {
    FacetMesh facets;
    std::vector<int> region;
    std::vector<std::array<int, 2>> trimming;
};

FacetInput facetInput(const ShellMesh& shell) {
    const TriMesh& m = shell.mesh();
    FacetInput in;
    std::vector<int> index(m.n_vertices(), -1);
    for (const FH f : m.faces()) {
        std::array<int, 3> tri{};
        int k = 0;
        for (const VH v : m.fv_range(f)) {
            int& i = index[std::size_t(v.idx())];
            if (i < 0) {
                i = int(in.facets.points.size());
                in.facets.points.push_back(shell.position(v));
            }
            tri[std::size_t(k++)] = i;
        }
        in.facets.triangles.push_back(tri);
        in.region.push_back(shell.faceRegion(f));
    }
    for (const auto e : m.edges()) {
        if (!(shell.edgeFlags(e) & EdgeOnTrimming)) continue;
        const auto h = m.halfedge_handle(e, 0);
        const int a = index[std::size_t(m.from_vertex_handle(h).idx())];
        const int b = index[std::size_t(m.to_vertex_handle(h).idx())];
        if (a >= 0 && b >= 0) in.trimming.push_back({std::min(a, b), std::max(a, b)});
    }
    return in;
}

// A curve node: on the exact surface at uv, on the facets either on the edge (p0, p1) of the
// faceted input (a crossing) or inside facet `face`.
struct Node {
    Vec3 position = Vec3::Zero();
    Vec2 uv = Vec2::Zero();
    int face = -1;         // the facet holding an inner node
    int p0 = -1, p1 = -1;  // the facet edge holding a crossing node (point indices)
    double t = 0.0;        // along p0 -> p1
    bool onExactBorder = false;  // an open curve's end on the exact surface's boundary (inner node)
};

struct MixedCurve {
    std::vector<Node> nodes;
    std::vector<int> segmentFace;  // per segment i -> i+1 (closed: and last -> first)
    bool closed = true;
};

class Solver {
public:
    Solver(const Surface& s, const ShellMesh& mesh, double size, std::string names)
        : m_s(s), m_mesh(mesh), m_size(size), m_names(std::move(names)) {}

    [[noreturn]] void fail(const std::string& what, const Vec3& where) const {
        throw IntersectionError(m_names + ": " + what + " near " + formatPoint(where, 6));
    }

    // A start (u,v) for p: interpolated on the exact mesh's nearest face.
    Vec2 startUv(const Vec3& p) const {
        const FH f = m_mesh.nearestFace(p);
        if (!f.is_valid()) fail("the exact surface's mesh has no faces", p);
        const auto uv = m_mesh.faceUv(f);
        std::array<Vec3, 3> c;
        int k = 0;
        for (const VH v : m_mesh.mesh().fv_range(f)) c[std::size_t(k++)] = m_mesh.position(v);
        const Vec3 e1 = c[1] - c[0], e2 = c[2] - c[0], d = p - c[0];
        const double a11 = e1.dot(e1), a12 = e1.dot(e2), a22 = e2.dot(e2);
        const double det = a11 * a22 - a12 * a12;
        double b1 = 1.0 / 3.0, b2 = 1.0 / 3.0;
        if (det > 0.0) {
            b1 = (a22 * e1.dot(d) - a12 * e2.dot(d)) / det;
            b2 = (a11 * e2.dot(d) - a12 * e1.dot(d)) / det;
        }
        b1 = std::clamp(b1, 0.0, 1.0);
        b2 = std::clamp(b2, 0.0, 1.0 - b1);
        return uv[0] + b1 * (uv[1] - uv[0]) + b2 * (uv[2] - uv[0]);
    }

    Vec2 clampUv(Vec2 uv) const {
        if (!m_s.periodicU()) uv.x() = std::clamp(uv.x(), 0.0, 1.0);
        if (!m_s.periodicV()) uv.y() = std::clamp(uv.y(), 0.0, 1.0);
        return uv;
    }

    // S(u,v) = a + t (b - a): Newton in (u, v, t), damped, from (uv, t). The node on the edge;
    // nullopt where the root lies beyond a non-periodic bound of S (the facet edge crosses S's
    // continuation, not S); a failure otherwise.
    // `da`, `db`: the corners' signed distances to S (opposite signs), for the bracketing
    // fallback where Newton from (uv, t) does not converge.
    std::optional<Node> onEdge(const Vec3& a, const Vec3& b, int pa, int pb, Vec2 uv, double t, double da,
                               double db, Vec2* boundUv = nullptr) const {
        const Vec3 d = b - a;
        auto residual = [&](const Vec2& w, double s) { return Vec3(m_s.point(w.x(), w.y()) - a - s * d); };
        Vec3 r = residual(uv, t);
        newtonOnEdge(a, d, uv, t, r);
        if (!(r.norm() <= kAccept * m_size)) {
            // Regula falsi (Illinois) on the signed distance along the edge, which the corners
            // bracket, then Newton again from there.
            double t0 = 0.0, t1 = 1.0, g0 = da, g1 = db;
            Vec2 w = uv;
            int side = -1;  // which end moved last (Illinois: halve the other's value)
            for (int it = 0; it < 200; ++it) {
                const double s = std::clamp((t0 * g1 - t1 * g0) / (g1 - g0), 0.0, 1.0);
                const Vec3 p = a + s * d;
                const SurfaceProjection proj = projectOntoSurface(m_s, p, w, kExact * m_size);
                if (proj.status != SolveStatus::Converged && proj.status != SolveStatus::LeftDomain) break;
                w = proj.uv;
                const double g = (p - proj.point).dot(m_s.normal(w.x(), w.y()));
                if (!std::isfinite(g)) break;
                uv = w;
                t = s;
                if (std::abs(g) <= kExact * m_size || std::abs(t1 - t0) <= 1e-16) break;
                if ((g >= 0.0) == (g1 >= 0.0)) {
                    t1 = s;
                    g1 = g;
                    if (side == 1) g0 /= 2.0;
                    side = 1;
                } else {
                    t0 = s;
                    g0 = g;
                    if (side == 0) g1 /= 2.0;
                    side = 0;
                }
            }
            r = residual(uv, t);
            newtonOnEdge(a, d, uv, t, r);
        }
        if (boundUv) *boundUv = uv;
        return edgeNode(a, b, pa, pb, uv, t, r);
    }

    void newtonOnEdge(const Vec3& a, const Vec3& d, Vec2& uv, double& t, Vec3& r) const {
        auto residual = [&](const Vec2& w, double s) { return Vec3(m_s.point(w.x(), w.y()) - a - s * d); };
        for (int it = 0; it < 60 && r.norm() > kExact * m_size; ++it) {
            Vec3 p, su, sv;
            m_s.evaluate(uv.x(), uv.y(), p, su, sv);
            Eigen::Matrix3d j;
            j.col(0) = su;
            j.col(1) = sv;
            j.col(2) = -d;
            const Eigen::Vector3d step = j.colPivHouseholderQr().solve(-r);
            if (!step.allFinite()) break;
            double damping = 1.0;
            bool improved = false;
            for (int h = 0; h < 30; ++h, damping *= 0.5) {
                const Vec2 w = clampUv(uv + damping * step.head<2>());
                // t stays on the edge: the corners' sides bracket a root there, and a line
                // may cross S again beyond them.
                const double s = std::clamp(t + damping * step.z(), 0.0, 1.0);
                const Vec3 rw = residual(w, s);
                if (rw.norm() < r.norm()) {
                    uv = w;
                    t = s;
                    r = rw;
                    improved = true;
                    break;
                }
            }
            if (!improved) break;
        }
    }

    std::optional<Node> edgeNode(const Vec3& a, const Vec3& b, int pa, int pb, const Vec2& uv, double t,
                                 const Vec3& r) const {
        if (!(r.norm() <= kAccept * m_size)) {
            if (onBound(uv)) return std::nullopt;
            fail("the exact surface's crossing of the facet edge " + formatPoint(a, 6) + " - " + formatPoint(b, 6) +
                     " cannot be solved (a tangency there)",
                 (a + b) / 2.0);
        }
        if (t < -kAccept || t > 1.0 + kAccept)
            fail("the exact surface crosses the facet edge " + formatPoint(a, 6) + " - " + formatPoint(b, 6) +
                     " outside it (the edge is nearly tangent to it)",
                 (a + b) / 2.0);
        Node n;
        n.uv = uv;
        n.position = m_s.point(uv.x(), uv.y());
        n.p0 = pa;
        n.p1 = pb;
        n.t = std::clamp(t, 0.0, 1.0);
        return n;
    }

    // The point of S in the plane (origin, normal) and in the plane through q normal to
    // `direction`: Newton in (u, v), damped, from uv.
    Node onPlane(const Vec3& origin, const Vec3& normal, const Vec3& q, const Vec3& direction, Vec2 uv, int face) const {
        auto residual = [&](const Vec2& w) {
            const Vec3 p = m_s.point(w.x(), w.y());
            return Eigen::Vector2d(normal.dot(p - origin), direction.dot(p - q));
        };
        Eigen::Vector2d r = residual(uv);
        for (int it = 0; it < 60 && r.norm() > kExact * m_size; ++it) {
            Vec3 p, su, sv;
            m_s.evaluate(uv.x(), uv.y(), p, su, sv);
            Eigen::Matrix2d j;
            j << normal.dot(su), normal.dot(sv), direction.dot(su), direction.dot(sv);
            const Eigen::Vector2d step = j.colPivHouseholderQr().solve(-r);
            if (!step.allFinite()) break;
            double damping = 1.0;
            bool improved = false;
            for (int h = 0; h < 30; ++h, damping *= 0.5) {
                const Vec2 w = clampUv(uv + damping * step);
                const Eigen::Vector2d rw = residual(w);
                if (rw.norm() < r.norm()) {
                    uv = w;
                    r = rw;
                    improved = true;
                    break;
                }
            }
            if (!improved) break;
        }
        if (!(r.norm() <= kAccept * m_size)) fail("a curve node on the exact surface and a facet's plane cannot be solved", q);
        Node n;
        n.uv = uv;
        n.position = m_s.point(uv.x(), uv.y());
        n.face = face;
        return n;
    }

    // Where S's boundary (the non-periodic parameter bound `boundUv` is pinned on) meets the
    // plane (origin, normal): Newton along the bound from boundUv. The end node of an open curve.
    Node onBorder(const Vec3& origin, const Vec3& normal, Vec2 uv, int face) const {
        int fixed = -1;
        for (int k = 0; k < 2 && fixed < 0; ++k)
            if (!(k == 0 ? m_s.periodicU() : m_s.periodicV()) && (uv[k] <= 0.0 || uv[k] >= 1.0)) fixed = k;
        const Vec3 at = m_s.point(uv.x(), uv.y());
        if (fixed < 0) fail("internal: no bound to end the curve on", at);
        const int free = 1 - fixed;
        const bool periodic = free == 0 ? m_s.periodicU() : m_s.periodicV();
        auto g = [&](const Vec2& w) { return normal.dot(m_s.point(w.x(), w.y()) - origin); };
        double r = g(uv);
        for (int it = 0; it < 60 && std::abs(r) > kExact * m_size; ++it) {
            Vec3 p, su, sv;
            m_s.evaluate(uv.x(), uv.y(), p, su, sv);
            const double slope = normal.dot(free == 0 ? su : sv);
            if (!(std::abs(slope) > 0.0)) break;
            double step = -r / slope, damping = 1.0;
            bool improved = false;
            for (int h = 0; h < 30; ++h, damping *= 0.5) {
                Vec2 w = uv;
                w[free] += damping * step;
                if (!periodic) w[free] = std::clamp(w[free], 0.0, 1.0);
                const double rw = g(w);
                if (std::abs(rw) < std::abs(r)) {
                    uv = w;
                    r = rw;
                    improved = true;
                    break;
                }
            }
            if (!improved) break;
        }
        if (!(std::abs(r) <= kAccept * m_size))
            fail("the end of the curve on the exact surface's boundary cannot be solved", at);
        Node n;
        n.uv = uv;
        n.position = m_s.point(uv.x(), uv.y());
        n.face = face;
        n.onExactBorder = true;
        return n;
    }

    bool onBound(const Vec2& uv) const {
        return (!m_s.periodicU() && (uv.x() <= 0.0 || uv.x() >= 1.0)) ||
               (!m_s.periodicV() && (uv.y() <= 0.0 || uv.y() >= 1.0));
    }

    // b shifted by whole periods to lie next to a.
    Vec2 near(Vec2 b, const Vec2& a) const {
        if (m_s.periodicU()) b.x() -= std::round(b.x() - a.x());
        if (m_s.periodicV()) b.y() -= std::round(b.y() - a.y());
        return b;
    }

    const Surface& surface() const { return m_s; }
    const ShellMesh& mesh() const { return m_mesh; }

    static constexpr double kExact = 1e-15;   // relative: rounding
    static constexpr double kAccept = 1e-13;  // relative: what a converged node must reach

private:
    const Surface& m_s;
    const ShellMesh& m_mesh;
    double m_size;
    std::string m_names;
};

// Which side of S each facet point lies on: the sign of (p - S(uv)) . n(uv) at its projection
// onto S. Only points within `band` of the exact mesh are classified (the others cannot be
// corners of a facet S crosses).
struct PointSide {
    bool known = false;
    bool positive = false;
    double distance = 0.0;  // |signed distance|
    Vec2 uv = Vec2::Zero();
};

std::vector<PointSide> pointSides(const FacetMesh& facets, const Solver& solver, double band, double size) {
    std::vector<PointSide> sides(facets.points.size());
    for (std::size_t i = 0; i < facets.points.size(); ++i) {
        const Vec3& p = facets.points[i];
        double distance = 0.0;
        if (!solver.mesh().nearestFace(p, &distance).is_valid() || distance > band) continue;
        const SurfaceProjection proj = projectOntoSurface(solver.surface(), p, solver.startUv(p), 1e-13 * size);
        if (proj.status != SolveStatus::Converged && proj.status != SolveStatus::LeftDomain) continue;
        const double d = (p - proj.point).dot(solver.surface().normal(proj.uv.x(), proj.uv.y()));
        if (!std::isfinite(d)) continue;
        sides[i] = {true, d >= 0.0, std::abs(d), proj.uv};
    }
    return sides;
}

double longestEdge(const FacetMesh& m) {
    double longest = 0.0;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k)
            longest = std::max(longest, (m.points[std::size_t(t[std::size_t(k)])] - m.points[std::size_t(t[std::size_t((k + 1) % 3)])]).norm());
    return longest;
}

// The exact curves: S crosses a facet edge where its corners lie on opposite sides of S (one
// crossing, solved on S); a facet with corners on both sides holds one stretch of curve between
// its two crossed edges, resampled at `spacing` on S and the facet's plane. The stretches link
// into closed loops, or open chains ending on the facets' border.
std::vector<MixedCurve> crossingCurves(const FacetMesh& facets, const std::vector<PointSide>& sides,
                                       const Solver& solver, double spacing, std::vector<char>& cut) {
    struct Crossing {
        std::optional<Node> node;
        Vec2 boundUv = Vec2::Zero();              // without a node: where the solve was pinned on S's bound
        std::vector<std::pair<int, int>> links;  // (facet, other crossing)
        bool used = false;
    };
    std::vector<Crossing> crossings;
    std::unordered_map<EdgeKey, int> crossingOf;
    auto crossing = [&](int pa, int pb) {
        const EdgeKey key = edgeKey(pa, pb);
        if (const auto it = crossingOf.find(key); it != crossingOf.end()) return it->second;
        const PointSide &a = sides[std::size_t(pa)], &b = sides[std::size_t(pb)];
        const double t = a.distance / (a.distance + b.distance);
        // From the nearer corner's projection: the crossing is closer to it.
        const Vec2 uv = a.distance <= b.distance ? a.uv : b.uv;
        Crossing c;
        c.node = solver.onEdge(facets.points[std::size_t(pa)], facets.points[std::size_t(pb)], pa, pb, uv, t,
                               a.positive ? a.distance : -a.distance, b.positive ? b.distance : -b.distance,
                               &c.boundUv);
        crossings.push_back(std::move(c));
        return crossingOf[key] = int(crossings.size()) - 1;
    };
    cut.assign(facets.triangles.size(), 0);
    std::unordered_map<EdgeKey, int> facetsOnEdge;
    for (const auto& tri : facets.triangles)
        for (int k = 0; k < 3; ++k) ++facetsOnEdge[edgeKey(tri[std::size_t(k)], tri[std::size_t((k + 1) % 3)])];
    for (std::size_t f = 0; f < facets.triangles.size(); ++f) {
        const auto& tri = facets.triangles[f];
        const PointSide &a = sides[std::size_t(tri[0])], &b = sides[std::size_t(tri[1])], &c = sides[std::size_t(tri[2])];
        if (!a.known || !b.known || !c.known) continue;
        if (a.positive == b.positive && b.positive == c.positive) continue;
        std::vector<int> crossed;
        for (int k = 0; k < 3; ++k) {
            const int p = tri[std::size_t(k)], q = tri[std::size_t((k + 1) % 3)];
            if (sides[std::size_t(p)].positive != sides[std::size_t(q)].positive) crossed.push_back(crossing(p, q));
        }
        const bool first = crossings[std::size_t(crossed[0])].node.has_value(),
                   second = crossings[std::size_t(crossed[1])].node.has_value();
        if (!first && !second) continue;  // S's continuation beyond its border crosses this facet, not S
        if (first != second) {
            // The curve ends inside this facet, where it meets S's boundary: an end node there.
            const int inside = first ? crossed[0] : crossed[1], beyond = first ? crossed[1] : crossed[0];
            const Vec3 o = facets.points[std::size_t(tri[0])];
            const Vec3 normal = (facets.points[std::size_t(tri[1])] - o).cross(facets.points[std::size_t(tri[2])] - o).normalized();
            Crossing end;
            end.node = solver.onBorder(o, normal, crossings[std::size_t(beyond)].boundUv, int(f));
            crossings.push_back(std::move(end));
            crossed = {inside, int(crossings.size()) - 1};
        }
        cut[f] = 1;
        crossings[std::size_t(crossed[0])].links.emplace_back(int(f), crossed[1]);
        crossings[std::size_t(crossed[1])].links.emplace_back(int(f), crossed[0]);
    }
    std::vector<MixedCurve> curves;
    auto walk = [&](int start) {
        MixedCurve curve;
        curve.closed = false;
        int at = start, previousFacet = -1;
        while (true) {
            Crossing& c = crossings[std::size_t(at)];
            c.used = true;
            curve.nodes.push_back(*c.node);
            int facet = -1, next = -1;
            for (const auto& [f, other] : c.links)
                if (f != previousFacet) {
                    facet = f;
                    next = other;
                }
            if (facet < 0) break;  // open end
            // The stretch inside `facet` to the next crossing.
            const Node& from = *c.node;
            const Node& to = *crossings[std::size_t(next)].node;
            const auto& tri = facets.triangles[std::size_t(facet)];
            const Vec3 o = facets.points[std::size_t(tri[0])];
            const Vec3 normal = (facets.points[std::size_t(tri[1])] - o).cross(facets.points[std::size_t(tri[2])] - o).normalized();
            const Vec3 chord = to.position - from.position;
            const int count = std::max(0, int(std::ceil(chord.norm() / spacing - 0.5)) - 1);
            const Vec2 uvTo = solver.near(to.uv, from.uv);
            const Node fromCopy = from;
            curve.segmentFace.push_back(facet);
            for (int k = 1; k <= count; ++k) {
                const double w = double(k) / (count + 1);
                curve.nodes.push_back(solver.onPlane(o, normal, fromCopy.position + w * chord, chord.normalized(),
                                                     fromCopy.uv + w * (uvTo - fromCopy.uv), facet));
                curve.segmentFace.push_back(facet);
            }
            previousFacet = facet;
            at = next;
            if (at == start) {
                curve.closed = true;
                break;
            }
            if (crossings[std::size_t(at)].used) break;
        }
        if (!curve.closed) {
            // An open chain ends on the facets' border (a crossing of an edge with one facet).
            for (const int end : {start, at}) {
                const Node& n = *crossings[std::size_t(end)].node;
                if (crossings[std::size_t(end)].links.size() != 1 ||
                    (!n.onExactBorder && facetsOnEdge[edgeKey(n.p0, n.p1)] != 1))
                    solver.fail("the curve stops inside the facets (a facet too far from the exact mesh to be classified)",
                                n.position);
            }
        }
        curves.push_back(std::move(curve));
    };
    // Open chains from their ends first, then the loops.
    for (std::size_t i = 0; i < crossings.size(); ++i)
        if (!crossings[i].used && crossings[i].node && crossings[i].links.size() == 1) walk(int(i));
    for (std::size_t i = 0; i < crossings.size(); ++i)
        if (!crossings[i].used && crossings[i].node && !crossings[i].links.empty()) walk(int(i));
    return curves;
}

// The imprint of the exact side's mesh with the facets sees every place the two meet; one
// whose facets the curve does not cut is S passing through facets without crossing their
// edges (a small loop inside a large facet), which this construction does not follow: refused.
void refuseMissedPlaces(const ImprintedPair& pair, const std::vector<char>& cut, const Solver& solver) {
    std::unordered_map<EdgeKey, int> edgeSource;
    for (std::size_t t = 0; t < pair.a.triangles.size(); ++t) {
        const auto& tri = pair.a.triangles[t];
        for (int k = 0; k < 3; ++k) edgeSource.emplace(edgeKey(tri[std::size_t(k)], tri[std::size_t((k + 1) % 3)]), pair.sourceA[t]);
    }
    // Components of the imprint's curve edges (union-find over their points).
    std::unordered_map<int, int> parent;
    std::function<int(int)> find = [&](int x) {
        auto it = parent.find(x);
        if (it == parent.end()) return parent[x] = x;
        return it->second == x ? x : it->second = find(it->second);
    };
    for (const auto& e : pair.curveEdges) parent[find(e[0])] = find(e[1]);
    std::unordered_map<int, bool> covered;
    std::unordered_map<int, int> anyPoint;
    for (const auto& e : pair.curveEdges) {
        const int root = find(e[0]);
        anyPoint.emplace(root, e[0]);
        const auto it = edgeSource.find(edgeKey(e[0], e[1]));
        if (it != edgeSource.end() && cut[std::size_t(it->second)]) covered[root] = true;
    }
    for (const auto& [root, point] : anyPoint)
        if (!covered[root])
            solver.fail("the exact surface meets the facets without crossing any facet edge (a loop inside a facet, "
                        "or facets far coarser than the surface's curvature): not supported yet",
                        pair.a.points[std::size_t(point)]);
}

// (u,v) continuous along each curve: periodic parameters shifted by whole periods to follow the
// previous node, the first node's in [0, 1).
void unwrap(std::vector<MixedCurve>& curves, const Surface& s) {
    for (auto& c : curves) {
        for (std::size_t i = 0; i < c.nodes.size(); ++i) {
            Vec2& uv = c.nodes[i].uv;
            for (int k = 0; k < 2; ++k) {
                if (!(k == 0 ? s.periodicU() : s.periodicV())) continue;
                const double reference = i == 0 ? 0.5 : c.nodes[i - 1].uv[k];
                uv[k] -= std::round(uv[k] - reference);
                if (i == 0) uv[k] -= std::floor(uv[k]);
            }
        }
    }
}

// Distance of each node to S and to its facet plane(s); the node inside its facet.
void measure(const std::vector<MixedCurve>& curves, const FacetMesh& facets, const Surface& s,
             const std::unordered_map<EdgeKey, std::vector<int>>& edgeFacets, const Solver& solver,
             double size, MixedIntersectOutcome& out) {
    auto planeDistance = [&](int f, const Vec3& p) {
        const auto& tri = facets.triangles[std::size_t(f)];
        const Vec3 a = facets.points[std::size_t(tri[0])], b = facets.points[std::size_t(tri[1])],
                   c = facets.points[std::size_t(tri[2])];
        return std::abs((b - a).cross(c - a).normalized().dot(p - a));
    };
    for (const auto& c : curves)
        for (const Node& n : c.nodes) {
            out.maxDistanceToSurface =
                std::max(out.maxDistanceToSurface, (s.point(n.uv.x(), n.uv.y()) - n.position).norm());
            if (n.face >= 0) {
                out.maxDistanceToFacetPlane = std::max(out.maxDistanceToFacetPlane, planeDistance(n.face, n.position));
                const auto& tri = facets.triangles[std::size_t(n.face)];
                const Vec3 a = facets.points[std::size_t(tri[0])], b = facets.points[std::size_t(tri[1])],
                           cc = facets.points[std::size_t(tri[2])];
                const Vec3 normal = (b - a).cross(cc - a);
                for (int k = 0; k < 3; ++k) {
                    const Vec3 p = facets.points[std::size_t(tri[std::size_t(k)])],
                               q = facets.points[std::size_t(tri[std::size_t((k + 1) % 3)])];
                    if ((q - p).cross(n.position - p).dot(normal) / normal.norm() < -1e-12 * size)
                        solver.fail("a curve node falls outside its facet (the curve runs nearly along a facet edge)",
                                    n.position);
                }
            } else {
                const auto it = edgeFacets.find(edgeKey(n.p0, n.p1));
                if (it != edgeFacets.end())
                    for (const int f : it->second)
                        out.maxDistanceToFacetPlane = std::max(out.maxDistanceToFacetPlane, planeDistance(f, n.position));
            }
        }
}

// The facets re-triangulated along the curves: each cut facet in its plane, its split edges'
// points on its border, the curve's nodes and segments inside as constraints. New points
// appended after the input's. Fills `source` (input triangle per output triangle) and
// `curveEdges`.
FacetMesh imprintFacets(const FacetMesh& in, const std::vector<MixedCurve>& curves, std::vector<int>& source,
                        std::vector<std::array<int, 2>>& curveEdges, int& split, std::vector<double>& alphas,
                        const std::string& names) {
    FacetMesh out;
    out.points = in.points;
    // Point index of each node, the nodes on each facet edge, the inner nodes and segments per facet.
    std::unordered_map<EdgeKey, std::vector<std::pair<double, int>>> onEdge;  // t from the smaller index
    std::unordered_map<int, std::vector<int>> inner;
    std::unordered_map<int, std::vector<std::array<int, 2>>> segments;
    for (const auto& c : curves) {
        std::vector<int> index;
        for (const Node& n : c.nodes) {
            const int i = int(out.points.size());
            out.points.push_back(n.position);
            index.push_back(i);
            if (n.face >= 0) inner[n.face].push_back(i);
            else onEdge[edgeKey(n.p0, n.p1)].emplace_back(n.p0 < n.p1 ? n.t : 1.0 - n.t, i);
        }
        const std::size_t m = index.size();
        for (std::size_t k = 0; k < (c.closed ? m : m - 1); ++k) {
            const std::array<int, 2> e{index[k], index[(k + 1) % m]};
            segments[c.segmentFace[k]].push_back(e);
            curveEdges.push_back({std::min(e[0], e[1]), std::max(e[0], e[1])});
        }
    }
    for (auto& [key, list] : onEdge) std::sort(list.begin(), list.end());
    for (std::size_t f = 0; f < in.triangles.size(); ++f) {
        const auto& tri = in.triangles[f];
        bool cut = inner.count(int(f)) || segments.count(int(f));
        for (int k = 0; k < 3 && !cut; ++k) cut = onEdge.count(edgeKey(tri[std::size_t(k)], tri[std::size_t((k + 1) % 3)]));
        if (!cut) {
            out.triangles.push_back(tri);
            source.push_back(int(f));
            continue;
        }
        ++split;
        // The facet's plane frame: the triangulation's orientation is the facet's.
        const Vec3 a = in.points[std::size_t(tri[0])], b = in.points[std::size_t(tri[1])], c = in.points[std::size_t(tri[2])];
        const Vec3 normal = (b - a).cross(c - a).normalized();
        const Vec3 ex = (b - a).normalized(), ey = normal.cross(ex);
        PlanarDomain domain;
        std::vector<int> global;
        std::unordered_map<int, int> local;
        auto add = [&](int g) {
            const auto [it, inserted] = local.emplace(g, int(global.size()));
            if (inserted) {
                global.push_back(g);
                const Vec3 d = out.points[std::size_t(g)] - a;
                domain.points.emplace_back(d.dot(ex), d.dot(ey));
            }
            return it->second;
        };
        std::vector<int> loop;
        for (int k = 0; k < 3; ++k) {
            const int p = tri[std::size_t(k)], q = tri[std::size_t((k + 1) % 3)];
            loop.push_back(add(p));
            const auto it = onEdge.find(edgeKey(p, q));
            if (it == onEdge.end()) continue;
            auto list = it->second;
            if (p > q) std::reverse(list.begin(), list.end());
            for (const auto& [t, g] : list) loop.push_back(add(g));
        }
        for (std::size_t k = 0; k < loop.size(); ++k) domain.boundary.push_back({loop[k], loop[(k + 1) % loop.size()]});
        if (const auto it = inner.find(int(f)); it != inner.end())
            for (const int g : it->second) add(g);
        if (const auto it = segments.find(int(f)); it != segments.end())
            for (const auto& e : it->second) {
                const int u = add(e[0]), v = add(e[1]);
                // Segments along the facet's border are boundary edges already.
                bool onBorder = false;
                for (const auto& be : domain.boundary) onBorder |= (be[0] == u && be[1] == v) || (be[0] == v && be[1] == u);
                if (!onBorder) domain.constraints.push_back({u, v});
            }
        std::vector<std::array<int, 3>> triangles;
        try {
            triangles = triangulateDomain(domain);
        } catch (const TriangulationError& e) {
            throw IntersectionError(names + ": the facet " + formatPoint(a, 6) + ", " + formatPoint(b, 6) + ", " +
                                    formatPoint(c, 6) + " cannot be re-triangulated along the curve: " + e.what());
        }
        for (const auto& t : triangles) {
            out.triangles.push_back({global[std::size_t(t[0])], global[std::size_t(t[1])], global[std::size_t(t[2])]});
            source.push_back(int(f));
            alphas.push_back(triangleAlpha(out.points[std::size_t(out.triangles.back()[0])],
                                           out.points[std::size_t(out.triangles.back()[1])],
                                           out.points[std::size_t(out.triangles.back()[2])]));
        }
    }
    return out;
}

// The boundary or trimming edge of the mesh nearest to p (an open curve's end on S's border). O(E).
int nearestBorderEdge(const ShellMesh& shell, const Vec3& p) {
    const TriMesh& m = shell.mesh();
    int best = -1;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (const auto e : m.edges()) {
        if (!(shell.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming)) && !m.is_boundary(e)) continue;
        const auto h = m.halfedge_handle(e, 0);
        const Vec3 a = shell.position(m.from_vertex_handle(h)), b = shell.position(m.to_vertex_handle(h));
        const double t = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-300), 0.0, 1.0);
        const double distance = (a + t * (b - a) - p).norm();
        if (distance < bestDistance) {
            bestDistance = distance;
            best = e.idx();
        }
    }
    return best;
}

std::vector<RegionSide> sidesOf(const ShellMesh& mesh, const FacetMesh& other) {
    std::vector<int> region;
    const FacetMesh facets = keptFacets(mesh, &region, true);
    MeshRegions regions;
    regions.regionCount = int(mesh.regions().size());
    regions.regionOfTriangle = region;
    return classifyRegions(facets, regions, std::vector<Coincidence>(facets.triangles.size(), Coincidence::None), other);
}

}  // namespace

MixedIntersectOutcome intersectFacetedWithExact(const std::string& facetedName, ShellMesh& faceted,
                                                const std::string& exactName, const Surface& exact,
                                                ShellMesh& exactMesh, const IntersectParameters& parameters) {
    const auto start = SteadyClock::now();
    MixedIntersectOutcome out;
    IntersectOutcome& x = out.intersect;
    const std::string names = "surfaces \"" + facetedName + "\" (faceted) and \"" + exactName + "\"";
    const FacetInput in = facetInput(faceted);
    const FacetMesh exactFacets = keptFacets(exactMesh, nullptr, true);
    if (in.facets.triangles.empty() || exactFacets.triangles.empty())
        throw IntersectionError(names + ": surface \"" + (in.facets.triangles.empty() ? facetedName : exactName) +
                                "\" has no faces");
    Eigen::AlignedBox3d box;
    for (const auto& p : in.facets.points) box.extend(p);
    for (const auto& p : exactFacets.points) box.extend(p);
    const double size = box.diagonal().norm();

    // Seeds: the exact side's mesh imprinted with the facets (exact predicates decide the
    // topology: which facets the curve crosses, in which order).
    const auto imprintStart = SteadyClock::now();
    ImprintedPair pair;
    try {
        pair = imprintMeshes(in.facets, exactFacets);
    } catch (const BooleanError& e) {
        throw IntersectionError(names + ": " + e.what());
    }
    out.imprintSeconds = secondsSince(imprintStart);
    x.pointsSeconds = out.imprintSeconds;
    const auto newtonStart = SteadyClock::now();
    const Solver solver(exact, exactMesh, size, names);
    const double spacing = std::max(parameters.spacing, 1e-3) * meanEdgeLength(exactMesh);
    // Corners farther than this from the exact mesh cannot belong to a facet S crosses.
    // (A corner of such a facet is within a facet edge of S, and S within a mesh edge of its mesh.)
    const double band = 1.5 * longestEdge(in.facets) + longestEdge(exactFacets);
    const std::vector<PointSide> sides = pointSides(in.facets, solver, band, size);
    std::vector<char> cut;
    std::vector<MixedCurve> curves = crossingCurves(in.facets, sides, solver, spacing, cut);
    refuseMissedPlaces(pair, cut, solver);
    if (curves.empty()) {
        x.warnings.push_back("surfaces \"" + facetedName + "\" and \"" + exactName + "\" do not intersect: no curve");
        x.regionsA = int(faceted.regions().size());
        x.regionsB = int(exactMesh.regions().size());
        x.totalSeconds = secondsSince(start);
        return out;
    }
    unwrap(curves, exact);
    std::unordered_map<EdgeKey, std::vector<int>> edgeFacets;
    for (std::size_t f = 0; f < in.facets.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k)
            edgeFacets[edgeKey(in.facets.triangles[f][std::size_t(k)], in.facets.triangles[f][std::size_t((k + 1) % 3)])]
                .push_back(int(f));
    measure(curves, in.facets, exact, edgeFacets, solver, size, out);
    out.newtonSeconds = secondsSince(newtonStart);
    x.curvesSeconds = out.newtonSeconds;

    // The faceted side: cut facets re-triangulated, the mesh rebuilt (replaced only at the end).
    const auto facetStart = SteadyClock::now();
    std::vector<int> source;
    std::vector<std::array<int, 2>> curveEdges;
    std::vector<double> facetAlphas;
    const FacetMesh imprinted = imprintFacets(in.facets, curves, source, curveEdges, out.splitFacets, facetAlphas, names);
    out.facetQuality = qualityStats(facetAlphas);
    if (out.facetQuality.count > 0 && out.facetQuality.min < 0.05)
        x.warnings.push_back("surface \"" + facetedName + "\": facets split along the curve give triangles down to alpha " +
                             formatNumber(out.facetQuality.min, 3) +
                             " where the curve passes close to a facet corner (the facets are kept as they were)");
    std::vector<std::array<int, 2>> trimming = in.trimming;
    trimming.insert(trimming.end(), curveEdges.begin(), curveEdges.end());
    ShellMesh newFaceted = reimprintedFacetShell(faceted, imprinted, source, in.region, trimming);
    out.facetSeconds = secondsSince(facetStart);

    // The exact side: the band path, behind a checkpoint.
    std::vector<TrimCurve> trimCurves;
    for (const auto& c : curves) {
        TrimCurve t;
        t.closed = c.closed;
        for (const Node& n : c.nodes) {
            t.positions.push_back(n.position);
            t.uv.push_back(n.uv);
        }
        if (!c.closed)
            for (int k = 0; k < 2; ++k) {
                const Node& end = k == 0 ? c.nodes.front() : c.nodes.back();
                if (end.onExactBorder) t.endEdge[std::size_t(k)] = nearestBorderEdge(exactMesh, end.position);
            }
        trimCurves.push_back(std::move(t));
    }
    TrimOptions trim;
    trim.tolerance = parameters.tolerance;
    trim.smooth = parameters.smooth;
    trim.findRegions = false;
    const auto trimStart = SteadyClock::now();
    MeshCheckpoint undo(exactMesh);
    TrimResult r;
    try {
        r = trimAndRemesh(exactMesh, exact, trimCurves, trim, &undo);
        const auto regionsStart = SteadyClock::now();
        std::vector<std::pair<FH, int>> relabelled;
        exactMesh.updateRegions(r.createdFaces, &relabelled);
        undo.keepRegions(relabelled);
        x.regionsSeconds = secondsSince(regionsStart);
    } catch (const TrimError& e) {
        throw TrimError("surface \"" + exactName + "\" (intersected with the faceted \"" + facetedName + "\"): " + e.what());
    }
    refuseFoldedBand(exactMesh, exact, r, exactName, facetedName);  // names both; the checkpoint restores
    x.trimSeconds = secondsSince(trimStart);
    x.remeshSeconds = r.remeshSeconds;
    x.smoothSeconds = r.smoothSeconds;
    x.bandBefore = qualityStats(r.alphaBefore);
    x.bandAfter = qualityStats(r.alphaAfter);
    x.bandInput = qualityStats(r.alphaInput);
    x.bandWorstNodeToKept = r.worst.nodeToKept;

    // Regions classified against the other side; neither throws past this point but be safe.
    std::vector<RegionSide> sideFaceted = sidesOf(newFaceted, keptFacets(exactMesh, nullptr, true));
    std::vector<RegionSide> sideExact = sidesOf(exactMesh, keptFacets(newFaceted, nullptr, true));
    undo.commit();
    faceted = std::move(newFaceted);
    out.sideFaceted = std::move(sideFaceted);
    out.sideExact = std::move(sideExact);

    // The curves as they stand in the exact mesh (its vertices carry the nodes).
    for (std::size_t k = 0; k < curves.size(); ++k) {
        IntersectOutcome::Curve c;
        c.closed = curves[k].closed;
        for (std::size_t i = 0; i < r.curveVertices[k].size(); ++i) {
            const VH v = r.curveVertices[k][i];
            c.points.push_back(exactMesh.position(v));
            c.uvB.push_back(curves[k].nodes[i].uv);
        }
        for (std::size_t i = 0; i + 1 < c.points.size() + (c.closed ? 1 : 0); ++i)
            c.length += (c.points[(i + 1) % c.points.size()] - c.points[i]).norm();
        c.maxGap = out.maxDistanceToSurface;
        x.curves.push_back(std::move(c));
    }
    x.facesChangedA = out.splitFacets;
    x.facesChangedB = r.facesChanged;
    x.regionsA = int(faceted.regions().size());
    x.regionsB = int(exactMesh.regions().size());
    if (r.worst.alpha < 0.05)
        x.warnings.push_back("surface \"" + exactName + "\": a re-meshed triangle near " + formatPoint(r.worst.centroid, 6) +
                             " has alpha " + formatNumber(r.worst.alpha, 3) +
                             " (the facets' crossings are closer than the mesh's edges there)");
    x.totalSeconds = secondsSince(start);
    return out;
}

}  // namespace shellforge
