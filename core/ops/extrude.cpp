// Sketch-and-extrude (Mezentsev & Woehler, see README References), in place behind a
// MeshCheckpoint: the mesh is edited where it is, and every existing vertex an edit is about to
// change is handed to the checkpoint first, so a failure at any stage after the imprint started
// restores the mesh exactly (it used to be copied whole for that).
//
// Stages: (1) the base ring imprinted (imprintStroke, on the same checkpoint), its short edges
// collapsed, its inside found; (2) the profile put in its plane and swept into chords, the faces
// inside the ring removed, a scaled copy of the drawn loop placed per chord and sewn to the one
// below, the top closed; (3) the new faces and the deck around the ring optimized
// (optimizeMesh); (4) the regions found again. What goes to the checkpoint, each before the
// change: the imprint's own stars; the one-rings of both ends of every edge tested for a
// collapse (OpenMesh's is_collapse_ok tags them, and the collapse changes the removed vertex's
// one-ring); the corners of the inside faces (every ring vertex is one, so they also cover the
// strips sewn to the ring); the old corners of the optimization zone and their neighbours (the
// optimizer's own collapse test tags those); under a caller's checkpoint, the faces
// findRegions relabels. The inputs and the camera are checked before anything is edited.
//
// Cost at 100k faces (bench_extrude): the copy no longer made was ~2.4 ms (copy and release)
// of ~105 ms; the hand-overs cost ~0.6 ms, so the net saving is ~1 ms, and one mesh less in
// memory at the peak.
#include "ops/extrude.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <unordered_map>

#include "geometry/format.h"
#include "geometry/stopwatch.h"
#include "geometry/stroke.h"
#include "mesh/constrained_triangulation.h"
#include "ops/imprint.h"
#include "ops/mesh_optimize.h"

namespace shellforge {

namespace {

using namespace mesh_handles;

[[noreturn]] void fail(const std::string& what) { throw ExtrudeError(what); }

// Profile corners sharper than this stay profile points (and their rings become feature edges).
constexpr double kCornerAngleDeg = 30.0;
// How much closer to perpendicular (the cosine of the chord with the profile's tangents) a chord
// advancing one walker must be than one advancing both to be chosen (about 3 degrees).
constexpr double kSweepHysteresis = 0.05;
// The same for a silhouette drawn by hand (about 17 degrees): its sides are never quite
// parallel nor straight, and a walker advanced alone fans rings about the other one, crowding
// them there into slivers; a hand means levels unless the profile clearly turns.
constexpr double kHandSweepHysteresis = 0.3;

// --- the base stroke ------------------------------------------------------------------------

// Mean edge length of the faces nearest to the base points, measured before imprinting (the
// imprint leaves short edges along the stroke that say nothing about the mesh's size).
double edgeLengthNear(const ShellMesh& m, const std::vector<Vec3>& base) {
    const TriMesh& mesh = m.mesh();
    double sum = 0.0;
    int count = 0;
    for (const Vec3& p : base) {
        const FH f = m.nearestFace(p);
        if (!f.is_valid()) continue;
        for (auto h : mesh.fh_range(f)) {
            sum += (m.position(mesh.to_vertex_handle(h)) - m.position(mesh.from_vertex_handle(h)))
                       .norm();
            ++count;
        }
    }
    return count ? sum / count : 0.0;
}

// The base stroke conditioned (geometry/stroke: a hand's overshoot or loop at the close
// trimmed; jitter and uneven spacing smoothed and resampled to the mesh's local edge length
// `spacing`, which keeps ring nodes from crowding the mesh's vertices); refuses strokes that are
// not loops. A stroke already even and smooth (a scripted one) is used as it is.
std::vector<Vec3> closedBase(const std::vector<Vec3>& base, double spacing, double tolerance) {
    const ConditionedStroke conditioned = conditionClosedStroke(base, spacing, tolerance);
    const std::vector<Vec3>& points = conditioned.trimmed;
    if (points.size() < 3)
        fail("base ring: a closed stroke needs at least 3 distinct points, got " +
             std::to_string(points.size()) + "; draw the base as a closed loop around the boss's foot");
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < points.size(); ++i)
        length += (points[i + 1] - points[i]).norm();
    const double meanSegment = length / double(points.size() - 1);
    const double gap = (points.back() - points.front()).norm();
    // A drawn loop ends near where it began; a gap of several stroke segments (or, for a stroke
    // sampled more finely than the mesh, of more than two mesh edges) is an open stroke.
    const double allowedGap = std::max(2.5 * meanSegment, 2.0 * spacing);
    if (gap > allowedGap)
        fail("base ring is open: the base stroke ends at " + formatPoint(points.back(), 6) + ", " +
             formatNumber(gap, 6) + " from its start " + formatPoint(points.front(), 6) +
             " (at most " + formatNumber(allowedGap, 6) + "); draw the base as a closed loop");
    if (conditioned.points.size() < 3)
        fail("base ring: a closed stroke needs at least 3 distinct points, got " +
             std::to_string(conditioned.points.size()) + "; draw a larger closed loop");
    return conditioned.points;
}

// The ring as a cycle of mesh vertices: the imprint's chain, with any vertices it put between
// consecutive chain vertices (along the chain's flagged edges) filled in.
std::vector<VH> ringOfChain(const ShellMesh& m, const std::vector<VH>& chain) {
    const TriMesh& mesh = m.mesh();
    std::vector<VH> nodes;
    for (VH v : chain)
        if (nodes.empty() || nodes.back() != v) nodes.push_back(v);
    while (nodes.size() > 1 && nodes.back() == nodes.front()) nodes.pop_back();
    std::vector<VH> ring;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const VH a = nodes[i], b = nodes[(i + 1) % nodes.size()];
        ring.push_back(a);
        if (mesh.find_halfedge(a, b).is_valid()) continue;
        // Shortest path over trimming edges (breadth first, bounded).
        std::unordered_map<int, VH> previous{{a.idx(), VH()}};
        std::vector<VH> frontier{a};
        bool found = false;
        for (int depth = 0; depth < 256 && !found && !frontier.empty(); ++depth) {
            std::vector<VH> next;
            for (VH v : frontier) {
                for (auto h : mesh.voh_range(v)) {
                    if (!(m.edgeFlags(mesh.edge_handle(h)) & EdgeOnTrimming)) continue;
                    const VH w = mesh.to_vertex_handle(h);
                    if (!previous.emplace(w.idx(), v).second) continue;
                    if (w == b) found = true;
                    next.push_back(w);
                }
            }
            frontier = std::move(next);
        }
        if (!found)
            fail("base ring: the imprinted stroke is not a chain of edges between " +
                 formatPoint(m.position(a), 6) + " and " + formatPoint(m.position(b), 6) +
                 "; draw the ring away from the surface's edges and earlier curves, or use more segments on the surface");
        std::vector<VH> between;
        for (VH v = previous[b.idx()]; v != a; v = previous[v.idx()]) between.push_back(v);
        ring.insert(ring.end(), between.rbegin(), between.rend());
    }
    std::unordered_map<int, int> seen;
    for (VH v : ring)
        if (++seen[v.idx()] > 1)
            fail("base ring crosses itself at " + formatPoint(m.position(v), 6) +
                 ": draw a simple closed loop");
    if (ring.size() < 3)
        fail("base ring has fewer than 3 vertices after imprinting; draw a larger ring or use more segments on the "
             "surface");
    return ring;
}

// The vertices and their neighbours, for handing over what OpenMesh's is_collapse_ok touches.
std::vector<VH> withNeighbours(const TriMesh& mesh, const std::vector<VH>& vertices) {
    std::vector<VH> out = vertices;
    for (VH v : vertices)
        for (VH w : mesh.vv_range(v)) out.push_back(w);
    return out;
}

// Collapses ring vertices closer than `minLength` to their ring neighbour onto it (the imprint
// puts a vertex wherever the stroke crosses a mesh edge, some very near a stroke point). The
// kept vertex does not move, so it stays on the surface; a collapse that would flip or flatten a
// face is skipped. Keeps the ring edges flagged and the R-tree current. Before a candidate is
// tested, the one-rings of both ends go to `undo`: is_collapse_ok tags them (OpenMesh's TAGGED
// status bit, left set), and a collapse changes the removed vertex's one-ring.
void mergeShortRingEdges(ShellMesh& shell, std::vector<VH>& ring, double minLength,
                         MeshCheckpoint& undo) {
    TriMesh& m = shell.mesh();
    for (std::size_t pass = 0; pass < 2; ++pass) {
        for (std::size_t i = 0; ring.size() > 3 && i < ring.size(); ++i) {
            const std::size_t j = (i + 1) % ring.size();
            const VH v0 = ring[j], v1 = ring[i];  // remove the later one
            if ((shell.position(v0) - shell.position(v1)).norm() >= minLength) continue;
            const HH h = m.find_halfedge(v0, v1);
            if (!h.is_valid() || m.is_boundary(v0)) continue;
            undo.keepStars(withNeighbours(m, {v0, v1}));
            if (!m.is_collapse_ok(h)) continue;
            bool ok = true;
            const Vec3 target = shell.position(v1);
            std::vector<FH> changed;
            for (auto f : m.vf_range(v0)) {
                changed.push_back(f);
                std::array<Vec3, 3> before, after;
                int k = 0;
                bool hasV1 = false;
                for (VH w : m.fv_range(f)) {
                    hasV1 = hasV1 || w == v1;
                    before[std::size_t(k)] = shell.position(w);
                    after[std::size_t(k++)] = w == v0 ? target : shell.position(w);
                }
                if (hasV1) continue;
                const Vec3 n0 = (before[1] - before[0]).cross(before[2] - before[0]);
                const Vec3 n1 = (after[1] - after[0]).cross(after[2] - after[0]);
                ok = ok && n0.dot(n1) > 0.0 && triangleAlpha(after[0], after[1], after[2]) > 0.2;
            }
            if (!ok) continue;
            for (FH f : changed) shell.faceIndex().remove(f.idx(), shell.faceBox(f));
            m.collapse(h);
            for (FH f : changed) {
                if (m.status(f).deleted()) continue;
                shell.faceIndex().insert(f.idx(), shell.faceBox(f));
                shell.setStructuredCell(f, 0);  // a corner moved: no longer half of a grid cell
            }
            ring.erase(ring.begin() + long(j));
            if (j < i) --i;
        }
    }
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const HH h = m.find_halfedge(ring[i], ring[(i + 1) % ring.size()]);
        if (h.is_valid())
            shell.setEdgeFlags(m.edge_handle(h),
                               shell.edgeFlags(m.edge_handle(h)) | EdgeOnTrimming);
    }
}

std::vector<HH> ringHalfedges(const TriMesh& mesh, const std::vector<VH>& ring) {
    std::vector<HH> h(ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i)
        h[i] = mesh.find_halfedge(ring[i], ring[(i + 1) % ring.size()]);
    return h;
}

// The faces on the ring's inside: the side away from the mesh boundary, or the smaller side.
// Both sides are flood-filled in lockstep without crossing the ring, so the cost is about
// twice the inside. Reverses `ring` so that the inside is on its left.
std::vector<FH> insideFaces(const ShellMesh& m, std::vector<VH>& ring, bool& reversed) {
    const TriMesh& mesh = m.mesh();
    std::vector<HH> halfedges = ringHalfedges(mesh, ring);
    std::vector<char> onRing(mesh.n_edges(), 0);
    for (HH h : halfedges) onRing[std::size_t(mesh.edge_handle(h).idx())] = 1;
    std::vector<signed char> side(mesh.n_faces(), -1);
    struct Fill {
        std::vector<FH> faces;
        std::size_t next = 0;
        bool touchesBoundary = false;
        bool done() const { return next == faces.size(); }
    };
    std::array<Fill, 2> fill;
    for (int s = 0; s < 2; ++s) {
        for (HH h : halfedges) {
            const FH f = mesh.face_handle(s == 0 ? h : mesh.opposite_halfedge_handle(h));
            if (!f.is_valid()) {
                fill[std::size_t(s)].touchesBoundary = true;
                continue;
            }
            signed char& mark = side[std::size_t(f.idx())];
            if (mark == 1 - s)
                fail(
                    "base ring does not enclose a part of the surface: a face lies on both of its "
                    "sides near " +
                    formatPoint(m.position(mesh.to_vertex_handle(h)), 6));
            if (mark == -1) {
                mark = static_cast<signed char>(s);
                fill[std::size_t(s)].faces.push_back(f);
            }
        }
    }
    if (fill[0].faces.empty() || fill[1].faces.empty())
        fail("base ring lies on the boundary of the surface: one of its sides has no faces; draw the ring inside "
             "the surface, clear of its edges");
    int inside = -1;
    std::array<int, 2> finishOrder{-1, -1};
    int finished = 0;
    for (std::size_t guard = 0; inside < 0 && guard <= 2 * mesh.n_faces() + 2; ++guard) {
        for (int s = 0; s < 2 && inside < 0; ++s) {
            Fill& fs = fill[std::size_t(s)];
            if (!fs.done()) {
                const FH f = fs.faces[fs.next++];
                for (auto h : mesh.fh_range(f)) {
                    if (onRing[std::size_t(mesh.edge_handle(h).idx())]) continue;
                    const FH g = mesh.opposite_face_handle(h);
                    if (!g.is_valid()) {
                        fs.touchesBoundary = true;
                        continue;
                    }
                    signed char& mark = side[std::size_t(g.idx())];
                    if (mark == 1 - s)
                        fail(
                            "base ring does not separate the surface: its two sides are connected "
                            "(near " +
                            formatPoint(m.position(mesh.from_vertex_handle(h)), 6) + ")");
                    if (mark == -1) {
                        mark = static_cast<signed char>(s);
                        fs.faces.push_back(g);
                    }
                }
                if (fs.done()) finishOrder[std::size_t(finished++)] = s;
            }
            // A finished side away from the boundary is the inside; when both sides reach the
            // boundary (or neither does), the side that finished first is the smaller one.
            for (int k = 0; k < finished; ++k) {
                const int t = finishOrder[std::size_t(k)];
                if (!fill[std::size_t(t)].touchesBoundary) {
                    inside = t;
                    break;
                }
            }
            if (inside < 0 && finished > 0 && fill[0].touchesBoundary && fill[1].touchesBoundary)
                inside = finishOrder[0];
        }
    }
    if (inside < 0)
        fail("base ring: could not tell its inside from its outside; draw a ring that encloses part of the "
             "surface, clear of its edges");
    reversed = inside == 1;
    if (reversed) std::reverse(ring.begin(), ring.end());
    return std::move(fill[std::size_t(inside)].faces);
}

// Normalized average of the ring's vertex normals (area-weighted face normals around each).
Vec3 ringNormal(const ShellMesh& m, const std::vector<VH>& ring) {
    const TriMesh& mesh = m.mesh();
    Vec3 sum = Vec3::Zero();
    for (VH v : ring) {
        Vec3 n = Vec3::Zero();
        for (auto f : mesh.vf_range(v)) {
            auto fv = mesh.cfv_iter(f);
            const Vec3 a = m.position(*fv), b = m.position(*++fv), c = m.position(*++fv);
            n += (b - a).cross(c - a);
        }
        if (n.norm() > 0.0) sum += n.normalized();
    }
    if (!(sum.norm() > 1e-12 * double(ring.size())))
        fail("base ring: its vertex normals cancel out (no mean normal); draw a smaller ring, on a part of the "
             "surface that faces one way");
    return sum.normalized();
}

// --- the camera -------------------------------------------------------------------------------

struct Camera {
    Eigen::Matrix4d viewProjection, inverse;
    double width = 0.0, height = 0.0;

    // Window pixel of a point, false if the point is behind the camera.
    bool pixel(const Vec3& p, Vec2& px) const {
        const Eigen::Vector4d clip = viewProjection * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
        if (!(clip.w() > 0.0)) return false;
        px = Vec2((clip.x() / clip.w() + 1.0) * 0.5 * width,
                  (1.0 - clip.y() / clip.w()) * 0.5 * height);
        return px.allFinite();
    }
    // The eye ray through a pixel: from the near plane towards the far plane.
    void ray(const Vec2& px, Vec3& origin, Vec3& direction) const {
        const double x = 2.0 * px.x() / width - 1.0, y = 1.0 - 2.0 * px.y() / height;
        const Eigen::Vector4d a = inverse * Eigen::Vector4d(x, y, -1.0, 1.0);
        const Eigen::Vector4d b = inverse * Eigen::Vector4d(x, y, 1.0, 1.0);
        origin = a.head<3>() / a.w();
        direction = (b.head<3>() / b.w() - origin).normalized();
    }
};

Camera makeCamera(const ScreenCamera& c) {
    for (double x : c.view)
        if (!std::isfinite(x)) fail("camera: the view matrix has a non-finite entry");
    for (double x : c.projection)
        if (!std::isfinite(x)) fail("camera: the projection matrix has a non-finite entry");
    if (!(c.viewport[0] > 0.0 && c.viewport[1] > 0.0 && std::isfinite(c.viewport[0]) &&
          std::isfinite(c.viewport[1])))
        fail("camera: the viewport must be a positive width and height, got " +
             formatNumber(c.viewport[0], 6) + " x " + formatNumber(c.viewport[1], 6));
    const Eigen::Matrix4d view = Eigen::Map<const Eigen::Matrix4d>(c.view.data());
    const Eigen::Matrix4d projection = Eigen::Map<const Eigen::Matrix4d>(c.projection.data());
    auto invertible = [](const Eigen::Matrix4d& a) {
        Eigen::FullPivLU<Eigen::Matrix4d> lu(a);
        lu.setThreshold(1e-12);
        return a.cwiseAbs().maxCoeff() > 0.0 && lu.isInvertible();
    };
    if (!invertible(view)) fail("camera: the view matrix is singular");
    if (!invertible(projection)) fail("camera: the projection matrix is singular");
    Camera camera;
    camera.viewProjection = projection * view;
    if (!invertible(camera.viewProjection)) fail("camera: projection x view is singular");
    camera.inverse = camera.viewProjection.inverse();
    camera.width = c.viewport[0];
    camera.height = c.viewport[1];
    return camera;
}

// --- the profile --------------------------------------------------------------------------------

// The profile plane and the profile in it: x along P1'P2', y away from the surface on the side
// the extrusion goes (so y > 0 inside the profile).
struct Profile {
    Vec3 origin;          // P1'
    Vec3 e1, up, normal;  // in-plane axes (up: the extrusion side) and the plane's normal n_p
    double baseLength = 0.0;
    std::vector<Vec2> xy;               // resampled, from (0,0) to (baseLength,0)
    std::vector<char> corner;           // per point: a sharp corner of the profile
    std::size_t first = 0, second = 0;  // ring indices of P1', P2'
    bool drawnByHand = false;           // conditioned (smoothed) rather than scripted

    Vec3 at(const Vec2& p) const { return origin + p.x() * e1 + p.y() * up; }
    Vec2 of(const Vec3& p) const { return Vec2((p - origin).dot(e1), (p - origin).dot(up)); }
};

bool segmentsTouch(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
    const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
    if (o1 == 0 && o2 == 0) {
        // Collinear: overlapping projections on the longer axis.
        const int k = std::abs(b.x() - a.x()) + std::abs(d.x() - c.x()) >=
                              std::abs(b.y() - a.y()) + std::abs(d.y() - c.y())
                          ? 0
                          : 1;
        const double lo1 = std::min(a[k], b[k]), hi1 = std::max(a[k], b[k]);
        const double lo2 = std::min(c[k], d[k]), hi2 = std::max(c[k], d[k]);
        return lo1 <= hi2 && lo2 <= hi1;
    }
    return o1 * o2 <= 0 && o3 * o4 <= 0;
}

// Proper crossing by more than `eps` on both sides (resampled points on one straight piece of
// the profile are collinear only up to rounding, and must not count as crossings).
bool segmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, double eps) {
    auto side = [eps](const Vec2& p, const Vec2& q, const Vec2& x) {
        const Vec2 u = q - p;
        const double length = u.norm();
        if (!(length > 0.0)) return 0;
        const double distance = (u.x() * (x - p).y() - u.y() * (x - p).x()) / length;
        return distance > eps ? 1 : distance < -eps ? -1 : 0;
    };
    return side(a, b, c) * side(a, b, d) < 0 && side(c, d, a) * side(c, d, b) < 0;
}

// Resamples a polyline to pieces of about `target`, keeping its sharp corners: those of
// `givenCorners` (flags per point) when it is not empty (a conditioned hand stroke, whose
// corners were found before smoothing), else those found here.
void resample(const std::vector<Vec2>& p, double target, const std::vector<char>& givenCorners,
              std::vector<Vec2>& out, std::vector<char>& corner) {
    std::vector<double> s(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
    const double length = s.back();
    auto pointAt = [&](double t) {
        t = std::clamp(t, 0.0, length);
        const auto it = std::upper_bound(s.begin(), s.end(), t);
        const std::size_t i = std::min<std::size_t>(
            std::size_t(std::max<long>(long(it - s.begin()) - 1, 0)), p.size() - 2);
        const double span = s[i + 1] - s[i];
        const double w = span > 0.0 ? (t - s[i]) / span : 0.0;
        return Vec2((1.0 - w) * p[i] + w * p[i + 1]);
    };
    // Turning angle over half a target length on either side, so that a jittery hand-drawn
    // stroke does not read as a chain of corners.
    const double reach = 0.5 * target;
    std::vector<double> turn(p.size(), 0.0);
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        const Vec2 in = p[i] - pointAt(s[i] - reach), outDir = pointAt(s[i] + reach) - p[i];
        if (in.norm() > 0.0 && outDir.norm() > 0.0)
            turn[i] = std::acos(std::clamp(in.normalized().dot(outDir.normalized()), -1.0, 1.0)) *
                      180.0 / std::numbers::pi;
    }
    std::vector<std::size_t> breaks{0};
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        if (!givenCorners.empty()) {
            if (givenCorners[i]) breaks.push_back(i);
            continue;
        }
        if (turn[i] < kCornerAngleDeg) continue;
        if (s[i] < 0.25 * target || length - s[i] < 0.25 * target) continue;
        bool isMax = true;  // the sharpest point within `reach`
        for (std::size_t j = 1; j + 1 < p.size() && isMax; ++j)
            if (j != i && std::abs(s[j] - s[i]) < reach &&
                (turn[j] > turn[i] || (turn[j] == turn[i] && j < i)))
                isMax = false;
        if (isMax) breaks.push_back(i);
    }
    breaks.push_back(p.size() - 1);
    out.assign(1, p.front());
    corner.assign(1, 0);
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
        const double s0 = s[breaks[k]], s1 = s[breaks[k + 1]];
        const int pieces = std::max(1, int(std::lround((s1 - s0) / target)));
        for (int j = 1; j <= pieces; ++j) {
            out.push_back(j == pieces ? p[breaks[k + 1]] : pointAt(s0 + (s1 - s0) * j / pieces));
            corner.push_back(j == pieces && k + 2 < breaks.size() ? 1 : 0);
        }
    }
}

// The profile input checked; the camera of a screen stroke (nullopt for points in 3D).
std::optional<Camera> profileCamera(const ExtrudeProfile& input) {
    if (!input.points.empty()) {
        if (input.points.size() < 2)
            fail("profile: needs at least 2 points, got " + std::to_string(input.points.size()));
        for (std::size_t i = 0; i < input.points.size(); ++i)
            if (!input.points[i].allFinite())
                fail("profile: point " + std::to_string(i) + " is not finite");
        return std::nullopt;
    }
    if (!input.camera) fail("profile: a screen stroke needs its camera");
    if (input.stroke.size() < 2)
        fail("profile: the stroke needs at least 2 points, got " +
             std::to_string(input.stroke.size()));
    for (std::size_t i = 0; i < input.stroke.size(); ++i)
        if (!input.stroke[i].allFinite())
            fail("profile: stroke point " + std::to_string(i) + " is not finite");
    return makeCamera(*input.camera);
}

// P1', P2' (profile.first, profile.second): the ring points nearest to the profile's ends, on
// the screen for a stroke.
void findProfileEnds(const std::vector<Vec3>& ringPoints, const ExtrudeProfile& input,
                     const std::optional<Camera>& camera, Profile& profile) {
    std::array<double, 2> best{std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::infinity()};
    for (std::size_t i = 0; i < ringPoints.size(); ++i) {
        double d0 = 0.0, d1 = 0.0;
        if (camera) {
            Vec2 px;
            if (!camera->pixel(ringPoints[i], px)) continue;
            d0 = (px - input.stroke.front()).norm(), d1 = (px - input.stroke.back()).norm();
        } else {
            d0 = (ringPoints[i] - input.points.front()).norm(),
            d1 = (ringPoints[i] - input.points.back()).norm();
        }
        if (d0 < best[0]) best[0] = d0, profile.first = i;
        if (d1 < best[1]) best[1] = d1, profile.second = i;
    }
    if (camera && !std::isfinite(best[0])) fail("camera: the base ring is behind the camera");
}

// The profile's points in 3D on its plane (through P1', normal planeNormal): a stroke's pixels
// unprojected onto it (planeNormal is turned to face the camera first), or the 3D points
// projected onto it.
std::vector<Vec3> profileOnPlane(const ExtrudeProfile& input, const std::optional<Camera>& camera,
                                 const Vec3& p1, Vec3& planeNormal) {
    std::vector<Vec3> points;
    if (!camera) {
        for (const Vec3& q : input.points)
            points.push_back(q - (q - p1).dot(planeNormal) * planeNormal);
        return points;
    }
    Vec3 origin, d;
    camera->ray(input.stroke[input.stroke.size() / 2], origin, d);
    if (planeNormal.dot(d) > 0.0) planeNormal = -planeNormal;
    for (std::size_t i = 0; i < input.stroke.size(); ++i) {
        camera->ray(input.stroke[i], origin, d);
        const double facing = d.dot(planeNormal);
        if (!(std::abs(facing) > 0.02))
            fail("profile: the projection plane is seen edge-on at stroke point " +
                 std::to_string(i) +
                 " (the view looks along it); rotate the view so that the ring is seen from the "
                 "side");
        const double t = (p1 - origin).dot(planeNormal) / facing;
        if (!(t >= 0.0) || !std::isfinite(t))
            fail("profile: stroke point " + std::to_string(i) + " projects behind the camera");
        points.push_back(origin + t * d);
    }
    return points;
}

// A piece of the profile between corners within this of the base's direction is a level (a flat
// top or step) and is made exactly parallel to the base.
constexpr double kLevelAngleDeg = 6.0;

// The pieces of a silhouette that are meant to be level made level. A hand never draws a flat
// top exactly parallel to the base: its corners come out a few pixels apart in height, and the
// sweep, whose chords join points of equal walk on either side, then places rings tilted from
// one corner to the other; where the feature ring at the corners is tilted the flat top is cut
// into crescent-shaped regions. The rule: a piece between two corners (not touching the
// profile's ends) whose chord is within kLevelAngleDeg of the base's direction is set to its
// mean height (weighted by arc length), and the displacement of each of its two corners is
// spread linearly along the neighbouring piece, down to nothing at that piece's other end, so
// the sides stay smooth. A piece already level to `tolerance` is left as it is, so scripted
// profiles are unchanged.
void levelFlatPieces(std::vector<Vec2>& xy, const std::vector<char>& corner, double tolerance) {
    std::vector<std::size_t> breaks{0};
    for (std::size_t i = 1; i + 1 < xy.size(); ++i)
        if (corner[i]) breaks.push_back(i);
    breaks.push_back(xy.size() - 1);
    const double tanLimit = std::tan(kLevelAngleDeg * std::numbers::pi / 180.0);
    for (std::size_t k = 1; k + 2 < breaks.size(); ++k) {
        const std::size_t i0 = breaks[k], i1 = breaks[k + 1];
        const Vec2 chord = xy[i1] - xy[i0];
        if (!(std::abs(chord.y()) <= tanLimit * std::abs(chord.x()))) continue;
        double lo = xy[i0].y(), hi = lo, weighted = 0.0, length = 0.0;
        for (std::size_t i = i0; i < i1; ++i) {
            const double l = (xy[i + 1] - xy[i]).norm();
            weighted += 0.5 * l * (xy[i].y() + xy[i + 1].y());
            length += l;
            lo = std::min(lo, xy[i + 1].y()), hi = std::max(hi, xy[i + 1].y());
        }
        if (!(hi - lo > tolerance) || !(length > 0.0)) continue;
        const double level = weighted / length;
        const double shift0 = level - xy[i0].y(), shift1 = level - xy[i1].y();
        // Spread a corner's shift along the piece [from, to], full at `at`.
        auto spread = [&](std::size_t from, std::size_t to, std::size_t at, double shift) {
            double total = 0.0;
            for (std::size_t i = from; i < to; ++i) total += (xy[i + 1] - xy[i]).norm();
            if (!(total > 0.0)) return;
            double walked = 0.0;
            std::vector<double> w(to - from + 1, 0.0);
            for (std::size_t i = from; i <= to; ++i) {
                if (i > from) walked += (xy[i] - xy[i - 1]).norm();
                w[i - from] = at == to ? walked / total : 1.0 - walked / total;
            }
            for (std::size_t i = from; i <= to; ++i)
                if (i != at) xy[i].y() += shift * w[i - from];
        };
        spread(breaks[k - 1], i0, i0, shift0);
        spread(i1, breaks[k + 2], i1, shift1);
        for (std::size_t i = i0; i <= i1; ++i) xy[i].y() = level;
    }
}

// A hand's silhouette made usable (geometry/stroke: split at its corners, resampled and
// smoothed between them), its flat pieces levelled (levelFlatPieces), and the jitter where it
// comes down onto the base trimmed: interior points within a target length of an end that dip
// to the base or below it are dropped. A scripted profile (straight pieces of one segment) comes
// out as it went in.
std::vector<Vec2> conditionProfile(const std::vector<Vec2>& raw, double target, double tolerance,
                                   std::vector<char>& corners) {
    std::vector<char> corner;
    bool smoothed = false;
    std::vector<Vec2> xy = conditionOpenStroke(raw, target, kCornerAngleDeg, corner, &smoothed);
    levelFlatPieces(xy, corner, tolerance);
    if (!smoothed) {
        corners.clear();  // a scripted profile: its corners are found as they always were
        return xy;
    }
    const double length = [&] {
        double l = 0.0;
        for (std::size_t i = 0; i + 1 < xy.size(); ++i) l += (xy[i + 1] - xy[i]).norm();
        return l;
    }();
    // The foot: within a target length of an end, points that have risen less than a quarter
    // of their distance from it are the jitter of a hand coming down onto the ring (kept, they
    // make a ring copy just above B, a band of slivers).
    std::vector<Vec2> out{xy.front()};
    corners.assign(1, 0);
    double s = 0.0;
    for (std::size_t i = 1; i + 1 < xy.size(); ++i) {
        s += (xy[i] - xy[i - 1]).norm();
        const bool nearStart = s < target, nearEnd = length - s < target;
        const double rise = xy[i].y();
        if (!corner[i] && ((nearStart && !(rise > 0.25 * (xy[i] - xy.front()).norm())) ||
                           (nearEnd && !(rise > 0.25 * (xy[i] - xy.back()).norm()))))
            continue;
        out.push_back(xy[i]);
        corners.push_back(corner[i]);
    }
    out.push_back(xy.back());
    corners.push_back(0);
    return out;
}

// The profile in its plane's (x, up) coordinates, mirrored to the extrusion's side if drawn on
// the other, its ends put on P1' and P2'; refused if an end is far from the ring or it folds
// back (a point not above the surface, or the polygon it closes with the base not simple).
std::vector<Vec2> profileInPlane(const Profile& profile, const std::vector<Vec3>& points,
                                 const Vec3& p1, const Vec3& p2, double target, double tolerance,
                                 std::vector<char>& corners) {
    std::vector<Vec2> xy;
    for (const Vec3& q : points) {
        const Vec2 p = profile.of(q);
        if (xy.empty() || (p - xy.back()).norm() > tolerance) xy.push_back(p);
    }
    if (xy.size() < 3)
        fail("profile: needs at least one point off the base ring; draw the silhouette from one side of the ring, "
             "up and over, to the other");
    // Drawn on the wrong side of the surface: mirror it through the ring's plane.
    double meanHeight = 0.0;
    for (const Vec2& p : xy) meanHeight += p.y();
    if (meanHeight < 0.0)
        for (Vec2& p : xy) p.y() = -p.y();
    // Ends on the ring, at P1' and P2'.
    const double reach = std::max(0.2 * profile.baseLength, 1.5 * target);
    const Vec2 end0(0.0, 0.0), end1(profile.baseLength, 0.0);
    const double d0 = (xy.front() - end0).norm(), d1 = (xy.back() - end1).norm();
    if (d0 > reach)
        fail("profile starts at " + formatPoint(profile.at(xy.front()), 6) + ", " +
             formatNumber(d0, 6) + " from the base ring (nearest ring point " + formatPoint(p1, 6) +
             "; at most " + formatNumber(reach, 6) + "): start and end the profile on the ring");
    if (d1 > reach)
        fail("profile ends at " + formatPoint(profile.at(xy.back()), 6) + ", " +
             formatNumber(d1, 6) + " from the base ring (nearest ring point " + formatPoint(p2, 6) +
             "; at most " + formatNumber(reach, 6) + "): start and end the profile on the ring");
    // The ends put on P1' and P2'. A hand's stroke ends some pixels from the ring vertex it
    // meant: the move is spread over the first and last two target lengths, fading, so the sides
    // keep their direction (moving the end alone leans the first segment, and the sweep's first
    // ring with it). A scripted profile that ends on the ring is left as it is.
    auto moveEnd = [&](bool atStart, const Vec2& to) {
        const Vec2 shift = to - (atStart ? xy.front() : xy.back());
        const double fade = shift.norm() > tolerance ? 2.0 * target : 0.0;
        const std::size_t n = xy.size();
        double walked = 0.0;
        Vec2 previous = atStart ? xy.front() : xy.back();  // as it was drawn
        for (std::size_t k = 1; k + 1 < n && fade > 0.0; ++k) {
            const std::size_t i = atStart ? k : n - 1 - k;
            walked += (xy[i] - previous).norm();
            if (!(walked < fade)) break;
            previous = xy[i];
            xy[i] += (1.0 - walked / fade) * shift;
        }
        (atStart ? xy.front() : xy.back()) = to;
    };
    moveEnd(true, end0);
    moveEnd(false, end1);
    xy = conditionProfile(xy, target, tolerance, corners);
    for (std::size_t i = 1; i + 1 < xy.size(); ++i)
        if (!(xy[i].y() > 1e-3 * target))
            fail("profile folds back: at " + formatPoint(profile.at(xy[i]), 6) +
                 " it is not on the extrusion's side of the surface; draw the silhouette above the surface "
                 "all the way between its ends");
    // The profile closed by the base segment must be a simple polygon.
    const std::size_t n = xy.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 &a = xy[i], &b = xy[(i + 1) % n];
        for (std::size_t j = i + 2; j < n; ++j) {
            if ((j + 1) % n == i) continue;  // adjacent through the closing segment
            if (segmentsTouch(a, b, xy[j], xy[(j + 1) % n]))
                fail("profile folds back: it crosses itself near " +
                     formatPoint(profile.at(0.5 * (a + b)), 6) + "; draw the silhouette without loops");
        }
    }
    return xy;
}

Profile makeProfile(const ShellMesh& m, const std::vector<VH>& ring, const Vec3& ringNormal,
                    const ExtrudeProfile& input, ExtrudeDirection direction, double target,
                    double tolerance) {
    std::vector<Vec3> ringPoints;
    for (VH v : ring) ringPoints.push_back(m.position(v));
    Profile profile;
    const std::optional<Camera> camera = profileCamera(input);
    findProfileEnds(ringPoints, input, camera, profile);
    const Vec3 p1 = ringPoints[profile.first], p2 = ringPoints[profile.second];
    double ringSize = 0.0;
    for (const Vec3& p : ringPoints) ringSize = std::max(ringSize, (p - p1).norm());
    profile.origin = p1;
    profile.baseLength = (p2 - p1).norm();
    if (profile.first == profile.second || profile.baseLength < 0.25 * ringSize)
        fail("profile: its ends meet the base ring at " + formatPoint(p1, 6) + " and " +
             formatPoint(p2, 6) + ", " + formatNumber(profile.baseLength, 6) +
             " apart while the ring is " + formatNumber(ringSize, 6) +
             " across; start and end the profile on opposite sides of the ring");
    profile.e1 = (p2 - p1) / profile.baseLength;
    // The plane through P1' and P2' parallel to n; its normal faces the camera.
    Vec3 planeNormal = profile.e1.cross(ringNormal);
    if (!(planeNormal.norm() > 1e-6))
        fail("profile: its ends and the ring's normal are in one line; no profile plane; start and end the "
             "silhouette on opposite sides of the ring");
    planeNormal.normalize();
    const double side = direction == ExtrudeDirection::Out ? 1.0 : -1.0;
    profile.up = side * (ringNormal - ringNormal.dot(profile.e1) * profile.e1).normalized();
    const std::vector<Vec3> points = profileOnPlane(input, camera, p1, planeNormal);
    profile.normal = planeNormal;
    std::vector<char> corners;
    const std::vector<Vec2> xy = profileInPlane(profile, points, p1, p2, target, tolerance, corners);
    profile.drawnByHand = !corners.empty();
    resample(xy, target, corners, profile.xy,
             profile.corner);
    return profile;
}

// --- the sweep
// ------------------------------------------------------------------------------------

// A chord of the profile, between its left and right walkers.
struct Chord {
    std::size_t left, right;
};

// Walks two points from the profile's ends towards each other, at each step advancing the
// left, the right or both, whichever makes the chord closest to perpendicular to the profile at
// both of its ends. Returns the chords after the base one; the last has left == right or
// left + 1 == right (the walkers met).
std::vector<Chord> sweepChords(const Profile& profile) {
    const auto& q = profile.xy;
    const std::size_t m = q.size() - 1;
    // Each walker's direction is that of the piece it has just walked (at a corner, the side it
    // came up, not the bisector: otherwise a walker reaching a corner first would look better
    // than both reaching theirs together).
    std::vector<Vec2> leftTangent(q.size()), rightTangent(q.size());
    for (std::size_t i = 0; i <= m; ++i) {
        leftTangent[i] = (i == 0 ? q[1] - q[0] : q[i] - q[i - 1]).normalized();
        rightTangent[i] = (i == m ? q[m] - q[m - 1] : q[i + 1] - q[i]).normalized();
    }
    auto deviation = [&](std::size_t l, std::size_t r) {
        const Vec2 c = q[r] - q[l];
        if (l >= r || !(c.norm() > 0.0)) return 0.0;  // the walkers meet: always best
        const Vec2 u = c.normalized();
        return std::max(std::abs(u.dot(leftTangent[l])), std::abs(u.dot(rightTangent[r])));
    };
    const double eps = 1e-9 * profile.baseLength;
    const double hysteresis = profile.drawnByHand ? kHandSweepHysteresis : kSweepHysteresis;
    std::vector<Chord> chords;
    std::size_t l = 0, r = m;
    for (std::size_t step = 0; r > l + 1 && step <= m; ++step) {
        const std::array<Chord, 3> candidates{Chord{l + 1, r - 1}, Chord{l + 1, r},
                                              Chord{l, r - 1}};
        Chord best = candidates[0];
        const double bothDeviation = deviation(best.left, best.right);
        double bestDeviation = bothDeviation;
        // Advancing one walker alone must be better than advancing both by a margin: a hand's
        // sides are a few pixels off parallel, and without the margin the first ring already
        // leans from one side's first point down to the other side's foot (pinched there, a
        // band of slivers along B). Scripted profiles tie or differ by far more.
        // The first chord always advances both: a ring pinched on B itself would run along B
        // from the pinch, a strip of slivers between the wall and the deck.
        for (std::size_t k = 1; k < 3 && step > 0; ++k) {
            const double d = deviation(candidates[k].left, candidates[k].right);
            if (d < bothDeviation - hysteresis && d < bestDeviation - 1e-9)
                best = candidates[k], bestDeviation = d;  // ties: advance both
        }
        // Rings must not cut through each other or through the profile: the new chord may not
        // cross the previous one nor a profile segment between its ends.
        const Vec2 a = q[best.left], b = q[best.right];
        const auto where = [&] { return formatPoint(profile.at(0.5 * (a + b)), 6); };
        if (best.left < best.right) {
            if (segmentsCross(a, b, q[l], q[r], eps))
                fail("profile folds back: its rings would cross near " + where() +
                     "; draw the silhouette so its width changes steadily (no overhang)");
            for (std::size_t j = best.left + 1; j + 1 < best.right; ++j)
                if (segmentsCross(a, b, q[j], q[j + 1], eps))
                    fail("profile folds back: a ring would cut through it near " + where() +
                         "; draw the silhouette so its width changes steadily (no overhang)");
            // Backwards: the chord must move on into the part of the profile still ahead.
            const Vec2 forward = Vec2(-(q[r] - q[l]).y(), (q[r] - q[l]).x());
            if ((0.5 * (a + b) - 0.5 * (q[l] + q[r])).dot(forward) < -1e-9 * profile.baseLength)
                fail("profile folds back: its rings would go backwards near " + where() +
                     "; draw the silhouette so its width changes steadily (no overhang)");
        }
        chords.push_back(best);
        l = best.left;
        r = best.right;
    }
    return chords;
}

// A ring of the extrusion: vertices, each one's arc-length fraction along B (increasing, from
// the first vertex's), and which vertices are the images of P1' and P2'.
struct Ring {
    std::vector<VH> vertices;
    std::vector<double> fraction;
    std::size_t first = 0, second = 0;
};

// Sews ring `lower` (whose edges lower[i] -> lower[i+1] are the boundary halfedges to fill)
// to ring `upper` with a strip, merging by arc-length fraction. Where the two rings share a
// vertex (the sweep turned about a walker that stayed) the strip is pinched there and the
// triangles that would be degenerate are left out.
void sewStrip(ShellMesh& shell, const Ring& lower, const Ring& upper, std::vector<FH>& added) {
    TriMesh& mesh = shell.mesh();
    const std::size_t na = lower.vertices.size(), nc = upper.vertices.size();
    auto fractionAt = [](const Ring& ring, std::size_t i) {
        return i >= ring.fraction.size() ? ring.fraction.front() + 1.0 : ring.fraction[i];
    };
    std::size_t i = 0, j = 0;
    while (i < na || j < nc) {
        bool advanceLower;
        if (i == na)
            advanceLower = false;
        else if (j == nc)
            advanceLower = true;
        else {
            const double fa = fractionAt(lower, i + 1), fc = fractionAt(upper, j + 1);
            if (std::abs(fa - fc) > 1e-9) {
                advanceLower = fa < fc;
            } else {  // shorter diagonal
                const Vec3 a0 = shell.position(lower.vertices[i]),
                           a1 = shell.position(lower.vertices[(i + 1) % na]);
                const Vec3 c0 = shell.position(upper.vertices[j]),
                           c1 = shell.position(upper.vertices[(j + 1) % nc]);
                advanceLower = (a1 - c0).squaredNorm() <= (c1 - a0).squaredNorm();
            }
        }
        std::array<VH, 3> t;
        if (advanceLower) {
            t = {lower.vertices[i], lower.vertices[(i + 1) % na], upper.vertices[j % nc]};
            ++i;
        } else {
            t = {lower.vertices[i % na], upper.vertices[(j + 1) % nc], upper.vertices[j % nc]};
            ++j;
        }
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
        const FH f = mesh.add_face(t[0], t[1], t[2]);
        if (!f.is_valid())
            fail("sewing the rings failed (non-manifold strip near " +
                 formatPoint(shell.position(t[0]), 6) + "); draw the ring clear of earlier curves, or use more "
                 "segments on the surface");
        added.push_back(f);
    }
}

VH addOffSurfaceVertex(ShellMesh& shell, const Vec3& p) {
    const VH v = shell.mesh().add_vertex(toOm(p));
    shell.setUv(v, Vec2::Constant(std::numeric_limits<double>::quiet_NaN()));
    return v;
}

// B's shape, taken from the drawn loop itself (the imprint may have put ring vertices on nearby
// mesh vertices, and copies of those would be off the drawn size): its points in the frame
// (P1', P1'P2', n_p, n_p x P1'P2') in units of |P1'P2'|, and their arc-length fractions.
class LoopShape {
public:
    LoopShape(std::vector<Vec3> loop, bool reversed, const Profile& profile)
        : m_shape(std::move(loop)) {
        if (reversed) std::reverse(m_shape.begin(), m_shape.end());
        const std::size_t nb = m_shape.size();
        const Vec3 g1 = profile.normal.cross(profile.e1);
        m_local.resize(nb);
        m_fraction.assign(nb + 1, 0.0);
        for (std::size_t i = 0; i < nb; ++i) {
            const Vec3 rel = m_shape[i] - profile.origin;
            m_local[i] = Vec3(rel.dot(profile.e1), rel.dot(profile.normal), rel.dot(g1)) /
                         profile.baseLength;
            if (i > 0) m_fraction[i] = m_fraction[i - 1] + (m_shape[i] - m_shape[i - 1]).norm();
        }
        m_perimeter = m_fraction[nb - 1] + (m_shape[0] - m_shape[nb - 1]).norm();
        for (double& f : m_fraction) f /= m_perimeter;
        m_fraction[nb] = 1.0;
    }
    double perimeter() const { return m_perimeter; }
    // The fraction of the loop's point nearest to p.
    double fractionOf(const Vec3& p) const {
        const std::size_t nb = m_shape.size();
        double best = std::numeric_limits<double>::infinity(), t = 0.0;
        for (std::size_t i = 0; i < nb; ++i) {
            const Vec3 a = m_shape[i], d = m_shape[(i + 1) % nb] - a;
            const double w = d.squaredNorm() > 0.0
                                 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0)
                                 : 0.0;
            const double distance = (a + w * d - p).squaredNorm();
            if (distance < best)
                best = distance, t = m_fraction[i] + w * (m_fraction[i + 1] - m_fraction[i]);
        }
        return t >= 1.0 ? t - 1.0 : t;
    }
    // The loop's point at fraction t, in the frame.
    Vec3 localAt(double t) const {
        const std::size_t nb = m_shape.size();
        const auto it = std::upper_bound(m_fraction.begin(), m_fraction.end(), t);
        const std::size_t i =
            std::min(std::size_t(std::max<long>(long(it - m_fraction.begin()) - 1, 0)), nb - 1);
        const double span = m_fraction[i + 1] - m_fraction[i];
        const double w = span > 0.0 ? (t - m_fraction[i]) / span : 0.0;
        return Vec3((1.0 - w) * m_local[i] + w * m_local[(i + 1) % nb]);
    }

private:
    std::vector<Vec3> m_shape, m_local;
    std::vector<double> m_fraction;  // per loop point, and 1 after the last
    double m_perimeter = 0.0;
};

// `count` ring fractions with those of P1' (fa) and P2' (fb) among them, spread over the two
// arcs between them in proportion, sorted; the indices of P1' and P2' in `first`, `second`. So
// every ring has vertices at its two walkers and a ring turned about a walker that stayed can
// share that vertex.
std::vector<double> ringFractions(double fa, double fb, int count, std::size_t& first,
                                  std::size_t& second) {
    const double arcAB = fb > fa ? fb - fa : fb + 1.0 - fa;
    const int n1 = std::clamp(int(std::lround(count * arcAB)), 1, std::max(1, count - 1));
    const int n2 = std::max(1, count - n1);
    std::vector<std::pair<double, int>> f;  // fraction, role (1: P1', 2: P2')
    for (int j = 0; j < n1; ++j)
        f.emplace_back(std::fmod(fa + arcAB * j / n1, 1.0), j == 0 ? 1 : 0);
    for (int j = 0; j < n2; ++j)
        f.emplace_back(std::fmod(fb + (1.0 - arcAB) * j / n2, 1.0), j == 0 ? 2 : 0);
    std::sort(f.begin(), f.end());
    std::vector<double> out;
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i].second == 1) first = i;
        if (f[i].second == 2) second = i;
        out.push_back(f[i].first);
    }
    return out;
}

// Ring 0: B itself, started at its vertex of lowest fraction.
Ring baseRingOf(const std::vector<VH>& ring, const std::vector<double>& ringFraction,
                const Profile& profile) {
    Ring r;
    const std::size_t start = std::size_t(
        std::min_element(ringFraction.begin(), ringFraction.end()) - ringFraction.begin());
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
        r.vertices.push_back(ring[(start + i) % n]);
        r.fraction.push_back(ringFraction[(start + i) % n]);
    }
    r.first = (profile.first + n - start) % n;
    r.second = (profile.second + n - start) % n;
    return r;
}

// The ring of chord c: the loop scaled to the chord's length in the chord's frame, about one
// target length between vertices; a walker that stayed (c.left or c.right as in the previous
// chord) keeps the previous ring's vertex there.
Ring chordRing(ShellMesh& mesh, const Profile& profile, const LoopShape& shape,
               const Ring& previous, Chord c, Chord previousChord, double fa, double fb,
               double target) {
    const Vec3 pl = profile.at(profile.xy[c.left]), pr = profile.at(profile.xy[c.right]);
    const double length = (pr - pl).norm();
    const Vec3 f1 = (pr - pl) / length, f3 = profile.normal.cross(f1);
    const int count =
        std::max(3, int(std::lround(shape.perimeter() * length / profile.baseLength / target)));
    Ring next;
    next.fraction = ringFractions(fa, fb, count, next.first, next.second);
    for (std::size_t j = 0; j < next.fraction.size(); ++j) {
        if (j == next.first && c.left == previousChord.left) {
            next.vertices.push_back(previous.vertices[previous.first]);
        } else if (j == next.second && c.right == previousChord.right) {
            next.vertices.push_back(previous.vertices[previous.second]);
        } else {
            const Vec3 b = shape.localAt(next.fraction[j]);
            next.vertices.push_back(addOffSurfaceVertex(
                mesh, pl + length * (b.x() * f1 + b.y() * profile.normal + b.z() * f3)));
        }
    }
    return next;
}

// The top: the last ring shrunk to a point (a walker's vertex if they met on one), fanned.
void closeTop(ShellMesh& mesh, const Profile& profile, const Ring& last, Chord endChord,
              Chord previousChord, std::vector<FH>& added) {
    VH apex;
    if (endChord.left == endChord.right && endChord.left == previousChord.left &&
        previousChord.left != previousChord.right)
        apex = last.vertices[last.first];
    else if (endChord.left == endChord.right && endChord.right == previousChord.right &&
             previousChord.left != previousChord.right)
        apex = last.vertices[last.second];
    else
        apex = addOffSurfaceVertex(
            mesh, profile.at(0.5 * (profile.xy[endChord.left] + profile.xy[endChord.right])));
    const Vec3 apexPoint = mesh.position(apex);
    const std::size_t nl = last.vertices.size();
    for (std::size_t j = 0; j < nl; ++j) {
        const VH a = last.vertices[j], b = last.vertices[(j + 1) % nl];
        if (a == apex || b == apex) continue;
        const FH f = mesh.mesh().add_face(a, b, apex);
        if (!f.is_valid())
            fail("closing the top failed near " + formatPoint(apexPoint, 6) +
                 "; end the silhouette with a flat or rounded top, not a spike");
        added.push_back(f);
    }
}

// --- the stages of extrude()
// ----------------------------------------------------------------------

// What extrude() checks and derives before it edits anything.
struct ExtrudeSetup {
    double tolerance = 0.0;
    std::vector<Vec3> basePoints;    // the base stroke as a loop (no repeated closing point)
    double maxDistance = 0.0;        // how far the imprint may look for the mesh
    double target = 0.0;             // the new faces' edge length
    std::size_t liveFaces = 0;       // before the edit
    std::size_t verticesBefore = 0;  // the vertex array's size before the edit
};

ExtrudeSetup checkInputs(const ShellMesh& mesh, const std::vector<Vec3>& base,
                         const ExtrudeProfile& profile, const ExtrudeOptions& options) {
    ExtrudeSetup s;
    s.tolerance = options.tolerance > 0.0 ? options.tolerance : 1e-9;
    if (!(options.targetLength >= 0.0) || !std::isfinite(options.targetLength))
        fail("target edge length must be >= 0, got " + formatNumber(options.targetLength, 6));
    s.liveFaces = mesh.faceCount();
    s.verticesBefore = mesh.mesh().n_vertices();
    if (s.liveFaces == 0) fail("the mesh has no faces; extrude on a surface that has kept regions");
    if (!profile.points.empty() && !profile.stroke.empty())
        fail("profile: give either a screen stroke or 3D points, not both");
    for (std::size_t i = 0; i < base.size(); ++i)
        if (!base[i].allFinite()) fail("base point " + std::to_string(i) + " is not finite");
    // Measured at the stroke as drawn (before conditioning, which resamples to it).
    const double meshEdge = edgeLengthNear(mesh, base);
    // Stroke off the surface: every base point within half an edge of the mesh, as drawn (so
    // the resampling below is bounded by the surface's size: a point far off would ask for
    // millions of ring nodes) and as conditioned (smoothing moves points).
    s.maxDistance = std::max(0.5 * meshEdge, 100.0 * s.tolerance);
    const auto checkOnSurface = [&](const std::vector<Vec3>& points) {
        for (const Vec3& p : points) {
            double distance = 0.0;
            mesh.nearestFace(p, &distance);
            if (distance > s.maxDistance)
                fail("base stroke is off the surface: its point " + formatPoint(p, 6) + " is " +
                     formatNumber(distance, 6) + " from the mesh (at most " + formatNumber(s.maxDistance, 6) +
                     ", half an edge); draw the base ring on the surface");
        }
    };
    checkOnSurface(base);
    s.basePoints = closedBase(base, meshEdge, s.tolerance);
    checkOnSurface(s.basePoints);
    s.target = options.targetLength > 0.0 ? options.targetLength : meshEdge;
    if (profile.points.empty()) {
        if (!profile.camera) fail("profile: give 3D points, or a screen stroke with its camera");
        makeCamera(*profile.camera);
    }
    return s;
}

// The base ring on the mesh: B as a cycle of mesh vertices with its inside on its left.
struct BaseRing {
    std::vector<VH> ring;
    Vec3 normal = Vec3::Zero();
    bool reversed = false;           // the ring runs against the base stroke
    std::vector<FH> inside;          // the faces it encloses
    std::vector<FH> imprintedFaces;  // the imprint's new faces (some may have been collapsed since)
};

// Stage 1: the imprint (its stars to `undo`), the chain as a ring, its short edges collapsed,
// its normal and inside.
BaseRing imprintBaseRing(ShellMesh& mesh, const Surface* surface, const ExtrudeSetup& setup,
                         MeshCheckpoint& undo) {
    ImprintOptions imprintOptions;
    imprintOptions.tolerance = setup.tolerance;
    imprintOptions.maxDistance = setup.maxDistance;
    imprintOptions.chainFlags = EdgeOnTrimming;
    ImprintResult imprinted;
    try {
        imprinted = imprintStroke(mesh, surface, setup.basePoints, true, imprintOptions, &undo);
    } catch (const ImprintError& e) {
        fail(std::string("base ring: ") + e.what());
    }
    if (!imprinted.closed)
        fail("base ring is open: the imprinted stroke does not close; draw the base as a closed loop, clear of the "
             "surface's edges");
    BaseRing base;
    base.ring = ringOfChain(mesh, imprinted.chain);
    mergeShortRingEdges(mesh, base.ring, 0.5 * setup.target, undo);
    base.normal = ringNormal(mesh, base.ring);
    base.inside = insideFaces(mesh, base.ring, base.reversed);
    base.imprintedFaces = std::move(imprinted.facesAdded);
    return base;
}

// The faces inside the ring deleted (without garbage collection), their inner vertices with
// them. Their corners' stars go to `undo`: every ring vertex is one, so this also covers the
// strips the sweep sews to the ring.
void removeInside(ShellMesh& mesh, const std::vector<FH>& inside, MeshCheckpoint& undo) {
    TriMesh& m = mesh.mesh();
    std::vector<VH> innerVertices;
    for (FH f : inside)
        for (VH v : m.fv_range(f)) innerVertices.push_back(v);
    undo.keepStars(innerVertices);
    for (FH f : inside) {
        mesh.faceIndex().remove(f.idx(), mesh.faceBox(f));
        m.delete_face(f, false);
    }
    for (VH v : innerVertices)
        if (!m.status(v).deleted() && m.is_isolated(v)) m.delete_vertex(v, false);
}

struct SweepResult {
    std::vector<FH> added;  // wall strips and top
    int rings = 0;          // ring copies placed
};

// Stage 2, after the inside is removed: a ring per chord sewn to the one below, from B up, then
// the top; the new faces put in the R-tree.
SweepResult sweepRings(ShellMesh& mesh, const Profile& profile, const std::vector<Chord>& chords,
                       const LoopShape& shape, const std::vector<VH>& ring, double tolerance,
                       double target) {
    std::vector<double> ringFraction(ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i)
        ringFraction[i] = shape.fractionOf(mesh.position(ring[i]));
    const double fa = ringFraction[profile.first], fb = ringFraction[profile.second];
    SweepResult out;
    Chord endChord{0, profile.xy.size() - 1}, previousChord = endChord;
    Ring previous = baseRingOf(ring, ringFraction, profile);
    for (const Chord c : chords) {
        endChord = c;
        const double length =
            (profile.at(profile.xy[c.right]) - profile.at(profile.xy[c.left])).norm();
        if (c.left == c.right || !(length > tolerance)) break;  // met at a point: the apex
        Ring next = chordRing(mesh, profile, shape, previous, c, previousChord, fa, fb, target);
        sewStrip(mesh, previous, next, out.added);
        if (profile.corner[c.left] && profile.corner[c.right]) {
            // A sharp corner of the profile all round: a feature the optimizer keeps.
            TriMesh& m = mesh.mesh();
            const std::size_t n = next.vertices.size();
            for (std::size_t j = 0; j < n; ++j) {
                const HH h = m.find_halfedge(next.vertices[j], next.vertices[(j + 1) % n]);
                if (h.is_valid())
                    mesh.setEdgeFlags(m.edge_handle(h),
                                      mesh.edgeFlags(m.edge_handle(h)) | EdgeOnTrimming);
            }
        }
        previous = std::move(next);
        previousChord = c;
        ++out.rings;
    }
    closeTop(mesh, profile, previous, endChord, previousChord, out.added);
    for (FH f : out.added) mesh.faceIndex().insert(f.idx(), mesh.faceBox(f));
    return out;
}

// The faces to optimize: the new ones, the deck faces around the ring and their neighbours
// (the imprint leaves short edges between ring vertices and mesh vertices just beside the ring,
// which only a zone reaching past those vertices can collapse).
std::vector<FH> optimizationZone(const ShellMesh& mesh, const std::vector<VH>& ring,
                                 const std::vector<FH>& imprinted, const std::vector<FH>& added) {
    const TriMesh& m = mesh.mesh();
    std::vector<char> inZone(m.n_faces(), 0);
    std::vector<FH> zone;
    auto addToZone = [&](FH f) {
        if (f.is_valid() && !m.status(f).deleted() && !inZone[std::size_t(f.idx())]) {
            inZone[std::size_t(f.idx())] = 1;
            zone.push_back(f);
        }
    };
    for (FH f : added) addToZone(f);
    std::vector<VH> around;
    for (VH v : ring)
        for (auto f : m.vf_range(v))
            for (VH w : m.fv_range(f)) around.push_back(w);
    for (FH f : imprinted)
        if (!m.status(f).deleted())
            for (VH w : m.fv_range(f)) around.push_back(w);
    for (VH v : around)
        if (!m.status(v).deleted())
            for (auto f : m.vf_range(v)) addToZone(f);
    return zone;
}

// Stage 3: the zone optimized (when asked) and the quality of its faces after. Every existing
// vertex the optimizer may move, collapse or connect to is a corner of a zone face, and the
// collapse test (is_collapse_ok) tags their neighbours: all their stars go to `undo` first.
QualityStats optimizeZone(ShellMesh& mesh, const Surface* surface, const std::vector<FH>& zone,
                          const ExtrudeSetup& setup, bool optimize, MeshCheckpoint& undo) {
    std::vector<FH> finalZone = zone;
    if (optimize) {
        // Only vertices that existed before the extrusion: the new ones are dropped on restore,
        // and every vertex with a face outside the zone (whose neighbours the collapse test may
        // tag outside it) is an old one.
        std::vector<VH> corners;
        for (FH f : zone)
            for (VH v : mesh.mesh().fv_range(f))
                if (std::size_t(v.idx()) < setup.verticesBefore) corners.push_back(v);
        std::sort(corners.begin(), corners.end());
        corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
        undo.keepStars(withNeighbours(mesh.mesh(), corners));
        OptimizeOptions optimizeOptions;
        optimizeOptions.targetLength = setup.target;
        optimizeOptions.tolerance = setup.tolerance;
        finalZone = optimizeMesh(mesh, surface, zone, optimizeOptions).zone;
    }
    std::vector<double> alphas;
    alphas.reserve(finalZone.size());
    for (FH f : finalZone)
        if (!mesh.mesh().status(f).deleted()) alphas.push_back(mesh.faceAlpha(f));
    return qualityStats(alphas);
}

// Stage 4 under a caller's checkpoint: the regions found again; the faces that existed before
// and change region go to `undo` (beyond the stars: findRegions numbers the whole mesh). Costs
// two more passes over the faces' regions than findRegions alone.
void findRegionsUndoably(ShellMesh& mesh, std::size_t facesBefore, MeshCheckpoint& undo) {
    const TriMesh& m = mesh.mesh();
    std::vector<int> before(facesBefore);
    for (std::size_t i = 0; i < facesBefore; ++i)
        before[i] = mesh.faceRegion(m.face_handle(unsigned(i)));
    mesh.findRegions();
    std::vector<std::pair<FH, int>> relabelled;
    for (std::size_t i = 0; i < facesBefore; ++i) {
        const FH f = m.face_handle(unsigned(i));
        if (mesh.faceRegion(f) != before[i]) relabelled.emplace_back(f, before[i]);
    }
    undo.keepRegions(relabelled);
}

}  // namespace

ExtrudeResult extrude(ShellMesh& mesh, const Surface* surface, const std::vector<Vec3>& base,
                      const ExtrudeProfile& profileInput, ExtrudeDirection direction,
                      const ExtrudeOptions& options, MeshCheckpoint* checkpoint) {
    const auto start = SteadyClock::now();
    const ExtrudeSetup setup = checkInputs(mesh, base, profileInput, options);
    ExtrudeResult result;
    result.targetLength = setup.target;
    const std::size_t facesBefore = mesh.mesh().n_faces();
    // Without the caller's checkpoint, one of its own: committed at the end, restored by its
    // destructor when an exception leaves.
    std::optional<MeshCheckpoint> own;
    MeshCheckpoint& undo = checkpoint ? *checkpoint : own.emplace(mesh);

    const auto imprintStart = SteadyClock::now();
    const BaseRing ring = imprintBaseRing(mesh, surface, setup, undo);
    result.imprintSeconds = secondsSince(imprintStart);

    const auto sweepStart = SteadyClock::now();
    const Profile profile = makeProfile(mesh, ring.ring, ring.normal, profileInput, direction,
                                        setup.target, setup.tolerance);
    const std::vector<Chord> chords = sweepChords(profile);
    for (const Vec2& p : profile.xy) result.profile.push_back(profile.at(p));
    const LoopShape shape(setup.basePoints, ring.reversed, profile);
    removeInside(mesh, ring.inside, undo);
    const SweepResult swept =
        sweepRings(mesh, profile, chords, shape, ring.ring, setup.tolerance, setup.target);
    result.rings = swept.rings;
    result.sweepSeconds = secondsSince(sweepStart);

    const auto optimizeStart = SteadyClock::now();
    const std::vector<FH> zone =
        optimizationZone(mesh, ring.ring, ring.imprintedFaces, swept.added);
    result.quality = optimizeZone(mesh, surface, zone, setup, options.optimize, undo);
    result.optimizeSeconds = secondsSince(optimizeStart);

    // Nothing after this can fail (short of memory). A caller's checkpoint, which may be
    // restored after the success, gets the faces findRegions relabels; the extrusion's own is
    // committed first and needs them not.
    if (own) {
        own->commit();
        mesh.findRegions();
    } else {
        findRegionsUndoably(mesh, facesBefore, undo);
    }
    // Faces are only added after facesBefore, and none deleted before the edit comes back.
    const TriMesh& m = mesh.mesh();
    for (std::size_t i = facesBefore; i < m.n_faces(); ++i)
        result.facesAdded += !m.status(m.face_handle(unsigned(i))).deleted();
    result.facesRemoved = int(setup.liveFaces) + result.facesAdded - int(mesh.faceCount());
    result.totalSeconds = secondsSince(start);
    return result;
}

}  // namespace shellforge
