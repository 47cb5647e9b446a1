#include "mesh/frontal_surface.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <map>
#include <numbers>
#include <unordered_map>

#include "geometry/format.h"
#include "geometry/predicates.h"
#include "geometry/stopwatch.h"
#include "geometry/chart.h"
#include "mesh/constrained_triangulation.h"
#include "mesh/internal/frontal_surface_geometry.h"

namespace shellforge {

// The stages of meshFrontalSurface, in order: the charts and their boundary loops (natural sides
// discretized at unit metric length, trimming curves projected onto the surface), the checks of
// the loops against each other, the planar frontal mesh of each chart with its adaptive passes,
// the cracks' nodes doubled, then the ShellMesh welded from the charts' triangles.
namespace {

using namespace frontal_surface;
using mesh_handles::VH;

constexpr double kPi = std::numbers::pi;

const char* const kSideNames[4] = {"bottom side (v = 0)", "right side (u = 1)", "top side (v = 1)",
                                   "left side (u = 0)"};

bool periodicIn(const Surface& surface, int axis) { return axis == 0 ? surface.periodicU() : surface.periodicV(); }
ChartPeriods periodsOf(const Surface& surface) {
    return {surface.periodicU() ? 1.0 : 0.0, surface.periodicV() ? 1.0 : 0.0};
}

// Side k of the unit square at its own parameter t (u for bottom and top, v for left and right).
Vec2 uvOnSide(int side, double t) {
    switch (side) {
        case 0: return Vec2(t, 0.0);
        case 1: return Vec2(1.0, t);
        case 2: return Vec2(t, 1.0);
        default: return Vec2(0.0, t);
    }
}

std::string quoted(const std::string& name) { return "\"" + name + "\""; }

void checkNodeList(const std::vector<double>& nodes, const std::string& what) {
    if (nodes.size() < 2) throw MeshingError(what + " needs at least one segment");
    if (nodes.front() != 0.0 || nodes.back() != 1.0) throw MeshingError(what + " node parameters must run from 0 to 1");
    for (std::size_t k = 1; k < nodes.size(); ++k)
        if (!(nodes[k] > nodes[k - 1])) throw MeshingError(what + " node parameters must increase");
}

// A mesh vertex to be: its (u,v) as the mesh stores it and its point S(u,v).
struct MeshNode {
    Vec2 uv = Vec2::Zero();
    Vec3 point = Vec3::Zero();
};

// Points in (u,v) (unwrapped) with their mesh nodes, from the first to the last, and a name for
// messages: a side of the square or a curve.
struct Chain {
    std::vector<Vec2> uv;
    std::vector<int> nodes;
    std::string name;
};

// One planar meshing problem: a chart, the domain in it and each domain point's mesh node.
struct Piece {
    Chart chart;
    FrontalDomain domain;
    std::vector<int> nodeOf;
    std::vector<std::string> boundaryName, constraintName;  // per boundary and constraint edge
    std::vector<std::vector<int>> loops;                    // domain points; loops[0] the outer one
    std::vector<std::string> loopName;
    std::vector<std::vector<int>> cracks;  // domain points along each crack
    std::vector<std::string> crackName;
    double radialLimit = -1.0;  // two polar pieces: the pole's distance to the split line
    int poleNode = -1;          // a disk's centre, a fixed node unless a hole encloses it
    // The pole node, then its fan's ring nodes counter-clockwise in the chart: the fan's
    // triangles, not meshed by the front, added at the weld (empty: no such fan).
    std::vector<int> poleFan;
};

// The metric of a chart: J^T M3 J with J = [S_x S_y], M3 the size field's at S.


// A size field far too fine for the surface must end in a message at once, before the boundary
// alone is triangulated (a square's sides with a million nodes each take minutes): the nodes the
// metric asks for, estimated from each piece's chart area (the loops' signed areas) times the
// mean metric area density sqrt(det M) at a sample of its boundary nodes, against the limit.
void refuseTooManyNodes(const std::vector<Piece>& pieces, const Surface& surface, const SizeField& size,
                        std::size_t maxNodes) {
    double nodes = 0.0;
    for (const Piece& piece : pieces) {
        const auto& pts = piece.domain.points;
        // A log-polar chart's area and density vary by orders of magnitude across it (density ~
        // 1/r^2): measured in (theta, log r) instead, where both are about even (the area between
        // winding loops from trapezoids under each edge), density times r^2.
        const bool logPolar = piece.chart.polar && piece.chart.logScale > 0.0;
        double area = 0.0;
        for (const auto& e : piece.domain.boundary) {
            const Vec2& a = pts[std::size_t(e[0])];
            const Vec2& b = pts[std::size_t(e[1])];
            area += logPolar ? std::atan2(cross2(a, b), a.dot(b)) * (std::log(a.norm()) + std::log(b.norm())) : cross2(a, b);
        }
        area = 0.5 * std::abs(area);
        const ChartMetric metric(surface, size, piece.chart);
        const std::size_t step = std::max<std::size_t>(1, pts.size() / 64);
        double density = 0.0;
        int samples = 0;
        for (std::size_t k = 0; k < pts.size(); k += step, ++samples)
            density += std::sqrt(std::max(0.0, metric.at(pts[k]).determinant())) * (logPolar ? pts[k].squaredNorm() : 1.0);
        if (samples > 0) nodes += area * density / samples / (std::sqrt(3.0) / 4.0) / 2.0;
        nodes += double(pts.size());
    }
    if (nodes > double(maxNodes))
        throw MeshingError("the size field asks for about " + formatNumber(nodes, 3) + " nodes on this surface, more than the limit of " +
                           std::to_string(maxNodes) + " (--max-faces): give a larger size");
}

class Builder {
public:
    explicit Builder(const FrontalSurfaceInput& input)
        : m_in(input), m_surface(*input.surface), m_size(*input.size), m_tol(input.tolerance),
          m_curvature(input.size->spec().chord.has_value()) {}

    std::vector<MeshNode> nodes;
    std::vector<Piece> pieces;
    // Per mesh node: the cracks' nodes doubled (their copy), -1 otherwise: filled at the weld.

    void build() {
        if (m_in.outer.empty())
            buildNatural();
        else
            buildTrimmed();
        for (Piece& piece : pieces)
            if (piece.poleNode >= 0) addPole(piece);
    }

    // The loops' crossings checked (after refuseTooManyNodes: the check sorts every boundary
    // segment, seconds for a size field far too fine).
    void checkPieces() const {
        for (const Piece& piece : pieces) checkPiece(piece);
    }

    // The pole of a disk chart, unless a hole encloses it: its fan built here from poleSeeds
    // (the chart's metric depends on the direction at the pole, so neither the front nor the
    // smoothing can judge triangles there), the ring a hole of the domain, the fan's triangles
    // added at the weld; with no seeds (the boundary too near) an isolated fixed node.
    void addPole(Piece& piece) {
        const Vec2 centre = Vec2::Zero();
        for (std::size_t h = 1; h < piece.loops.size(); ++h)
            if (winding(piece.domain.points, piece.loops[h], centre) != 0) return;
        double nearest = std::numeric_limits<double>::infinity();
        for (const Vec2& p : piece.domain.points) nearest = std::min(nearest, p.norm());
        const std::vector<Vec2> seeds = poleSeeds(ChartMetric(m_surface, m_size, piece.chart), nearest);
        if (seeds.empty()) {
            piece.domain.points.push_back(centre);
            piece.nodeOf.push_back(piece.poleNode);
            return;
        }
        std::vector<int> ids;
        for (const Vec2& seed : seeds) ids.push_back(newNode(piece.chart.toParam(seed)));
        piece.poleFan = ids;
        piece.poleFan.insert(piece.poleFan.begin(), piece.poleNode);
        addLoop(piece, seeds, ids, std::vector<std::string>(seeds.size(), "the fan round the pole"), "the fan round the pole");
    }

    int newNode(const Vec2& uv) {
        nodes.push_back({wrapIntoDomain(uv, periodsOf(m_surface)), m_surface.point(uv.x(), uv.y())});
        return int(nodes.size()) - 1;
    }

    Metric3 metricAt(const Vec2& uv) const {
        const Vec3 p = m_surface.point(uv.x(), uv.y());
        return m_size.metric(p, m_curvature ? maxCurvature(m_surface, uv) : 0.0);
    }

private:
    const FrontalSurfaceInput& m_in;
    const Surface& m_surface;
    const SizeField& m_size;
    double m_tol;
    bool m_curvature;

    // ---- natural boundary -------------------------------------------------------------------

    bool sideCollapsed(int side) const {
        const Vec2 a = uvOnSide(side, 0.0);
        const Vec3 p0 = m_surface.point(a.x(), a.y());
        for (int k = 1; k <= 16; ++k) {
            const Vec2 uv = uvOnSide(side, k / 16.0);
            if ((m_surface.point(uv.x(), uv.y()) - p0).norm() > m_tol) return false;
        }
        return true;
    }

    bool closedInSpace(const Vec2& a, const Vec2& b) const {
        return (m_surface.point(a.x(), a.y()) - m_surface.point(b.x(), b.y())).norm() <= m_tol;
    }

    // Parameters of side k from t0 to t1 (its own parameter): the caller's when it fixes them
    // (`fixable`), else at unit metric length.
    std::vector<double> sideParameters(int side, double t0, double t1, bool fixable, const std::string& name) {
        const auto& fixed = m_in.sides[std::size_t(side)];
        if (fixable && fixed) {
            checkNodeList(*fixed, name);
            std::vector<double> out;
            for (double t : *fixed)
                if (t >= t0 && t <= t1) out.push_back(t);
            if (out.size() < 2 || out.front() != t0 || out.back() != t1)
                throw MeshingError(name + " must have a node at parameter " + formatNumber(t0 == 0.0 ? t1 : t0) +
                                   " where the surface's two polar charts meet");
            return out;
        }
        return lineParameters([&](double t) { return uvOnSide(side, t); }, t0, t1, name);
    }

    // Parameters from t0 to t1 of the parameter line uvAt at unit metric length.
    std::vector<double> lineParameters(const std::function<Vec2(double)>& uvAt, double t0, double t1,
                                       const std::string& name) {
        const bool closed = closedInSpace(uvAt(t0), uvAt(t1));
        const std::vector<double> w = unitMetricNodes(
            [&](double s, Vec3& p, Metric3& m) {
                const Vec2 uv = uvAt(t0 + s * (t1 - t0));
                p = m_surface.point(uv.x(), uv.y());
                m = metricAt(uv);
            },
            closed, m_in.mesher.maxNodes, name);
        std::vector<double> out;
        for (double s : w) out.push_back(t0 + s * (t1 - t0));
        out.front() = t0;
        out.back() = t1;
        return out;
    }

    // The chain of points uvAt(t) for the parameters, first and last nodes given, the others new
    // or those of `share` (the other side of a seam).
    Chain chain(const std::function<Vec2(double)>& uvAt, const std::vector<double>& ts, int first, int last,
                const Chain* share, const std::string& name) {
        Chain c;
        c.name = name;
        for (std::size_t k = 0; k < ts.size(); ++k) {
            c.uv.push_back(uvAt(ts[k]));
            if (k == 0)
                c.nodes.push_back(first);
            else if (k + 1 == ts.size())
                c.nodes.push_back(last);
            else
                c.nodes.push_back(share ? share->nodes[k] : newNode(c.uv.back()));
        }
        return c;
    }

    static Chain reversed(Chain c) {
        std::reverse(c.uv.begin(), c.uv.end());
        std::reverse(c.nodes.begin(), c.nodes.end());
        return c;
    }

    // Adds a closed loop of chains (each ending where the next starts) to the piece, mapped to
    // its chart: consecutive points the chart maps to one (a collapsed side) are one.
    void addChainLoop(Piece& piece, const std::vector<Chain>& chains, const std::string& loopName) {
        std::vector<Vec2> pts;
        std::vector<int> ids;
        std::vector<std::string> names;
        for (const Chain& c : chains) {
            for (std::size_t k = 0; k + 1 < c.uv.size(); ++k) {
                const Vec2 p = piece.chart.toChart(c.uv[k]);
                if (!pts.empty() && pts.back() == p) {
                    names.back() = c.name;
                    continue;
                }
                pts.push_back(p);
                ids.push_back(c.nodes[k]);
                names.push_back(c.name);
            }
        }
        while (pts.size() > 1 && pts.back() == pts.front()) {
            pts.pop_back();
            ids.pop_back();
            names.pop_back();
        }
        addLoop(piece, pts, ids, names, loopName);
    }

    void buildNatural() {
        std::array<bool, 4> collapsed{};
        int count = 0;
        for (int k = 0; k < 4; ++k) count += (collapsed[std::size_t(k)] = sideCollapsed(k));
        if (count == 4) throw MeshingError("all four sides of the surface collapse to points: it has no area");
        if (count == 0) return buildSquare();
        std::vector<int> sides;
        for (int k = 0; k < 4; ++k)
            if (collapsed[std::size_t(k)]) sides.push_back(k);
        if (count == 1) return buildPolar(sides[0]);
        if (count == 2 && sides[1] - sides[0] == 2) return buildTwoPolar(sides[0], sides[1]);
        std::string list;
        for (int k : sides) list += (list.empty() ? "" : ", ") + std::string(kSideNames[k]);
        throw MeshingError("the surface's sides " + list +
                           " collapse to points next to each other: the frontal mesher charts only opposite "
                           "collapsed sides");
    }

    // No collapsed side: the (u,v) square, seams of periodic directions as two boundary sides
    // with the same nodes.
    void buildSquare() {
        const bool pu = m_surface.periodicU(), pv = m_surface.periodicV();
        const int c00 = newNode(Vec2(0, 0));
        const int c10 = pu ? c00 : newNode(Vec2(1, 0));
        const int c01 = pv ? c00 : newNode(Vec2(0, 1));
        const int c11 = pu ? c01 : (pv ? c10 : newNode(Vec2(1, 1)));
        const auto side = [&](int k) { return [k](double t) { return uvOnSide(k, t); }; };
        const Chain bottom = chain(side(0), sideParameters(0, 0, 1, !pv, kSideNames[0]), c00, c10, nullptr, kSideNames[0]);
        const Chain left = chain(side(3), sideParameters(3, 0, 1, !pu, kSideNames[3]), c00, c01, nullptr, kSideNames[3]);
        const Chain right = pu ? chain(side(1), sideParametersFrom(left), c10, c11, &left, kSideNames[1])
                               : chain(side(1), sideParameters(1, 0, 1, true, kSideNames[1]), c10, c11, nullptr,
                                       kSideNames[1]);
        const Chain top = pv ? chain(side(2), sideParametersFrom(bottom), c01, c11, &bottom, kSideNames[2])
                             : chain(side(2), sideParameters(2, 0, 1, true, kSideNames[2]), c01, c11, nullptr,
                                     kSideNames[2]);
        Piece piece;
        addChainLoop(piece, {bottom, right, reversed(top), reversed(left)}, "the surface's boundary");
        pieces.push_back(std::move(piece));
        addInnerCurves();
    }

    static std::vector<double> sideParametersFrom(const Chain& c) {
        std::vector<double> ts;
        for (const Vec2& uv : c.uv) ts.push_back(c.name == kSideNames[0] || c.name == kSideNames[2] ? uv.x() : uv.y());
        return ts;
    }

    // (u,v) of the polar parameters: s along the collapsed side, rho the distance from it.
    static Vec2 uvOfPolar(const Chart& chart, double s, double rho) {
        Vec2 uv;
        uv[chart.alongAxis] = s;
        uv[1 - chart.alongAxis] = chart.atOne ? 1.0 - rho : rho;
        return uv;
    }

    // The square side at s = 0 / s = 1 of a polar chart (the sides next to the collapsed one).
    static int sideAtAlong(const Chart& chart, bool one) {
        if (chart.alongAxis == 0) return one ? 1 : 3;
        return one ? 2 : 0;
    }

    // The parameter of the side next to the collapsed one at distance rho from it.
    static double sideParamOfRho(const Chart& chart, double rho) { return chart.atOne ? 1.0 - rho : rho; }

    // The apex angle between the two sides that meet at a collapsed side (for a sector chart).
    double apexAngle(const Chart& chart) const {
        constexpr double kProbe = 1e-4;  // a small step in the parameter off the apex
        const Vec2 apexUv = uvOfPolar(chart, 0.0, 0.0);
        const Vec3 apex = m_surface.point(apexUv.x(), apexUv.y());
        const Vec2 a = uvOfPolar(chart, 0.0, kProbe), b = uvOfPolar(chart, 1.0, kProbe);
        const Vec3 da = m_surface.point(a.x(), a.y()) - apex, db = m_surface.point(b.x(), b.y()) - apex;
        const double angle = std::acos(std::clamp(da.normalized().dot(db.normalized()), -1.0, 1.0));
        return std::isfinite(angle) ? std::clamp(angle, kPi / 12.0, kPi) : kPi / 2.0;
    }

    // The polar chart's boundary between rho = 0 and rho = rhoEnd: a disk's circle (the
    // pole an isolated point) or a sector's sides.
    void buildPolarPiece(int collapsedSide, double rhoEnd, Chain* sharedEnd) {
        const int radial0 = collapsedSide;
        Chart chart = Chart::polarAt(radial0, false, kPi);
        const bool periodic = periodicIn(m_surface, chart.alongAxis);
        if (periodicIn(m_surface, 1 - chart.alongAxis))
            throw MeshingError(std::string("the surface's ") + kSideNames[collapsedSide] +
                               " collapses to a point but the surface is closed across it: cannot chart it");
        chart = Chart::polarAt(radial0, periodic, periodic ? 2.0 * kPi : 1.0);
        if (!periodic) chart = Chart::polarAt(radial0, false, apexAngle(chart));
        Piece piece;
        piece.chart = chart;
        piece.radialLimit = rhoEnd;
        const int pole = newNode(uvOfPolar(chart, 0.0, 0.0));
        const auto endLine = [&chart, rhoEnd](double s) { return uvOfPolar(chart, s, rhoEnd); };
        const int opposite = (collapsedSide + 2) % 4;
        const std::string endName = rhoEnd < 1.0 ? std::string("the line where the two polar charts meet")
                                                 : std::string(kSideNames[opposite]);
        if (periodic) {
            // A disk: the end line is a circle, its first and last nodes one.
            Chain end;
            if (sharedEnd && !sharedEnd->uv.empty()) {
                end = *sharedEnd;
            } else {
                std::vector<double> ts =
                    rhoEnd < 1.0 ? lineParameters(endLine, 0.0, 1.0, endName)
                                 : sideParameters(opposite, 0.0, 1.0, true, endName);
                const int first = newNode(endLine(0.0));
                end = chain(endLine, ts, first, first, nullptr, endName);
                if (sharedEnd) *sharedEnd = end;
            }
            std::vector<Vec2> pts;
            std::vector<int> ids;
            std::vector<std::string> names;
            for (std::size_t k = 0; k + 1 < end.uv.size(); ++k) {
                pts.push_back(chart.toChart(end.uv[k]));
                ids.push_back(end.nodes[k]);
                names.push_back(endName);
            }
            addLoop(piece, pts, ids, names, "the surface's boundary");
            piece.poleNode = pole;  // added with the holes known: a hole may enclose it
        } else {
            // A sector: pole, the side at s = 1, the end line backwards, the side at s = 0.
            const int s0 = sideAtAlong(chart, false), s1 = sideAtAlong(chart, true);
            const double ta = sideParamOfRho(chart, 0.0), tb = sideParamOfRho(chart, rhoEnd);
            const auto sideRange = [&](int side) {
                std::vector<double> ts = sideParameters(side, std::min(ta, tb), std::max(ta, tb), true, kSideNames[side]);
                if (ta > tb) std::reverse(ts.begin(), ts.end());
                return ts;
            };
            const auto onSide = [](int side) { return [side](double t) { return uvOnSide(side, t); }; };
            Chain end;
            int e0 = 0, e1 = 0;
            if (sharedEnd && !sharedEnd->uv.empty()) {
                end = *sharedEnd;
                e0 = end.nodes.front();
                e1 = end.nodes.back();
            } else {
                e0 = newNode(endLine(0.0));
                e1 = newNode(endLine(1.0));
                std::vector<double> ts = rhoEnd < 1.0 ? lineParameters(endLine, 0.0, 1.0, endName)
                                                      : sideParameters(opposite, 0.0, 1.0, true, endName);
                end = chain(endLine, ts, e0, e1, nullptr, endName);
                if (sharedEnd) *sharedEnd = end;
            }
            const Chain a = chain(onSide(s0), sideRange(s0), pole, e0, nullptr, kSideNames[s0]);
            const Chain b = chain(onSide(s1), sideRange(s1), pole, e1, nullptr, kSideNames[s1]);
            addChainLoop(piece, {b, reversed(end), reversed(a)}, "the surface's boundary");
        }
        pieces.push_back(std::move(piece));
    }

    void buildPolar(int collapsedSide) {
        buildPolarPiece(collapsedSide, 1.0, nullptr);
        addInnerCurves();
    }

    // Two opposite collapsed sides (a sphere): a polar chart at each, meeting at the middle
    // parameter line, whose nodes both share.
    void buildTwoPolar(int low, int high) {
        Chain split;
        buildPolarPiece(low, 0.5, &split);
        buildPolarPiece(high, 0.5, &split);
        addInnerCurves();
    }

    // ---- trimming curves ----------------------------------------------------------------

    // The curve's node parameters: its own, or at unit metric length on this surface.
    std::vector<double> curveNodes(const FrontalCurve& c) const {
        if (!c.curve) throw MeshingError("curve " + quoted(c.name) + " has no geometry");
        if (!c.nodes.empty()) {
            checkNodeList(c.nodes, "curve " + quoted(c.name));
            return c.nodes;
        }
        return metricCurveNodes(c, {CurveUser{&m_surface, &m_size}}, m_tol);
    }

    Vec2 project(const FrontalCurve& c, const Vec3& p, const std::optional<Vec2>& previous) const {
        const Projection pr =
            previous ? projectNear(m_surface, p, *previous, m_tol) : projectGlobal(m_surface, p, m_tol);
        if (!(pr.distance <= m_tol))
            throw MeshingError("curve " + quoted(c.name) + " is off the surface: its point " + formatPoint(p) +
                               " is " + formatNumber(pr.distance) + " from it (tolerance " + formatNumber(m_tol) + ")");
        if (previous) return pr.uv;
        return wrapIntoDomain(pr.uv, periodsOf(m_surface), false);
    }

    // A closed loop of curves, each oriented from its ends, projected in loop order: one chain
    // per curve, each ending where the next starts (the corners are the earlier curve's nodes).
    // `windings` (when given) gets the whole periods the loop turns through in (u,v): none for
    // a loop that closes there, one about a pole in its polar chart.
    std::vector<Chain> loopChains(const std::vector<FrontalCurve>& curves, const std::string& what,
                                  Vec2* windings = nullptr) {
        if (windings) *windings = Vec2::Zero();
        const std::size_t n = curves.size();
        std::vector<bool> reversedCurve(n, false);
        const auto end = [&](std::size_t k, bool last) {
            const bool r = reversedCurve[k];
            return curves[k].curve->point((last != r) ? 1.0 : 0.0);
        };
        for (const FrontalCurve& c : curves)
            if (!c.curve) throw MeshingError("curve " + quoted(c.name) + " has no geometry");
        const auto gapError = [&](std::size_t a, std::size_t b, double gap) {
            if (a == b)
                throw MeshingError(what + ": curve " + quoted(curves[a].name) + " does not close: its ends are " +
                                   formatNumber(gap) + " apart (tolerance " + formatNumber(m_tol) + ")");
            throw MeshingError(what + ": curves " + quoted(curves[a].name) + " and " + quoted(curves[b].name) +
                               " do not meet: gap " + formatNumber(gap) + " (tolerance " + formatNumber(m_tol) + ")");
        };
        if (n > 1) {
            const Vec3 a0 = curves[0].curve->point(0.0), a1 = curves[0].curve->point(1.0);
            const Vec3 b0 = curves[1].curve->point(0.0), b1 = curves[1].curve->point(1.0);
            const double forward = std::min((a1 - b0).norm(), (a1 - b1).norm());
            const double backward = std::min((a0 - b0).norm(), (a0 - b1).norm());
            if (forward > m_tol && backward > m_tol) gapError(0, 1, std::min(forward, backward));
            reversedCurve[0] = forward > m_tol;
            for (std::size_t k = 1; k < n; ++k) {
                const Vec3 p = end(k - 1, true);
                const double dStart = (curves[k].curve->point(0.0) - p).norm();
                const double dEnd = (curves[k].curve->point(1.0) - p).norm();
                if (dStart > m_tol && dEnd > m_tol) gapError(k - 1, k, std::min(dStart, dEnd));
                reversedCurve[k] = dStart > m_tol && dEnd <= m_tol;
            }
        }
        const double closing = (end(n - 1, true) - end(0, false)).norm();
        if (closing > m_tol) gapError(n - 1, 0, closing);

        std::vector<Chain> chains;
        std::optional<Vec2> previous;
        int firstNode = -1;
        Vec2 firstUv = Vec2::Zero();
        for (std::size_t k = 0; k < n; ++k) {
            std::vector<double> ts = curveNodes(curves[k]);
            if (reversedCurve[k]) std::reverse(ts.begin(), ts.end());
            Chain c;
            c.name = curves[k].name;
            for (std::size_t i = 0; i < ts.size(); ++i) {
                const Vec3 p = curves[k].curve->point(ts[i]);
                if (i == 0 && k > 0) {
                    // The corner: the previous curve's last node.
                    c.uv.push_back(chains.back().uv.back());
                    c.nodes.push_back(chains.back().nodes.back());
                    continue;
                }
                const Vec2 uv = project(curves[k], p, previous);
                previous = uv;
                const bool loopEnd = k + 1 == n && i + 1 == ts.size();
                if (loopEnd) {
                    const Vec2 turns = (uv - firstUv).array().round();
                    if (turns != Vec2::Zero()) {
                        if (!windings) windingError(what, c.name, p);
                        *windings = turns;
                        windPoint = p;
                    }
                    c.uv.push_back(firstUv);
                    c.nodes.push_back(firstNode);
                    continue;
                }
                c.uv.push_back(uv);
                c.nodes.push_back(newNode(uv));
                if (k == 0 && i == 0) firstNode = c.nodes.back(), firstUv = uv;
            }
            chains.push_back(std::move(c));
        }
        return chains;
    }

    Vec3 windPoint = Vec3::Zero();

    [[noreturn]] static void windingError(const std::string& what, const std::string& curve, const Vec3& p) {
        throw MeshingError(what + " winds around a closed direction of the surface (at curve " + quoted(curve) +
                           ", point " + formatPoint(p) + "): the frontal mesher needs loops that close in the chart");
    }

    // The chains shifted by whole periods so that their first point lies next to `reference`.
    void unwrapChains(std::vector<Chain>& chains, const Vec2& reference) const {
        const ChartPeriods periods = periodsOf(m_surface);
        const Vec2 shift = unwrapNear(chains.front().uv.front(), reference, periods) - chains.front().uv.front();
        for (Chain& c : chains)
            for (Vec2& uv : c.uv) uv += shift;
    }

    // The piece a curve's points lie in: the polar chart whose side of the split line holds the
    // first point; all of them must.
    Piece& pieceOf(const std::vector<Chain>& chains, const std::string& what) {
        if (pieces.size() == 1) return pieces[0];
        const Chart& chart = pieces[0].chart;
        const auto rho = [&](const Vec2& uv) {
            const double r = uv[1 - chart.alongAxis];
            return chart.atOne ? 1.0 - r : r;
        };
        const bool first = rho(chains.front().uv.front()) <= 0.5;
        for (const Chain& c : chains)
            for (std::size_t k = 0; k < c.uv.size(); ++k)
                if ((rho(c.uv[k]) <= 0.5) != first) {
                    const Vec3 p = m_surface.point(c.uv[k].x(), c.uv[k].y());
                    throw MeshingError(what + " (curve " + quoted(c.name) + ") crosses the middle parameter line at " +
                                       formatPoint(p) +
                                       " where the surface's two polar charts meet: not supported");
                }
        return pieces[first ? 0 : 1];
    }

    void addInnerCurves() {
        const Vec2 middle(0.5, 0.5);
        for (std::size_t h = 0; h < m_in.holes.size(); ++h) {
            if (m_in.holes[h].empty()) continue;
            const std::string what = "hole " + std::to_string(h + 1) + " (curve " + quoted(m_in.holes[h][0].name) + ")";
            Vec2 windings;
            std::vector<Chain> chains = loopChains(m_in.holes[h], what, &windings);
            unwrapChains(chains, m_in.outer.empty() ? middle : m_outerCentre);
            Piece& piece = pieceOf(chains, what);
            // Round a pole once along the collapsed side: closed in the polar chart.
            const Chart& chart = piece.chart;
            if (windings != Vec2::Zero() &&
                !(chart.polar && chart.periodic && windings[1 - chart.alongAxis] == 0.0 &&
                  std::abs(windings[chart.alongAxis]) == 1.0))
                windingError(what, m_in.holes[h][0].name, windPoint);
            addChainLoop(piece, chains, what);
        }
        for (const FrontalCurve& c : m_in.cracks) {
            const std::string what = "crack " + quoted(c.name);
            if (!c.curve) throw MeshingError("curve " + quoted(c.name) + " has no geometry");
            if ((c.curve->point(0.0) - c.curve->point(1.0)).norm() <= m_tol)
                throw MeshingError(what + " is closed: a closed curve inside the surface is a hole");
            const std::vector<double> ts = curveNodes(c);
            Chain ch;
            ch.name = c.name;
            std::optional<Vec2> previous;
            for (double t : ts) {
                const Vec2 uv = project(c, c.curve->point(t), previous);
                previous = uv;
                ch.uv.push_back(uv);
                ch.nodes.push_back(newNode(uv));
            }
            std::vector<Chain> chains{ch};
            unwrapChains(chains, m_in.outer.empty() ? middle : m_outerCentre);
            Piece& piece = pieceOf(chains, what);
            std::vector<int> points;
            for (std::size_t k = 0; k < chains[0].uv.size(); ++k) {
                points.push_back(int(piece.domain.points.size()));
                piece.domain.points.push_back(piece.chart.toChart(chains[0].uv[k]));
                piece.nodeOf.push_back(chains[0].nodes[k]);
                if (k > 0) {
                    piece.domain.constraints.push_back({points[k - 1], points[k]});
                    piece.constraintName.push_back(c.name);
                }
            }
            piece.cracks.push_back(points);
            piece.crackName.push_back(c.name);
        }
    }

    Vec2 m_outerCentre = Vec2(0.5, 0.5);

    // The chart of a band between loops that wind once around periodic direction k (a cylinder
    // trimmed by two rings): log-polar (Chart::logPolarBand, conformal on average along the outer
    // loop), oriented so that the outer loop is the outermost of the winding loops (the holes'
    // first points decide). Throws MeshingError (windingError) for a loop winding otherwise:
    // around both directions, more than once, or with a period other than 1.
    Chart bandChart(const std::vector<Chain>& chains, const Vec2& windings) {
        const ChartPeriods periods = periodsOf(m_surface);
        const int along = windings[0] != 0.0 ? 0 : 1, radial = 1 - along;
        if (windings[radial] != 0.0 || std::abs(windings[along]) != 1.0 || periods[along] != 1.0)
            windingError("the outer loop", m_in.outer[0].name, windPoint);
        double lo = 1e300, hi = -1e300;
        for (const Chain& c : chains)
            for (const Vec2& uv : c.uv) lo = std::min(lo, uv[radial]), hi = std::max(hi, uv[radial]);
        const double middle = 0.5 * (lo + hi);
        // Outermost: the outer loop beyond every winding hole in q (else in 1 - q).
        bool atOne = false;
        for (const auto& hole : m_in.holes) {
            if (hole.empty() || !hole[0].curve) continue;
            Vec2 uv = projectGlobal(m_surface, hole[0].curve->point(0.0), m_tol).uv;
            uv = unwrapNear(uv, Vec2::Constant(middle), periods);
            if (uv[radial] > hi) atOne = true;
        }
        std::vector<Vec2> samples;
        for (const Chain& c : chains) samples.insert(samples.end(), c.uv.begin(), c.uv.end());
        return Chart::logPolarBand(m_surface, along, atOne, samples);
    }

    void buildTrimmed() {
        Vec2 windings;
        std::vector<Chain> chains = loopChains(m_in.outer, "the outer loop", &windings);
        Piece piece;  // the identity chart, periodic parameters unwrapped along the loop
        if (windings != Vec2::Zero()) piece.chart = bandChart(chains, windings);
        Vec2 sum = Vec2::Zero();
        int count = 0;
        for (const Chain& c : chains)
            for (const Vec2& uv : c.uv) sum += uv, ++count;
        m_outerCentre = sum / double(count);
        addChainLoop(piece, chains, "the outer loop");
        pieces.push_back(std::move(piece));
        addInnerCurves();
    }

    // ---- loops and checks ------------------------------------------------------------------

    // Adds a loop (chart points, their nodes, the name of the edge from each to the next),
    // turned counter-clockwise when it is the piece's first (the outer one), clockwise otherwise.
    static void addLoop(Piece& piece, std::vector<Vec2> pts, std::vector<int> ids, std::vector<std::string> names,
                        const std::string& loopName) {
        if (pts.size() < 3) throw MeshingError(loopName + " has fewer than 3 nodes: it encloses no area");
        double area = 0.0;
        for (std::size_t k = 0; k < pts.size(); ++k) area += cross2(pts[k], pts[(k + 1) % pts.size()]);
        const bool outer = piece.loops.empty();
        if ((area < 0.0) == outer) {
            // Reversed: edge k -> k+1 becomes k+1 -> k, keeping its name.
            std::reverse(pts.begin(), pts.end());
            std::reverse(ids.begin(), ids.end());
            std::reverse(names.begin(), names.end());
            std::rotate(names.begin(), names.begin() + 1, names.end());
        }
        const int base = int(piece.domain.points.size());
        std::vector<int> loop;
        for (std::size_t k = 0; k < pts.size(); ++k) {
            piece.domain.points.push_back(pts[k]);
            piece.nodeOf.push_back(ids[k]);
            loop.push_back(base + int(k));
            piece.domain.boundary.push_back({base + int(k), base + int((k + 1) % pts.size())});
            piece.boundaryName.push_back(names[k]);
        }
        piece.loops.push_back(loop);
        piece.loopName.push_back(loopName);
    }

    Vec3 pointOf(const Piece& piece, const Vec2& xy) const {
        const Vec2 uv = piece.chart.toParam(xy);
        return m_surface.point(uv.x(), uv.y());
    }

    // Winding number of the closed loop about p (exact orientation tests).
    static int winding(const std::vector<Vec2>& pts, const std::vector<int>& loop, const Vec2& p) {
        int w = 0;
        for (std::size_t k = 0; k < loop.size(); ++k) {
            const Vec2& a = pts[std::size_t(loop[k])];
            const Vec2& b = pts[std::size_t(loop[(k + 1) % loop.size()])];
            if (a.y() <= p.y()) {
                if (b.y() > p.y() && orientation(a, b, p) > 0) ++w;
            } else if (b.y() <= p.y() && orientation(a, b, p) < 0) {
                --w;
            }
        }
        return w;
    }

    // No two edges (boundary or crack) cross or touch but at a shared end; holes inside the
    // outer loop and outside each other; cracks inside the domain.
    void checkPiece(const Piece& piece) const {
        const auto& pts = piece.domain.points;
        struct Segment {
            int a, b;
            const std::string* name;
            double minX, maxX;
        };
        std::vector<Segment> segments;
        const auto add = [&](const std::array<int, 2>& e, const std::string& name) {
            const Vec2 &p = pts[std::size_t(e[0])], &q = pts[std::size_t(e[1])];
            segments.push_back({e[0], e[1], &name, std::min(p.x(), q.x()), std::max(p.x(), q.x())});
        };
        for (std::size_t k = 0; k < piece.domain.boundary.size(); ++k) add(piece.domain.boundary[k], piece.boundaryName[k]);
        for (std::size_t k = 0; k < piece.domain.constraints.size(); ++k)
            add(piece.domain.constraints[k], piece.constraintName[k]);
        // Candidate pairs from a uniform grid of cells about two mean segment lengths wide (a
        // sweep along x alone is quadratic on a straight side of a fine boundary): each pair is
        // tested once, in the first cell both boxes share.
        Vec2 lo = pts.empty() ? Vec2::Zero() : pts[0], hi = lo;
        double totalLength = 0.0;
        for (const Segment& g : segments) {
            const Vec2 &p = pts[std::size_t(g.a)], &q = pts[std::size_t(g.b)];
            lo = lo.cwiseMin(p.cwiseMin(q));
            hi = hi.cwiseMax(p.cwiseMax(q));
            totalLength += (q - p).norm();
        }
        const double extent = std::max((hi - lo).maxCoeff(), 1e-300);
        double cellSize = segments.empty() ? extent : 2.0 * totalLength / double(segments.size());
        cellSize = std::max(cellSize, extent / 4096.0);
        if (!(cellSize > 0.0)) cellSize = extent;
        const auto cellOf = [&](double x, double lowest) { return long(std::floor((x - lowest) / cellSize)); };
        struct CellRange {
            long x0, x1, y0, y1;
        };
        std::vector<CellRange> ranges(segments.size());
        std::unordered_map<long long, std::vector<int>> cells;
        const long long stride = cellOf(hi.x(), lo.x()) + 2;
        for (std::size_t k = 0; k < segments.size(); ++k) {
            const Vec2 &p = pts[std::size_t(segments[k].a)], &q = pts[std::size_t(segments[k].b)];
            ranges[k] = {cellOf(std::min(p.x(), q.x()), lo.x()), cellOf(std::max(p.x(), q.x()), lo.x()),
                         cellOf(std::min(p.y(), q.y()), lo.y()), cellOf(std::max(p.y(), q.y()), lo.y())};
            for (long y = ranges[k].y0; y <= ranges[k].y1; ++y)
                for (long x = ranges[k].x0; x <= ranges[k].x1; ++x) cells[y * stride + x].push_back(int(k));
        }
        std::vector<std::pair<int, int>> candidates;
        for (const auto& [key, members] : cells) {
            const long cx = long(key % stride), cy = long(key / stride);
            for (std::size_t m = 0; m < members.size(); ++m)
                for (std::size_t n = m + 1; n < members.size(); ++n) {
                    const CellRange &r = ranges[std::size_t(members[m])], &q = ranges[std::size_t(members[n])];
                    if (std::max(r.x0, q.x0) != cx || std::max(r.y0, q.y0) != cy) continue;  // counted in another cell
                    candidates.emplace_back(std::min(members[m], members[n]), std::max(members[m], members[n]));
                }
        }
        // In a fixed order, so that the error reported is the same on every run.
        std::sort(candidates.begin(), candidates.end());
        for (const auto& [i, j] : candidates) {
            {
                const Segment& s = segments[std::size_t(i)];
                const Segment& t = segments[std::size_t(j)];
                const bool shareA = s.a == t.a || s.a == t.b, shareB = s.b == t.a || s.b == t.b;
                if (shareA && shareB) continue;
                const Vec2 &a = pts[std::size_t(s.a)], &b = pts[std::size_t(s.b)];
                const Vec2 &c = pts[std::size_t(t.a)], &d = pts[std::size_t(t.b)];
                if (shareA || shareB) {
                    // Adjacent edges meet at their shared end only, unless they fold back on
                    // each other.
                    const Vec2& far1 = shareA ? b : a;
                    const Vec2& o = shareA ? a : b;
                    const Vec2& far2 = (t.a == (shareA ? s.a : s.b)) ? d : c;
                    if (orientation(o, far1, far2) == 0 && (far1 - o).dot(far2 - o) > 0.0)
                        crossingError(piece, s, t, o);
                    continue;
                }
                const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
                const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
                if (o1 * o2 > 0 || o3 * o4 > 0) continue;
                if (o1 == 0 && o2 == 0) {
                    // Collinear: they meet when their extents overlap.
                    const Vec2 dir = b - a;
                    const double ta = 0.0, tb = dir.squaredNorm();
                    const double tc = (c - a).dot(dir), td = (d - a).dot(dir);
                    if (std::max(tc, td) < ta || std::min(tc, td) > tb) continue;
                }
                const double den = cross2(b - a, d - c);
                const Vec2 at = std::abs(den) > 0.0 ? Vec2(a + (b - a) * (cross2(c - a, d - c) / den)) : c;
                crossingError(piece, s, t, at);
            }
        }
        const auto firstOf = [&](const std::vector<int>& loop) { return pts[std::size_t(loop[0])]; };
        for (std::size_t h = 1; h < piece.loops.size(); ++h) {
            const Vec2 p = firstOf(piece.loops[h]);
            if (winding(pts, piece.loops[0], p) == 0)
                throw MeshingError(piece.loopName[h] + " lies outside " + piece.loopName[0] + " (its point " +
                                   formatPoint(pointOf(piece, p)) + ")");
            for (std::size_t g = 1; g < piece.loops.size(); ++g)
                if (g != h && winding(pts, piece.loops[g], p) != 0)
                    throw MeshingError(piece.loopName[h] + " lies inside " + piece.loopName[g] + " (its point " +
                                       formatPoint(pointOf(piece, p)) + ")");
        }
        for (std::size_t c = 0; c < piece.cracks.size(); ++c) {
            const Vec2 p = pts[std::size_t(piece.cracks[c][0])];
            bool inside = winding(pts, piece.loops[0], p) != 0;
            for (std::size_t g = 1; g < piece.loops.size() && inside; ++g) inside = winding(pts, piece.loops[g], p) == 0;
            if (!inside)
                throw MeshingError("crack " + quoted(piece.crackName[c]) + " lies outside the surface's domain (its point " +
                                   formatPoint(pointOf(piece, p)) + ")");
        }
    }

    template <class Segment>
    [[noreturn]] void crossingError(const Piece& piece, const Segment& s, const Segment& t, const Vec2& at) const {
        const std::string where = formatPoint(pointOf(piece, at));
        if (*s.name == *t.name)
            throw MeshingError(quoted(*s.name) + " crosses itself at " + where);
        throw MeshingError(quoted(*s.name) + " and " + quoted(*t.name) + " cross or touch at " + where);
    }
};

// The triangles of a crack's side that get copies of its inner nodes: at each inner node, the
// fan from the edge to the next node counter-clockwise round to the edge to the previous one.
// `replacement[t][c]` gets the copy's node for corner c of triangle t.
void doubleCrack(const std::vector<int>& crack, const std::vector<std::array<int, 3>>& triangles,
                 std::vector<std::array<int, 3>>& replacement, const std::vector<int>& nodeOfPoint,
                 std::vector<MeshNode>& nodes, const std::vector<std::vector<int>>& trianglesOfPoint,
                 const std::string& name) {
    for (std::size_t k = 1; k + 1 < crack.size(); ++k) {
        const int i = crack[k], prev = crack[k - 1], next = crack[k + 1];
        const int copy = int(nodes.size());
        nodes.push_back(nodes[std::size_t(nodeOfPoint[std::size_t(i)])]);
        const auto& fan = trianglesOfPoint[std::size_t(i)];
        // Triangle (i, a, b), counter-clockwise, steps about i from a to b.
        int from = next;
        for (std::size_t steps = 0; from != prev; ++steps) {
            int found = -1, corner = 0;
            for (int t : fan)
                for (int c = 0; c < 3; ++c)
                    if (triangles[std::size_t(t)][std::size_t(c)] == i &&
                        triangles[std::size_t(t)][std::size_t((c + 1) % 3)] == from)
                        found = t, corner = c;
            if (found < 0 || steps >= fan.size())
                throw MeshingError("crack " + quoted(name) + ": the mesh does not follow it at " +
                                   formatPoint(nodes[std::size_t(copy)].point));
            replacement[std::size_t(found)][std::size_t(corner)] = copy;
            from = triangles[std::size_t(found)][std::size_t((corner + 2) % 3)];
        }
    }
}

// Each piece meshed in its chart, then again on its previous mesh as background; the time of
// each pass run appended to `passTimesOut`.
std::vector<FrontalResult> meshPieces(const std::vector<Piece>& pieces, const FrontalSurfaceInput& input,
                                      std::vector<FrontalTimes>& passTimesOut) {
    const Surface& surface = *input.surface;
    // A pass whose background needs no growth correction would mesh the same metric again: the
    // passes have converged, and the ones left are skipped (the report counts those run).
    std::vector<FrontalResult> results;
    std::vector<bool> converged(pieces.size(), false);
    for (std::size_t pass = 0; pass <= std::size_t(std::max(0, input.adaptivePasses)); ++pass) {
        FrontalTimes passTimes;
        bool ran = false;
        for (std::size_t p = 0; p < pieces.size(); ++p) {
            const Piece& piece = pieces[p];
            const ChartMetric metric(surface, *input.size, piece.chart);
            try {
                if (pass == 0) {
                    results.push_back(meshFrontal(piece.domain, metric, input.mesher));
                } else {
                    if (converged[p]) continue;
                    std::optional<BackgroundMetric> background = gradedBackground(piece.chart, piece.domain.boundary, results[p], *input.size, surface);
                    if (!background) {
                        converged[p] = true;
                        continue;
                    }
                    results[p] = meshFrontal(piece.domain, *background, input.mesher);
                }
                ran = true;
            } catch (const TriangulationError& e) {
                throw MeshingError(std::string("frontal meshing of the surface's chart failed: ") + e.what());
            }
            passTimes.front += results[p].times.front;
            passTimes.enhancement += results[p].times.enhancement;
        }
        if (!ran) break;
        passTimesOut.push_back(passTimes);
    }

    return results;
}

// The pieces' triangles as faces of mesh nodes (new nodes appended to `nodes`, cracks'
// nodes doubled, pole fans added), counter-clockwise about S_u x S_v.
std::vector<std::array<int, 3>> chartFaces(const std::vector<Piece>& pieces, std::vector<FrontalResult>& results,
                                           const Surface& surface, std::vector<MeshNode>& nodes) {
    std::vector<std::array<int, 3>> faces;
    std::size_t newNodes = 0, newFaces = 0;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        newNodes += results[p].points.size() - pieces[p].domain.points.size();
        newFaces += results[p].triangles.size() + pieces[p].poleFan.size();
    }
    nodes.reserve(nodes.size() + newNodes);
    faces.reserve(newFaces);
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        const Piece& piece = pieces[p];
        FrontalResult& result = results[p];
        std::vector<int> nodeOfPoint = piece.nodeOf;
        for (std::size_t k = piece.domain.points.size(); k < result.points.size(); ++k) {
            const Vec2 uv = piece.chart.toParam(result.points[k]);
            nodes.push_back({wrapIntoDomain(uv, periodsOf(surface)), surface.point(uv.x(), uv.y())});
            nodeOfPoint.push_back(int(nodes.size()) - 1);
        }
        const std::vector<std::array<int, 3>>& triangles = result.triangles;
        std::vector<std::array<int, 3>> replacement(triangles.size(), {-1, -1, -1});
        if (!piece.cracks.empty()) {
            std::vector<std::vector<int>> trianglesOfPoint(result.points.size());
            for (std::size_t t = 0; t < triangles.size(); ++t)
                for (int v : triangles[t]) trianglesOfPoint[std::size_t(v)].push_back(int(t));
            for (std::size_t c = 0; c < piece.cracks.size(); ++c)
                doubleCrack(piece.cracks[c], triangles, replacement, nodeOfPoint, nodes, trianglesOfPoint,
                            piece.crackName[c]);
        }
        // Counter-clockwise in the chart; the chart keeps (u,v)'s orientation when
        // d(u,v)/d(x,y) has a positive determinant (checked inside the chart, away from a pole).
        bool flip = false;
        if (!triangles.empty()) {
            const auto& t0 = result.triangles[0];
            const Vec2 c = (result.points[std::size_t(t0[0])] + result.points[std::size_t(t0[1])] +
                            result.points[std::size_t(t0[2])]) / 3.0;
            flip = piece.chart.paramJacobian(c, nullptr).determinant() < 0.0;
        }
        for (std::size_t k = 1; k < piece.poleFan.size(); ++k) {
            std::array<int, 3> f{piece.poleFan[0], piece.poleFan[k], piece.poleFan[k % (piece.poleFan.size() - 1) + 1]};
            if (flip) std::swap(f[1], f[2]);
            faces.push_back(f);
        }
        for (std::size_t t = 0; t < triangles.size(); ++t) {
            std::array<int, 3> f{};
            for (std::size_t c = 0; c < 3; ++c) {
                const int copy = replacement[t][c];
                f[c] = copy >= 0 ? copy : nodeOfPoint[std::size_t(triangles[t][c])];
            }
            if (flip) std::swap(f[1], f[2]);
            if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0])
                throw MeshingError("the mesh spans a whole closed direction of the surface near " +
                                   formatPoint(nodes[std::size_t(f[0])].point) +
                                   ": the size is too coarse for the surface");
            faces.push_back(f);
        }
    }

    return faces;
}

// The quality report of a mesh given as faces and edges of vertex ids (frontalQuality's
// figures): pointOf(i) and uvOf(i) give vertex i's position and (u,v); faces list the vertices
// in the order OpenMesh's face circulator visits them, edges go from the halfedge 0's start to
// its end, so that every figure is the same, rounding included, as measured on the ShellMesh.
template <class PointOf, class UvOf>
FrontalQuality qualityOf(std::size_t vertexCount, const PointOf& pointOf, const UvOf& uvOf,
                         const std::vector<std::array<int, 3>>& faces, const std::vector<std::array<int, 2>>& edges,
                         const Surface& surface, const SizeField& size) {
    const bool curvature = size.spec().chord.has_value();
    // One size everywhere: the metric is I / h^2, under which alpha~ is alpha and an edge's
    // metric length its length over h, exactly; the general path below gives the same.
    const bool uniform = size.spec().isUniform();
    const double h = size.spec().defaultSize;
    std::vector<Metric3> metrics(uniform ? 0 : vertexCount);
    std::vector<char> known(uniform ? 0 : vertexCount, 0);
    const auto metricOf = [&](int v) -> const Metric3& {
        const std::size_t i = std::size_t(v);
        if (!known[i]) {
            metrics[i] = size.metric(pointOf(v), curvature ? maxCurvature(surface, uvOf(v)) : 0.0);
            known[i] = 1;
        }
        return metrics[i];
    };
    FrontalQuality q;
    std::vector<double> alphas;
    alphas.reserve(faces.size());
    double metricSum = 0.0, metricMin = 1.0;
    for (const auto& f : faces) {
        const Vec3 a = pointOf(f[0]), b = pointOf(f[1]), c = pointOf(f[2]);
        alphas.push_back(triangleAlpha(a, b, c));
        if (uniform) {
            metricSum += alphas.back();
            metricMin = std::min(metricMin, alphas.back());
            continue;
        }
        // alpha~ in the triangle's plane: the metrics restricted to it.
        const Vec3 n = (b - a).cross(c - a);
        double alpha = 0.0;
        if (n.norm() > 0.0) {
            const Vec3 e1 = (b - a).normalized(), e2 = n.normalized().cross(e1);
            const std::array<Vec2, 3> p{Vec2(0, 0), Vec2((b - a).dot(e1), (b - a).dot(e2)),
                                        Vec2((c - a).dot(e1), (c - a).dot(e2))};
            std::array<Metric2, 3> m;
            for (std::size_t k = 0; k < 3; ++k) m[k] = surfaceMetric(metricOf(f[k]), e1, e2);
            alpha = metricAlpha(p, m);
        }
        metricSum += alpha;
        metricMin = std::min(metricMin, alpha);
    }
    q.alpha = qualityStats(alphas);
    if (!alphas.empty()) {
        q.metricAlphaMean = metricSum / double(alphas.size());
        q.metricAlphaMin = metricMin;
    }
    std::size_t nearUnit = 0, withinSqrt2 = 0;
    for (const auto& e : edges) {
        const Vec3 d = pointOf(e[1]) - pointOf(e[0]);
        const double l = uniform ? d.norm() / h : metricEdgeLength3(metricOf(e[0]), metricOf(e[1]), d);
        nearUnit += l >= 0.7 && l <= 1.3;
        withinSqrt2 += l >= std::sqrt(0.5) && l <= std::sqrt(2.0);
    }
    q.edges = edges.size();
    if (q.edges > 0) {
        q.edgesNearUnit = double(nearUnit) / double(q.edges);
        q.edgesWithinSqrt2 = double(withinSqrt2) / double(q.edges);
    }
    return q;
}

// The face R-tree of the faces (face k is faces[k]).
FaceIndex faceIndexOf(const std::vector<MeshNode>& nodes, const std::vector<std::array<int, 3>>& faces) {
    std::vector<Box3> boxes(faces.size());
    for (std::size_t k = 0; k < faces.size(); ++k) {
        const Vec3 &a = nodes[std::size_t(faces[k][0])].point, &b = nodes[std::size_t(faces[k][1])].point,
                   &c = nodes[std::size_t(faces[k][2])].point;
        boxes[k].min = a.cwiseMin(b).cwiseMin(c);
        boxes[k].max = a.cwiseMax(b).cwiseMax(c);
    }
    FaceIndex index;
    index.build(boxes);
    return index;
}

// Faces from which the R-tree goes to a second thread: below, starting the thread costs more
// than it saves.
constexpr std::size_t kSecondThreadFaces = 2000;

// The mesh's live edges as (from, to) of their halfedge 0, by vertex index.
std::vector<std::array<int, 2>> edgesOf(const TriMesh& mesh) {
    std::vector<std::array<int, 2>> edges;
    edges.reserve(mesh.n_edges());
    for (auto e : mesh.edges()) {
        const auto h0 = mesh.halfedge_handle(e, 0);
        edges.push_back({mesh.from_vertex_handle(h0).idx(), mesh.to_vertex_handle(h0).idx()});
    }
    return edges;
}

// The half-edge mesh of the faces: boundary edges flagged, periods set, regions found, face
// R-tree built; with `quality`, frontalQuality's figures of it in *quality.
ShellMesh weldShell(const std::vector<MeshNode>& nodes, const std::vector<std::array<int, 3>>& faces,
                    const Surface& surface, const SizeField& size, FrontalQuality* quality) {
    // The R-tree on a second thread (from the node and face arrays, which nothing changes
    // meanwhile) while this one builds the half-edge mesh, its regions and the quality report:
    // about equal shares. Small meshes skip the thread. A refused face throws here, after the
    // thread has finished (the future's destructor waits).
    auto futureIndex = std::async(faces.size() >= kSecondThreadFaces ? std::launch::async : std::launch::deferred,
                                  [&] { return faceIndexOf(nodes, faces); });
    ShellMesh shell;
    TriMesh& mesh = shell.mesh();
    std::vector<int> vertexOf(nodes.size(), -1);
    for (const auto& f : faces)
        for (int n : f) vertexOf[std::size_t(n)] = 0;
    std::size_t used = 0;
    for (int& v : vertexOf)
        if (v == 0) v = int(used++);
    shell.reserveRoom(used, used + faces.size() + 1, faces.size());
    for (std::size_t n = 0; n < nodes.size(); ++n) {
        if (vertexOf[n] < 0) continue;
        const VH vh = mesh.add_vertex(toOm(nodes[n].point));
        shell.setUv(vh, nodes[n].uv);
    }
    std::vector<std::array<int, 3>> vertexFaces(faces.size());
    for (std::size_t k = 0; k < faces.size(); ++k)
        for (std::size_t c = 0; c < 3; ++c) vertexFaces[k][c] = vertexOf[std::size_t(faces[k][c])];
    for (std::size_t k = 0; k < faces.size(); ++k) {
        const auto& f = vertexFaces[k];
        const auto fh = mesh.add_face(VH(f[0]), VH(f[1]), VH(f[2]));
        if (!fh.is_valid())
            throw MeshingError("the charts' meshes do not weld into a manifold mesh near " +
                               formatPoint(nodes[std::size_t(faces[k][0])].point));
    }
    for (auto e : mesh.edges())
        shell.setEdgeFlags(e, mesh.is_boundary(e) ? std::uint8_t(EdgeOnBoundary) : std::uint8_t(0));
    shell.setPeriods(surface.periodicU() ? 1.0 : 0.0, surface.periodicV() ? 1.0 : 0.0);
    shell.findRegions();
    // Every face is live and in a kept region: the report of all of them, from the arrays.
    if (quality)
        *quality = qualityOf(
            used, [&](int v) { return shell.position(VH(v)); }, [&](int v) { return shell.uv(VH(v)); },
            vertexFaces, edgesOf(mesh), surface, size);
    shell.faceIndex() = futureIndex.get();
    return shell;
}

}  // namespace

ShellMesh meshFrontalSurface(const FrontalSurfaceInput& input, FrontalSurfaceReport* report) {
    if (!input.surface || !input.size) throw MeshingError("frontal meshing needs a surface and a size field");
    if (!(input.tolerance > 0.0) || !std::isfinite(input.tolerance))
        throw MeshingError("frontal meshing needs a positive tolerance, got " + formatNumber(input.tolerance));
    const Surface& surface = *input.surface;
    FrontalStageTimes times;

    auto clock = SteadyClock::now();
    Builder builder(input);
    builder.build();
    refuseTooManyNodes(builder.pieces, surface, *input.size, input.mesher.maxNodes);
    builder.checkPieces();
    times.boundary = secondsSince(clock);

    std::vector<FrontalResult> results = meshPieces(builder.pieces, input, times.passes);
    clock = SteadyClock::now();
    const std::vector<std::array<int, 3>> faces = chartFaces(builder.pieces, results, surface, builder.nodes);
    FrontalQuality quality;
    ShellMesh shell = weldShell(builder.nodes, faces, surface, *input.size, report ? &quality : nullptr);
    times.weld = secondsSince(clock);

    if (report) {
        report->elements = shell.faceCount();
        report->times = times;
        report->quality = quality;
    }
    return shell;
}

std::vector<double> metricCurveNodes(const FrontalCurve& curve, const std::vector<CurveUser>& users, double tolerance) {
    if (!curve.curve) throw MeshingError("curve " + quoted(curve.name) + " has no geometry");
    if (users.empty()) throw MeshingError("curve " + quoted(curve.name) + " has no surface using it");
    const Curve& c = *curve.curve;
    const bool closed = (c.point(0.0) - c.point(1.0)).norm() <= tolerance;
    // Per user, the projections found so far by curve parameter: the start of the next one.
    std::vector<std::map<double, Vec2>> found(users.size());
    const auto path = [&](double t, Vec3& p, Metric3& m) {
        p = c.point(t);
        bool first = true;
        for (std::size_t k = 0; k < users.size(); ++k) {
            const Surface& s = *users[k].surface;
            const SizeField& size = *users[k].size;
            Projection pr;
            auto& known = found[k];
            if (known.empty()) {
                pr = projectGlobal(s, p, tolerance);
            } else {
                auto it = known.lower_bound(t);
                if (it == known.end() || (it != known.begin() && std::abs(std::prev(it)->first - t) < std::abs(it->first - t)))
                    --it;
                pr = projectNear(s, p, it->second, tolerance);
            }
            if (!(pr.distance <= tolerance))
                throw MeshingError("curve " + quoted(curve.name) + " is off a surface that uses it: its point " +
                                   formatPoint(p) + " is " + formatNumber(pr.distance) + " from it (tolerance " +
                                   formatNumber(tolerance) + ")");
            known[t] = pr.uv;
            const Metric3 mk = size.metric(p, size.spec().chord ? maxCurvature(s, pr.uv) : 0.0);
            m = first ? mk : intersectMetrics(m, mk);
            first = false;
        }
    };
    return unitMetricNodes(path, closed, std::size_t(50'000'000), "curve " + quoted(curve.name));
}

FrontalQuality frontalQuality(const ShellMesh& shell, const Surface& surface, const SizeField& size) {
    const TriMesh& mesh = shell.mesh();
    const auto counted = [&](TriMesh::FaceHandle f) {
        if (!f.is_valid() || mesh.status(f).deleted()) return false;
        const int r = shell.faceRegion(f);
        return !(r >= 0 && r < int(shell.regions().size()) && shell.regions()[std::size_t(r)].removed);
    };
    std::vector<std::array<int, 3>> faces;
    faces.reserve(mesh.n_faces());
    for (auto f : mesh.faces()) {
        if (!counted(f)) continue;
        std::array<int, 3> v{};
        std::size_t i = 0;
        for (auto fv : mesh.fv_range(f)) v[i++] = fv.idx();
        faces.push_back(v);
    }
    std::vector<std::array<int, 2>> edges;
    edges.reserve(mesh.n_edges());
    for (auto e : mesh.edges()) {
        if (mesh.status(e).deleted()) continue;
        const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
        if (!counted(mesh.face_handle(h0)) && !counted(mesh.face_handle(h1))) continue;
        edges.push_back({mesh.from_vertex_handle(h0).idx(), mesh.to_vertex_handle(h0).idx()});
    }
    return qualityOf(
        mesh.n_vertices(), [&](int v) { return shell.position(VH(v)); }, [&](int v) { return shell.uv(VH(v)); },
        faces, edges, surface, size);
}

}  // namespace shellforge
