#pragma once
// Random pairs of meshed surfaces of every kind, intersected as a user would (a model file read
// by the model reader, evaluated, then its intersect operation applied), and the outcome
// checked: either a success whose meshes hold the intersection's invariants, or a refusal for
// one of the documented reasons. Shared by the property test (test_intersect_property, a few
// hundred pairs) and its long run (bench_intersect_property, thousands). No GoogleTest here:
// the checks return what they found, so a failing pair is printed as its model file.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "model/document.h"
#include "model/model.h"

namespace shellforge::property {

inline constexpr std::array<const char*, 7> kKinds = {"plane", "cylinder", "cone", "sphere",
                                                      "torus", "coons", "nurbs"};
inline constexpr int kKindCount = int(kKinds.size());

// The unordered kind pairs (a <= b), 28 of them: pair index i of a run uses kindPairs()[i % 28].
inline std::vector<std::pair<int, int>> kindPairs() {
    std::vector<std::pair<int, int>> pairs;
    for (int a = 0; a < kKindCount; ++a)
        for (int b = a; b < kKindCount; ++b) pairs.emplace_back(a, b);
    return pairs;
}

struct PairCase {
    int kindA = 0, kindB = 0;
    std::uint64_t seed = 0;
    std::string json;  // the whole model: both surfaces and the intersect operation
    std::string label() const {
        return std::string(kKinds[std::size_t(kindA)]) + " x " + kKinds[std::size_t(kindB)] +
               " (seed " + std::to_string(seed) + ")";
    }
};

namespace detail {

using Rng = std::mt19937_64;

inline double uniform(Rng& rng, double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int uniformInt(Rng& rng, int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng);
}
inline Vec3 randomUnit(Rng& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (;;) {
        const Vec3 v(n(rng), n(rng), n(rng));
        if (v.norm() > 1e-3) return v.normalized();
    }
}
inline Vec3 randomIn(Rng& rng, double r) {
    return Vec3(uniform(rng, -r, r), uniform(rng, -r, r), uniform(rng, -r, r));
}
// An orthonormal frame (e1, e2, e3) with e3 random.
inline std::array<Vec3, 3> randomFrame(Rng& rng) {
    const Vec3 e3 = randomUnit(rng);
    const Vec3 t = std::abs(e3.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = t.cross(e3).normalized();
    return {e1, e3.cross(e1), e3};
}

inline std::string num(double x) {
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}
inline std::string vec(const Vec3& p) {
    return "[" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "]";
}
inline std::string segs(int a, int b) {
    return "[" + std::to_string(a) + ", " + std::to_string(b) + "]";
}
// Segment counts (nu, nv) with 2 nu nv faces between a few hundred and a few thousand, nu about
// `ratio` times nv.
inline std::pair<int, int> segmentCounts(Rng& rng, double ratio, int minU = 3, int minV = 1) {
    const double cells = std::exp(uniform(rng, std::log(120.0), std::log(1600.0)));
    const double nv = std::sqrt(cells / ratio);
    return {std::max(minU, int(std::lround(ratio * nv))), std::max(minV, int(std::lround(nv)))};
}

// One surface's JSON entry (and the curves it needs, for a Coons patch), placed so that it
// passes near `centre` with a size of about 1.
inline std::string surfaceJson(int kind, const std::string& name, const Vec3& centre, Rng& rng,
                               std::vector<std::string>& curves) {
    const auto frame = randomFrame(rng);
    const Vec3 axis = frame[2];
    std::string s = "\"" + name + "\": {\"type\": \"" + kKinds[std::size_t(kind)] + "\", ";
    switch (kind) {
    case 0: {  // plane through about the centre
        const Vec3 u = uniform(rng, 1.5, 3.0) * frame[0];
        const Vec3 v = uniform(rng, 1.5, 3.0) * (frame[1] + uniform(rng, -0.3, 0.3) * frame[0]);
        const auto [nu, nv] = segmentCounts(rng, u.norm() / v.norm(), 1, 1);
        s += "\"origin\": " + vec(centre - 0.5 * (u + v)) + ", \"u\": " + vec(u) +
             ", \"v\": " + vec(v) + ", \"segments\": " + segs(nu, nv);
        break;
    }
    case 1:
    case 2: {  // cylinder (sometimes a partial one) or cone (sometimes with an apex)
        const double height = uniform(rng, 1.2, 2.8);
        const Vec3 base = centre - (0.5 * height + uniform(rng, -0.3, 0.3)) * axis;
        std::string radius;
        double meanRadius = 0.0;
        if (kind == 1) {
            meanRadius = uniform(rng, 0.25, 0.9);
            radius = num(meanRadius);
        } else {
            double r0 = uniform(rng, 0.2, 1.0), r1 = uniform(rng, 0.1, 0.8);
            const int apex = uniformInt(rng, 0, 4);  // 0: base apex, 1: top apex, else none
            if (apex == 0) r0 = 0.0;
            if (apex == 1) r1 = 0.0;
            meanRadius = 0.5 * (r0 + r1);
            radius = "[" + num(r0) + ", " + num(r1) + "]";
        }
        double sweep = 2.0 * std::numbers::pi;
        std::string angles;
        if (kind == 1 && uniformInt(rng, 0, 3) == 0) {
            const double from = uniform(rng, -180.0, 180.0), span = uniform(rng, 80.0, 300.0);
            angles = ", \"angles_deg\": [" + num(from) + ", " + num(from + span) + "]";
            sweep = span * std::numbers::pi / 180.0;
        }
        const auto [nu, nv] = segmentCounts(rng, sweep * meanRadius / height, 3, 1);
        s += "\"center\": " + vec(base) + ", \"axis\": " + vec(axis) + ", \"radius\": " + radius +
             ", \"height\": " + num(height) + angles + ", \"segments\": " + segs(nu, nv);
        break;
    }
    case 3: {  // sphere
        const double r = uniform(rng, 0.45, 1.2);
        const auto [nu, nv] = segmentCounts(rng, 2.0, 3, 2);
        s += "\"center\": " + vec(centre + randomIn(rng, 0.3)) + ", \"radius\": " + num(r) +
             ", \"axis\": " + vec(axis) + ", \"segments\": " + segs(nu, nv);
        break;
    }
    case 4: {  // torus
        const double major = uniform(rng, 0.5, 1.2), minor = uniform(rng, 0.12, 0.45) * major;
        const auto [nu, nv] = segmentCounts(rng, major / minor, 3, 3);
        s += "\"center\": " + vec(centre + randomIn(rng, 0.3)) + ", \"axis\": " + vec(axis) +
             ", \"major_radius\": " + num(major) + ", \"minor_radius\": " + num(minor) +
             ", \"segments\": " + segs(nu, nv);
        break;
    }
    case 5: {  // Coons patch: four splines bulging out of a quad's plane
        const double w = uniform(rng, 1.5, 2.8), h = uniform(rng, 1.5, 2.8);
        std::array<Vec3, 4> corner;
        const double cx[4] = {-0.5, 0.5, 0.5, -0.5}, cy[4] = {-0.5, -0.5, 0.5, 0.5};
        for (int k = 0; k < 4; ++k)
            corner[std::size_t(k)] = centre + (cx[k] * w + uniform(rng, -0.15, 0.15)) * frame[0] +
                                     (cy[k] * h + uniform(rng, -0.15, 0.15)) * frame[1] +
                                     uniform(rng, -0.3, 0.3) * axis;
        const auto [nu, nv] = segmentCounts(rng, w / h, 1, 1);
        std::string names;
        for (int k = 0; k < 4; ++k) {
            const Vec3 p = corner[std::size_t(k)], q = corner[std::size_t((k + 1) % 4)];
            const Vec3 mid = 0.5 * (p + q) + uniform(rng, -0.4, 0.4) * axis +
                             uniform(rng, -0.1, 0.1) * (q - p).cross(axis);
            const std::string c = name + "_c" + std::to_string(k + 1);
            curves.push_back("\"" + c + "\": {\"type\": \"spline\", \"points\": [" + vec(p) +
                             ", " + vec(mid) + ", " + vec(q) +
                             "], \"segments\": " + std::to_string(k % 2 == 0 ? nu : nv) + "}");
            names += (k ? ", \"" : "\"") + c + "\"";
        }
        s += "\"boundary\": [" + names + "]";
        break;
    }
    default: {  // NURBS: bicubic over a 4 x 4 or 5 x 5 grid with random heights and weights
        const int n = uniformInt(rng, 4, 5);
        const double w = uniform(rng, 1.5, 2.8), h = uniform(rng, 1.5, 2.8);
        std::string control = "[", weights = "[";
        for (int i = 0; i < n; ++i) {
            control += i ? ", [" : "[";
            weights += i ? ", [" : "[";
            for (int j = 0; j < n; ++j) {
                const Vec3 p = centre + (double(i) / (n - 1) - 0.5) * w * frame[0] +
                               (double(j) / (n - 1) - 0.5) * h * frame[1] +
                               uniform(rng, -0.5, 0.5) * axis;
                control += (j ? ", " : "") + vec(p);
                weights += (j ? ", " : "") + num(uniform(rng, 0.7, 1.5));
            }
            control += "]";
            weights += "]";
        }
        control += "]";
        weights += "]";
        const std::string knots = n == 4 ? "[0, 0, 0, 0, 1, 1, 1, 1]"
                                         : "[0, 0, 0, 0, " + num(uniform(rng, 0.3, 0.7)) +
                                               ", 1, 1, 1, 1]";
        const auto [nu, nv] = segmentCounts(rng, w / h, 1, 1);
        s += "\"degree\": [3, 3], \"control\": " + control + ", \"weights\": " + weights +
             ", \"knots_u\": " + knots + ", \"knots_v\": " + knots +
             ", \"segments\": " + segs(nu, nv);
        break;
    }
    }
    return s + "}";
}

}  // namespace detail

// The pair of kinds (kindA, kindB) drawn from `seed`: both surfaces near a common centre, so that
// most pairs meet.
inline PairCase makePair(int kindA, int kindB, std::uint64_t seed) {
    detail::Rng rng(seed * 0x9E3779B97F4A7C15ull + std::uint64_t(kindA * 7 + kindB));
    const Vec3 centre = detail::randomIn(rng, 0.5);
    std::vector<std::string> curves;
    const std::string a = detail::surfaceJson(kindA, "a", centre, rng, curves);
    const std::string b = detail::surfaceJson(kindB, "b", centre + detail::randomIn(rng, 0.25),
                                              rng, curves);
    PairCase p{kindA, kindB, seed, "{\"shellforge\": 1, "};
    if (!curves.empty()) {
        p.json += "\"curves\": {";
        for (std::size_t i = 0; i < curves.size(); ++i) p.json += (i ? ",\n  " : "\n  ") + curves[i];
        p.json += "},\n ";
    }
    p.json += "\"surfaces\": {\n  " + a + ",\n  " + b +
              "},\n \"operations\": [{\"op\": \"intersect\", \"surfaces\": [\"a\", \"b\"]}]}";
    return p;
}

// The documented refusals, by a phrase of their message (README "intersect"; intersection_curves.h
// and trim_remesh.h list them): the input's fault (too coarse, tangent, coincident, a pole).
// Anything else - an internal inconsistency, an exception of another kind - is undocumented.
struct Family {
    const char* name;
    const char* phrase;
};
inline constexpr std::array<Family, 12> kDocumentedRefusals = {{
    {"edge crossed twice", "is crossed twice"},
    {"face pair passed twice", "times through one pair of faces"},
    {"curves touch or branch", "touch or branch"},
    {"curve stops inside", "stops inside both surfaces"},
    {"curve too small", "too small for the meshes"},
    {"band near a pole", "near a pole does not fit in one chart"},
    {"coincident", "coincide (overlap over an area"},
    {"tangent", "are tangent near"},
    {"trimming curves too close", "trimming curves too close"},
    {"curve node on the band's rim", "curve node on the rim of the re-meshed band"},
    {"winds around both directions", "winds around both closed directions"},
    {"band folds over", "re-meshed band folds over"},
}};
// Internal failures the generator has shown (issue 10 item 3), named so they are counted.
inline constexpr std::array<Family, 5> kInternalFailures = {{
    {"curve node not on the mesh", "curve node is not on the mesh"},
    {"band vertex on a band edge", "passes through point"},
    {"curve leaves the mesh", "leaves the mesh between two nodes"},
    {"band does not fit the mesh", "does not fit the mesh"},
    {"re-triangulation", "cannot re-triangulate"},
}};

// A curve node nearer than this fraction of a face's longest edge to a fixed vertex or edge
// makes that face thin whatever the band's own triangulation (PairOutcome::BandCause).
inline constexpr double kNearKeptFraction = 0.2;

struct PairOutcome {
    enum class Status { Success, Refused, Internal, Violation };
    Status status = Status::Success;
    std::string family;   // refusal or internal family; "" on success
    std::string message;  // the refusal, or the invariants a success broke
    double seconds = 0.0;
    int curves = 0;
    double bandMinAlpha = 1.0;
    bool bandBelowFloor = false;  // a success whose band min alpha is below the floor asked
    // Why a band is below the floor (Good when it is not): no worse than the faces the band took
    // out or may have moved, as they were (bandInputMin); its worst face thin because a curve node passes within
    // kNearKeptFraction of that face's longest edge of a fixed vertex or edge (boundary or an
    // earlier trimming curve: what no band may move or take out); or else its own meshing
    // (its triangulation, Steiner points, smoothing, or a rim it should have moved).
    // Before those: the geometry's own bound (WedgeBound): at a curve node, two fixed edges (the
    // curve and the boundary it leaves, or two curves) meet at an angle theta so small that no
    // triangle in the wedge between them reaches the floor (wedgeBoundAlpha(theta)), whatever
    // any mesher does.
    enum class BandCause { Good, NoWorseThanInput, CurveByKeptNode, OwnMeshing, WedgeBound };
    BandCause bandCause = BandCause::Good;
    double wedgeDegrees = 180.0;  // the smallest such angle at the curves' nodes, both meshes
    double bandInputMin = 1.0;
    double bandNodeToKept = 0.0;  // IntersectOutcome::bandWorstNodeToKept
    std::size_t faces = 0;  // of both meshes before the operation
    std::vector<std::string> warnings;  // the operation's, on success
};

namespace detail {

using VH = TriMesh::VertexHandle;
using Key = std::tuple<double, double, double>;
inline Key key(const Vec3& p) { return {p.x(), p.y(), p.z()}; }
inline std::array<Key, 3> faceKey(const ShellMesh& m, TriMesh::FaceHandle f) {
    std::array<Key, 3> k;
    int i = 0;
    for (auto v : m.mesh().fv_range(f)) k[std::size_t(i++)] = key(m.position(v));
    std::sort(k.begin(), k.end());
    return k;
}

// What the intersect broke in one surface's mesh (empty: nothing).
inline std::vector<std::string> meshViolations(const std::string& name, const ShellMesh& before,
                                               const ShellMesh& after, const Surface& surface,
                                               const std::vector<IntersectOutcome::Curve>& curves,
                                               bool isA, double modelSize) {
    std::vector<std::string> out;
    const auto say = [&](const std::string& what) { out.push_back("\"" + name + "\": " + what); };
    const TriMesh& m = after.mesh();
    int nonManifold = 0, misoriented = 0;
    std::string misorientedAt;
    for (auto v : m.vertices())
        if (!m.status(v).deleted() && !m.is_isolated(v) && !m.is_manifold(v)) ++nonManifold;
    for (auto e : m.edges())
        if (!m.status(e).deleted() && m.is_boundary(e) && !(after.edgeFlags(e) & EdgeOnBoundary))
            ++nonManifold;  // a hole: a boundary edge that is not on the surface's boundary
    for (auto f : m.faces()) {
        const auto uv = after.faceUv(f);
        const Vec2 c = (uv[0] + uv[1] + uv[2]) / 3.0;
        auto fv = m.cfv_iter(f);
        const Vec3 p = after.position(*fv), q = after.position(*++fv), r = after.position(*++fv);
        // The sum of the surface's unit normals at the vertices: a face's (u,v) centroid can
        // lie far from it (a face near a pole spans much of u; a face at a pole or an apex has
        // an arbitrary u at its singular vertex, whose normal is left out).
        Vec3 n = Vec3::Zero();
        for (int k = 0; k < 3; ++k) {
            Vec3 su, sv;
            surface.derivatives(uv[std::size_t(k)].x(), uv[std::size_t(k)].y(), su, sv);
            const Vec3 x = su.cross(sv);
            const double scale = (su.norm() + sv.norm()) * (su.norm() + sv.norm());
            if (x.allFinite() && x.norm() > 1e-9 * scale) n += x.normalized();
        }
        if (n.allFinite() && n.norm() > 0.5 && (q - p).cross(r - p).dot(n) <= 0.0 &&
            !misoriented++) {
            const Vec3 g = (p + q + r) / 3.0;
            misorientedAt = " (first at (" + num(g.x()) + ", " + num(g.y()) + ", " + num(g.z()) +
                            "), (u,v) (" + num(c.x()) + ", " + num(c.y()) + "))";
        }
    }
    if (nonManifold) say(std::to_string(nonManifold) + " non-manifold vertices or holes");
    if (misoriented) say(std::to_string(misoriented) + " faces against the surface normal" + misorientedAt);

    // Regions: the connected components across edges that are neither boundary nor trimming.
    std::vector<int> component(m.n_faces(), -1);
    int components = 0;
    bool mixed = false;
    std::set<int> regionIds;
    for (auto f0 : m.faces()) {
        if (component[std::size_t(f0.idx())] >= 0) continue;
        const int region = after.faceRegion(f0);
        if (!regionIds.insert(region).second) mixed = true;  // two components, one region
        std::vector<TriMesh::FaceHandle> stack{f0};
        component[std::size_t(f0.idx())] = components;
        while (!stack.empty()) {
            const auto f = stack.back();
            stack.pop_back();
            if (after.faceRegion(f) != region) mixed = true;  // one component, two regions
            for (auto h : m.fh_range(f)) {
                if (after.edgeFlags(m.edge_handle(h)) & (EdgeOnBoundary | EdgeOnTrimming)) continue;
                const auto g = m.opposite_face_handle(h);
                if (!g.is_valid() || component[std::size_t(g.idx())] >= 0) continue;
                component[std::size_t(g.idx())] = components;
                stack.push_back(g);
            }
        }
        ++components;
    }
    if (mixed || components != int(after.regions().size()))
        say("regions (" + std::to_string(after.regions().size()) +
            ") differ from the connected components across trimming edges (" +
            std::to_string(components) + ")");

    // Curve nodes on the exact surface and vertices of the mesh.
    std::set<Key> vertices;
    for (auto v : m.vertices())
        if (!m.status(v).deleted()) vertices.insert(key(after.position(v)));
    double worst = 0.0;
    int missing = 0;
    std::vector<Vec3> nodes;
    for (const auto& c : curves)
        for (std::size_t i = 0; i < c.points.size(); ++i) {
            const Vec2 uv = isA ? c.uvA[i] : c.uvB[i];
            worst = std::max(worst, (surface.point(uv.x(), uv.y()) - c.points[i]).norm());
            if (!vertices.count(key(c.points[i]))) ++missing;
            nodes.push_back(c.points[i]);
        }
    if (!(worst <= 1e-9 * modelSize))
        say("a curve node is " + std::to_string(worst) + " off the surface");
    if (missing) say(std::to_string(missing) + " curve nodes are not mesh vertices");

    // Faces farther from the curve than the band's one-ring are kept, vertices and all. The
    // band is the faces within about an edge of the curve (a pinched band grows by rings):
    // faces more than 3 longest edges away must be untouched.
    double longest = 0.0;
    for (auto e : before.mesh().edges()) longest = std::max(longest, double(before.mesh().calc_edge_length(e)));
    const double reach = 3.0 * longest;
    std::set<std::array<Key, 3>> kept;
    for (auto f : m.faces())
        if (!m.status(f).deleted()) kept.insert(faceKey(after, f));
    int changed = 0;
    for (auto f : before.mesh().faces()) {
        if (before.mesh().status(f).deleted()) continue;
        bool far = true;
        for (auto v : before.mesh().fv_range(f)) {
            const Vec3 p = before.position(v);
            for (const Vec3& n : nodes)
                if ((n - p).squaredNorm() < reach * reach) {
                    far = false;
                    break;
                }
            if (!far) break;
        }
        if (far && !kept.count(faceKey(before, f))) ++changed;
    }
    if (changed) say(std::to_string(changed) + " faces far from the curve were changed");
    return out;
}

// The smallest angle (degrees, in space) between two fixed edges (boundary or trimming) that
// meet at a curve node of `m`, measured over the faces between them. O(nodes x valence).
inline double smallestFixedWedge(const ShellMesh& after, const std::vector<IntersectOutcome::Curve>& curves) {
    const TriMesh& m = after.mesh();
    std::map<Key, TriMesh::VertexHandle> vertexAt;
    for (auto v : m.vertices())
        if (!m.status(v).deleted()) vertexAt[key(after.position(v))] = v;
    const auto fixed = [&](TriMesh::HalfedgeHandle h) {
        const auto e = m.edge_handle(h);
        return m.is_boundary(e) || (after.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming));
    };
    double smallest = 180.0;
    for (const auto& c : curves)
        for (const Vec3& point : c.points) {
            const auto it = vertexAt.find(key(point));
            if (it == vertexAt.end()) continue;
            const auto v = it->second;
            const Vec3 p = after.position(v);
            for (auto h0 : m.voh_range(v)) {
                if (!fixed(h0) || !m.face_handle(h0).is_valid()) continue;
                // From one fixed edge round v through the faces to the next one.
                double sum = 0.0;
                auto h = h0;
                for (std::size_t guard = 0; guard < 64; ++guard) {
                    const auto prev = m.prev_halfedge_handle(h);
                    const Vec3 a = after.position(m.to_vertex_handle(h)) - p,
                               b = after.position(m.from_vertex_handle(prev)) - p;
                    sum += std::atan2(a.cross(b).norm(), a.dot(b));
                    h = m.opposite_halfedge_handle(prev);
                    if (fixed(h) || !m.face_handle(h).is_valid()) break;
                }
                smallest = std::min(smallest, sum * 180.0 / std::numbers::pi);
            }
        }
    return smallest;
}

}  // namespace detail

// The best alpha of any triangle in a wedge of angle theta (radians) at one of its corners:
// the isosceles one with its apex there (alpha 1 for the equilateral), its corner at most
// theta; a wider wedge than 60 degrees holds equilateral ones. Below 6.7 degrees it is below
// 0.2.
inline double wedgeBoundAlpha(double theta) {
    if (theta >= std::numbers::pi / 3.0) return 1.0;
    const double s = std::sin(0.5 * theta);
    return 2.0 * std::sqrt(3.0) * std::sin(theta) / (2.0 + 4.0 * s * s);
}

// Builds the pair's model, meshes it, runs its intersect and classifies what happened.
// A success is checked: both meshes manifold (no hole) and oriented with their surface normals,
// regions = connected components across trimming edges, every curve node a mesh vertex on both
// exact surfaces within 1e-9 x the model size, faces far from the curve unchanged, a band min
// alpha below 0.05 warned about; a band min alpha below `minBandAlpha` is flagged
// (PairOutcome::bandBelowFloor). Never throws for the intersect (every exception is classified); a model
// that cannot be read or meshed is a generator bug and throws.
inline PairOutcome runPair(const PairCase& pair, double minBandAlpha = 0.2) {
    PairOutcome out;
    Model model = parseModel(pair.json, "pair.json");
    Model surfacesOnly = model;
    surfacesOnly.operations.clear();
    Evaluation ev = evaluateModel(surfacesOnly);
    const ShellMesh beforeA = ev.surfaces[0].mesh, beforeB = ev.surfaces[1].mesh;
    out.faces = beforeA.faceCount() + beforeB.faceCount();
    const auto start = std::chrono::steady_clock::now();
    const auto refusal = [&](const std::string& message) {
        out.message = message;
        for (const auto& f : kDocumentedRefusals)
            if (message.find(f.phrase) != std::string::npos) {
                out.status = PairOutcome::Status::Refused;
                out.family = f.name;
                return;
            }
        out.status = PairOutcome::Status::Internal;
        out.family = "other";
        for (const auto& f : kInternalFailures)
            if (message.find(f.phrase) != std::string::npos) {
                out.family = f.name;
                return;
            }
    };
    try {
        applyOperation(model, 0, ev, "pair.json");
    } catch (const ModelError& e) {
        refusal(e.what());
    } catch (const std::exception& e) {
        out.status = PairOutcome::Status::Internal;
        out.family = "exception not from the project";
        out.message = e.what();
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (out.status != PairOutcome::Status::Success) return out;

    const IntersectOutcome& x = *ev.operations.at(0).intersect;
    out.curves = int(x.curves.size());
    if (x.curves.empty()) return out;  // the surfaces do not meet: nothing to check
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const auto* m : {&beforeA, &beforeB})
        for (auto v : m->mesh().vertices()) {
            lo = lo.cwiseMin(m->position(v));
            hi = hi.cwiseMax(m->position(v));
        }
    const double size = (hi - lo).norm();
    std::vector<std::string> v = detail::meshViolations("a", beforeA, ev.surfaces[0].mesh,
                                                        *ev.surfaces[0].surface, x.curves, true, size);
    const auto vb = detail::meshViolations("b", beforeB, ev.surfaces[1].mesh,
                                           *ev.surfaces[1].surface, x.curves, false, size);
    v.insert(v.end(), vb.begin(), vb.end());
    out.bandMinAlpha = x.bandAfter.min;
    out.warnings = x.warnings;
    // Below the floor is counted and classified (bandCause), not a violation: a curve ending on
    // the boundary next to a boundary vertex leaves a short fixed piece that bounds the faces
    // on it; below 0.05 the outcome must say so.
    out.bandBelowFloor = !(x.bandAfter.min >= minBandAlpha);
    out.bandInputMin = x.bandInput.min;
    out.bandNodeToKept = x.bandWorstNodeToKept;
    out.wedgeDegrees = std::min(detail::smallestFixedWedge(ev.surfaces[0].mesh, x.curves),
                                detail::smallestFixedWedge(ev.surfaces[1].mesh, x.curves));
    if (out.bandBelowFloor)
        out.bandCause = wedgeBoundAlpha(out.wedgeDegrees * std::numbers::pi / 180.0) < minBandAlpha
                            ? PairOutcome::BandCause::WedgeBound
                        : x.bandAfter.min >= x.bandInput.min ? PairOutcome::BandCause::NoWorseThanInput
                        : x.bandWorstNodeToKept < kNearKeptFraction
                            ? PairOutcome::BandCause::CurveByKeptNode
                            : PairOutcome::BandCause::OwnMeshing;
    if (x.bandAfter.min < 0.05) {
        bool warned = false;
        for (const auto& w : x.warnings) warned = warned || w.find("too coarse for the curve") != std::string::npos;
        if (!warned)
            v.push_back("band min alpha " + std::to_string(x.bandAfter.min) + " without a warning");
    }
    if (!v.empty()) {
        out.status = PairOutcome::Status::Violation;
        out.family = "invariant";
        for (const auto& s : v) out.message += (out.message.empty() ? "" : "; ") + s;
    }
    return out;
}

}  // namespace shellforge::property
