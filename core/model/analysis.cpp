// The analysis section resolved on an assembled FE mesh: supports to node sets, loads to
// element pressures, nodal forces and gravity, each with its resultant; and the export call.
#include "model/analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "geometry/format.h"
#include "geometry/lines.h"
#include "io/fe_nodal_loads.h"
#include "io/fe_writers.h"
#include "mesh/shell_mesh.h"

namespace shellforge {
namespace {

using namespace mesh_handles;

struct Resolver {
    const Model& model;
    const Evaluation& ev;
    const FeMeshMap& map;
    FeModel& fe;
    const std::string& fileName;

    [[noreturn]] void fail(const std::string& path, const std::string& what) const {
        throw ModelError(fileName + ": " + path + ": " + what);
    }

    int surfaceIndex(const std::string& name, const std::string& path) const {
        for (std::size_t s = 0; s < ev.surfaces.size(); ++s) {
            if (ev.surfaces[s].name != name) continue;
            const auto& nodes = map.vertexNode[s];
            if (std::none_of(nodes.begin(), nodes.end(), [](int n) { return n >= 0; }))
                fail(path, "surface \"" + name + "\" has no kept face in this export");
            return int(s);
        }
        fail(path, "surface \"" + name + "\" is not evaluated");
    }
};

// ---------------------------------------------------------------------------------------------
// Supports

// The side of the parameter domain a boundary edge lies on (0: u = 0, 1: u = 1, 2: v = 0,
// 3: v = 1), or -1. A boundary curve is one side: its chain stops where the side changes, at
// the patch's corners.
int domainSide(const ShellMesh& mesh, VH a, VH b) {
    constexpr double eps = 1e-7;
    const Vec2 p = mesh.uv(a), q = mesh.uv(b);
    const bool periodic[2] = {mesh.periodU() > 0, mesh.periodV() > 0};
    for (int axis = 0; axis < 2; ++axis) {
        if (periodic[axis]) continue;
        for (int end = 0; end < 2; ++end)
            if (std::abs(p[axis] - end) < eps && std::abs(q[axis] - end) < eps) return 2 * axis + end;
    }
    return -1;
}

// Is edge e a curve edge the export keeps (one of its faces is in a kept region)?
bool keptCurveEdge(const ShellMesh& mesh, EH e) {
    if (!(mesh.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming))) return false;
    const TriMesh& m = mesh.mesh();
    for (int i = 0; i < 2; ++i) {
        const FH f = m.face_handle(m.halfedge_handle(e, i));
        if (f.is_valid() && !mesh.regions()[std::size_t(mesh.faceRegion(f))].removed) return true;
    }
    return false;
}

// The chain of curve edges through `start`: edges of the same kind (boundary or trimming),
// continued through vertices where exactly two such edges meet, on boundary edges only along
// one side of the domain.
std::vector<EH> curveChain(const ShellMesh& mesh, EH start) {
    const TriMesh& m = mesh.mesh();
    const std::uint8_t kind = mesh.edgeFlags(start) & EdgeOnTrimming ? EdgeOnTrimming : EdgeOnBoundary;
    auto sideOf = [&](EH e) {
        const HH h = m.halfedge_handle(e, 0);
        return kind == EdgeOnBoundary ? domainSide(mesh, m.from_vertex_handle(h), m.to_vertex_handle(h)) : -1;
    };
    const int side = sideOf(start);
    auto inChain = [&](EH e) { return (mesh.edgeFlags(e) & kind) && keptCurveEdge(mesh, e) && sideOf(e) == side; };
    std::vector<EH> chain{start};
    std::set<int> seen{start.idx()};
    for (std::size_t i = 0; i < chain.size(); ++i) {
        const HH h = m.halfedge_handle(chain[i], 0);
        for (VH v : {m.from_vertex_handle(h), m.to_vertex_handle(h)}) {
            std::vector<EH> next;
            int curveEdges = 0;
            for (EH e : m.ve_range(v)) {
                if (!((mesh.edgeFlags(e) & kind) && keptCurveEdge(mesh, e))) continue;
                ++curveEdges;
                if (inChain(e)) next.push_back(e);
            }
            if (curveEdges != 2) continue;  // a junction of curves, or the end of one
            for (EH e : next)
                if (seen.insert(e.idx()).second) chain.push_back(e);
        }
    }
    return chain;
}

FeSupport curveSupport(const Resolver& r, const SupportSpec& spec, const std::string& path) {
    const int s = r.surfaceIndex(spec.surface, path + ".surface");
    const ShellMesh& mesh = r.ev.surfaces[std::size_t(s)].mesh;
    const TriMesh& m = mesh.mesh();
    EH best;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (EH e : m.edges()) {
        if (!keptCurveEdge(mesh, e)) continue;
        const HH h = m.halfedge_handle(e, 0);
        const double d = segmentDistance(spec.near, mesh.position(m.from_vertex_handle(h)), mesh.position(m.to_vertex_handle(h)));
        if (d < bestDistance) bestDistance = d, best = e;
    }
    if (!best.is_valid())
        r.fail(path + ".near", "surface \"" + spec.surface + "\" has no boundary or trimming curve in this export");
    FeSupport support;
    const auto& vertexNode = r.map.vertexNode[std::size_t(s)];
    const auto& edgeNode = r.map.edgeNode[std::size_t(s)];
    for (EH e : curveChain(mesh, best)) {
        const HH h = m.halfedge_handle(e, 0);
        for (VH v : {m.from_vertex_handle(h), m.to_vertex_handle(h)})
            if (vertexNode[std::size_t(v.idx())] >= 0) support.nodes.push_back(vertexNode[std::size_t(v.idx())]);
        if (!edgeNode.empty() && edgeNode[std::size_t(e.idx())] >= 0) support.nodes.push_back(edgeNode[std::size_t(e.idx())]);
    }
    return support;
}

FeSupport planeSupport(const Resolver& r, const SupportSpec& spec, const std::string& path) {
    FeSupport support;
    const Vec3 normal = spec.planeNormal.normalized();
    for (std::size_t n = 0; n < r.fe.nodes.size(); ++n)
        if (std::abs((r.fe.nodes[n] - spec.planePoint).dot(normal)) <= r.ev.tolerance)
            support.nodes.push_back(int(n));
    if (support.nodes.empty())
        r.fail(path + ".plane", "no node of this export lies on the plane through " + formatPoint(spec.planePoint) +
                                    " with normal " + formatPoint(spec.planeNormal) + " (within " +
                                    formatNumber(r.ev.tolerance, 3) + ")");
    return support;
}

// ---------------------------------------------------------------------------------------------
// Loads

Vec3 centroid(const FeModel& fe, const FeElement& e) {
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < cornerCount(e.shape); ++k) c += fe.nodes[std::size_t(e.nodes[std::size_t(k)])];
    return c / cornerCount(e.shape);
}

// +1 where the element's normal agrees with its surface's S_u x S_v, -1 where it is opposite.
// Where the two are about perpendicular (the wall of an extruded boss, off the surface) the
// mesh's own orientation, which the meshers keep along S_u x S_v, decides: +1.
double surfaceSign(const Evaluation& ev, const FeMeshMap& map, const FeModel& fe, int element) {
    const FeMeshMap::ElementSource& source = map.elements[std::size_t(element)];
    const EvaluatedSurface& s = ev.surfaces[std::size_t(source.surface)];
    if (!s.surface) return 1.0;  // faceted: the facet's own normal is the surface's
    const auto uv = s.mesh.faceUv(FH(source.faces[0]));
    const Vec2 c = (uv[0] + uv[1] + uv[2]) / 3.0;
    const Vec3 a = elementAreaVector(fe, fe.elements[std::size_t(element)]);
    const double cosine = a.normalized().dot(s.surface->normal(c.x(), c.y()));
    return cosine < -0.1 ? -1.0 : 1.0;
}

double surfaceSign(const Resolver& r, int element) { return surfaceSign(r.ev, r.map, r.fe, element); }

FeLoad pressureLoad(const Resolver& r, const LoadSpec& spec, const std::string& path) {
    const int s = r.surfaceIndex(spec.surface, path + ".surface");
    std::optional<int> region;
    if (spec.near) {
        const ShellMesh& mesh = r.ev.surfaces[std::size_t(s)].mesh;
        const FH f = mesh.nearestFace(*spec.near);
        region = mesh.faceRegion(f);
        if (mesh.regions()[std::size_t(*region)].removed)
            r.fail(path + ".near", "the region of \"" + spec.surface + "\" nearest to " + formatPoint(*spec.near) + " is removed");
    }
    FeLoad load;
    load.kind = FeLoadKind::Pressure;
    for (std::size_t e = 0; e < r.fe.elements.size(); ++e) {
        const auto& source = r.map.elements[e];
        if (source.surface != s || (region && source.region != *region)) continue;
        const double value = spec.value * surfaceSign(r, int(e));
        load.pressures.push_back({int(e), value});
        load.total += value * elementAreaVector(r.fe, r.fe.elements[e]);
    }
    return load;
}

// The element's mean depth below the water plane z0 over its whole (flat, corner) area: the
// integral of max(0, z0 - z) over the part below the plane, which is clipped off exactly, so an
// element cut by the waterline carries the load of its wet part only.
double meanDepth(const FeModel& fe, const FeElement& e, double z0) {
    std::vector<Vec3> corners;
    for (int k = 0; k < cornerCount(e.shape); ++k) corners.push_back(fe.nodes[std::size_t(e.nodes[std::size_t(k)])]);
    std::vector<Vec3> wet;  // the polygon clipped to z <= z0 (Sutherland-Hodgman, one plane)
    for (std::size_t k = 0; k < corners.size(); ++k) {
        const Vec3& a = corners[k];
        const Vec3& b = corners[(k + 1) % corners.size()];
        if (a.z() <= z0) wet.push_back(a);
        if ((a.z() < z0) != (b.z() < z0) && a.z() != b.z()) wet.push_back(a + (z0 - a.z()) / (b.z() - a.z()) * (b - a));
    }
    double integral = 0.0, area = 0.0;
    for (std::size_t k = 1; k + 1 < wet.size(); ++k) {  // fan: depth is linear, so centroid x area
        const Vec3 c = (wet[0] + wet[k] + wet[k + 1]) / 3.0;
        integral += 0.5 * (wet[k] - wet[0]).cross(wet[k + 1] - wet[0]).norm() * (z0 - c.z());
    }
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
        area += 0.5 * (corners[k] - corners[0]).cross(corners[k + 1] - corners[0]).norm();
    return area > 0 ? integral / area : 0.0;
}

// Directions spread evenly over the sphere (a Fibonacci lattice), for the escape test below.
std::vector<Vec3> sphereDirections(int count) {
    std::vector<Vec3> directions;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < count; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - z * z);
        directions.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
    }
    return directions;
}

// Does the open space on the `side` (+1 / -1) of the element's normal reach infinity? A ray
// from just off the centroid that meets no kept face of any surface says so. Ray parity would
// not do: a deck plate over a pontoon is crossed once by a ray that is outside all along.
bool sideEscapes(const Resolver& r, int element, double side, const std::vector<Vec3>& directions) {
    const FeElement& e = r.fe.elements[std::size_t(element)];
    const Vec3 a = elementAreaVector(r.fe, e);
    const Vec3 n = side * a.normalized();
    const Vec3 origin = centroid(r.fe, e) + 1e-3 * std::sqrt(a.norm()) * n;
    for (const Vec3& d : directions) {
        if (d.dot(n) < 0.05) continue;
        bool blocked = false;
        for (std::size_t s = 0; s < r.ev.surfaces.size() && !blocked; ++s)
            blocked = r.ev.surfaces[s].mesh.rayCast(origin, d, 1e30, true).has_value();
        if (!blocked) return true;
    }
    return false;
}

// The side of a region the sea is on relative to S_u x S_v: its "wetted" attribute, else the
// side open to infinity when only one is (a closed hull's outside), voted by a few elements;
// 0 when neither is (an internal bulkhead: not wetted); +1 when both are (an open shell,
// whose side the attribute should name).
double regionWaterSide(const Resolver& r, const Region& region, const std::vector<int>& elements) {
    if (region.attributes.wetted) return *region.attributes.wetted == WettedSide::Normal ? 1.0 : -1.0;
    static const std::vector<Vec3> directions = sphereDirections(48);
    int normalSide = 0, oppositeSide = 0, enclosed = 0;
    const std::size_t step = std::max<std::size_t>(1, elements.size() / 3);
    for (std::size_t k = 0; k < elements.size(); k += step) {
        const double sign = surfaceSign(r, elements[k]);
        const bool plus = sideEscapes(r, elements[k], 1.0, directions);
        const bool minus = sideEscapes(r, elements[k], -1.0, directions);
        if (plus && !minus) ++(sign > 0 ? normalSide : oppositeSide);
        else if (minus && !plus) ++(sign > 0 ? oppositeSide : normalSide);
        else if (!plus && !minus) ++enclosed;
        else ++normalSide;
    }
    if (enclosed > normalSide + oppositeSide) return 0.0;
    return oppositeSide > normalSide ? -1.0 : 1.0;
}

// Per element: +1 where the sea is on the side of the element's normal, -1 where opposite, 0
// where the element is not wetted. Only regions with an element below the water are decided.
std::vector<double> waterSides(const Resolver& r, double waterLevel) {
    std::vector<double> side(r.fe.elements.size(), 0.0);
    std::map<std::pair<int, int>, std::vector<int>> byRegion;
    for (std::size_t e = 0; e < r.fe.elements.size(); ++e)
        if (meanDepth(r.fe, r.fe.elements[e], waterLevel) > 0)
            byRegion[{r.map.elements[e].surface, r.map.elements[e].region}].push_back(int(e));
    for (const auto& [key, elements] : byRegion) {
        const Region& region = r.ev.surfaces[std::size_t(key.first)].mesh.regions()[std::size_t(key.second)];
        const double regionSide = regionWaterSide(r, region, elements);
        for (int e : elements) side[std::size_t(e)] = regionSide * surfaceSign(r, e);
    }
    return side;
}

FeLoad hydrostaticLoad(const Resolver& r, const LoadSpec& spec) {
    FeLoad load;
    load.kind = FeLoadKind::Hydrostatic;
    const std::vector<double> side = waterSides(r, spec.waterLevel);
    for (std::size_t e = 0; e < r.fe.elements.size(); ++e) {
        if (side[e] == 0.0) continue;
        const double depth = meanDepth(r.fe, r.fe.elements[e], spec.waterLevel);
        if (depth <= 0) continue;
        // The sea pushes from its side onto the shell: against the normal when the sea is on
        // the normal's side.
        const double value = -side[e] * spec.density * spec.g * depth;
        load.pressures.push_back({int(e), value});
        load.total += value * elementAreaVector(r.fe, r.fe.elements[e]);
    }
    return load;
}

FeLoad gravityLoad(const Resolver& r, const LoadSpec& spec, const std::string& path) {
    FeLoad load;
    load.kind = FeLoadKind::Gravity;
    load.acceleration = spec.acceleration;
    for (const FeElement& e : r.fe.elements) {
        const FeGroup& group = r.fe.groups[std::size_t(e.group)];
        if (!group.material || !group.thickness)
            r.fail(path, "gravity needs a material and a thickness on every region; region \"" + group.name + "\" has " +
                             (group.material ? "no thickness" : "no material"));
        const FeMaterial& material = r.fe.materials[std::size_t(*group.material)];
        if (!material.density)
            r.fail(path, "gravity needs the density of material \"" + material.name + "\" (materials." + material.name + ".rho)");
        load.total += *material.density * *group.thickness * elementAreaVector(r.fe, e).norm() * spec.acceleration;
    }
    return load;
}

FeLoad forceLoad(const Resolver& r, const LoadSpec& spec, const std::string& path) {
    int nearest = -1;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t n = 0; n < r.fe.nodes.size(); ++n) {
        const double d = (r.fe.nodes[n] - spec.point).norm();
        if (d < best) best = d, nearest = int(n);
    }
    if (nearest < 0) r.fail(path, "the export has no node to apply the force at");
    FeLoad load;
    load.kind = FeLoadKind::Force;
    load.forces.push_back({nearest, spec.force});
    load.total = spec.force;
    return load;
}

FeLoad resolveLoad(const Resolver& r, const LoadSpec& spec, const std::string& path) {
    switch (spec.kind) {
        case LoadKind::Pressure: return pressureLoad(r, spec, path);
        case LoadKind::Hydrostatic: return hydrostaticLoad(r, spec);
        case LoadKind::Gravity: return gravityLoad(r, spec, path);
        case LoadKind::Force: return forceLoad(r, spec, path);
    }
    return {};
}

std::string casePath(const AnalysisSpec& a, const LoadCaseSpec& c) {
    return a.namedCases ? "analysis.cases." + c.name : std::string("analysis.loads");
}

}  // namespace

void resolveAnalysis(const Model& model, const Evaluation& evaluation, const FeMeshMap& map, FeModel& fe,
                     const std::string& fileName) {
    if (!model.analysis) return;
    const Resolver r{model, evaluation, map, fe, fileName};
    const AnalysisSpec& a = *model.analysis;
    std::vector<FeSupport> supports;
    for (std::size_t i = 0; i < a.supports.size(); ++i) {
        const std::string path = "analysis.supports[" + std::to_string(i) + "]";
        const SupportSpec& spec = a.supports[i];
        FeSupport support = spec.onPlane ? planeSupport(r, spec, path) : curveSupport(r, spec, path);
        std::sort(support.nodes.begin(), support.nodes.end());
        support.nodes.erase(std::unique(support.nodes.begin(), support.nodes.end()), support.nodes.end());
        support.name = "SUPPORT" + std::to_string(i + 1);
        support.dofs = spec.dofs;
        supports.push_back(std::move(support));
    }
    std::vector<FeLoadCase> cases;
    for (const LoadCaseSpec& c : a.cases) {
        FeLoadCase out{c.name, {}};
        for (std::size_t i = 0; i < c.loads.size(); ++i)
            out.loads.push_back(resolveLoad(r, c.loads[i], casePath(a, c) + "[" + std::to_string(i) + "]"));
        cases.push_back(std::move(out));
    }
    fe.supports = std::move(supports);
    fe.cases = std::move(cases);
}

ResolvedAnalysis resolveModelAnalysis(const Model& model, const Evaluation& evaluation, const std::string& fileName) {
    ResolvedAnalysis resolved;
    if (!model.analysis) return resolved;
    resolved.fe = assembleFeMesh(model, evaluation, {}, ElementShape::Tri3, fileName, &resolved.map);
    resolveAnalysis(model, evaluation, resolved.map, resolved.fe, fileName);
    return resolved;
}

AnalysisSummary summarizeAnalysis(const ResolvedAnalysis& resolved) {
    AnalysisSummary summary;
    for (const FeSupport& s : resolved.fe.supports) summary.supports.push_back({s.name, s.nodes.size()});
    for (const FeLoadCase& c : resolved.fe.cases) {
        AnalysisSummary::Case out{c.name, {}, Vec3::Zero()};
        for (const FeLoad& l : c.loads) {
            out.loadTotals.push_back(l.total);
            out.total += l.total;
        }
        summary.cases.push_back(std::move(out));
    }
    return summary;
}

AnalysisSummary summarizeAnalysis(const Model& model, const Evaluation& evaluation, const std::string& fileName) {
    return summarizeAnalysis(resolveModelAnalysis(model, evaluation, fileName));
}

AnalysisPicture analysisPicture(const Model& model, const Evaluation& evaluation, const ResolvedAnalysis& resolved,
                                std::size_t caseIndex) {
    AnalysisPicture picture;
    if (!model.analysis) return picture;
    const FeModel& fe = resolved.fe;
    for (const FeSupport& s : fe.supports) {
        std::vector<Vec3> points;
        for (int n : s.nodes) points.push_back(fe.nodes[std::size_t(n)]);
        picture.supportPoints.push_back(std::move(points));
    }
    if (caseIndex >= fe.cases.size()) return picture;
    std::vector<double> pressure(fe.elements.size(), 0.0);
    const LoadCaseSpec& spec = model.analysis->cases[caseIndex];
    for (std::size_t l = 0; l < spec.loads.size(); ++l) {
        const FeLoad& load = fe.cases[caseIndex].loads[l];
        if (spec.loads[l].kind == LoadKind::Hydrostatic) picture.waterLevels.push_back(spec.loads[l].waterLevel);
        for (const FeElementPressure& p : load.pressures)
            pressure[std::size_t(p.element)] += p.value * surfaceSign(evaluation, resolved.map, fe, p.element);
        picture.total += load.total;
    }
    for (std::size_t e = 0; e < fe.elements.size(); ++e) {
        if (pressure[e] == 0.0) continue;
        for (int face : resolved.map.elements[e].faces)
            if (face >= 0) picture.pressures.push_back({resolved.map.elements[e].surface, face, pressure[e]});
    }
    return picture;
}

AnalysisPicture analysisPicture(const Model& model, const Evaluation& evaluation, std::size_t caseIndex,
                                const std::string& fileName) {
    return analysisPicture(model, evaluation, resolveModelAnalysis(model, evaluation, fileName), caseIndex);
}

void writeExport(const Model& model, const Evaluation& evaluation, const ExportSpec& spec, const std::string& path,
                 const std::string& fileName) {
    if (deckFormatFromPath(path)) {
        FeMeshMap map;
        FeModel fe = assembleFeMesh(model, evaluation, spec.surfaces, spec.elements, fileName, &map);
        fe.title = model.name.empty() ? std::string("shellforge") : model.name;
        resolveAnalysis(model, evaluation, map, fe, fileName);
        if (spec.loads == DeckLoads::Nodal) lumpLoadsToNodes(fe);
        writeFeModel(path, fe);
        return;
    }
    WriteOptions options;
    options.stlAscii = spec.ascii;
    options.title = model.name;
    writeMesh(path, flattenSurfaces(evaluation, spec.surfaces, std::max(evaluation.tolerance, 1e-12)), options);
}

}  // namespace shellforge
