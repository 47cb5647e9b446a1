#include "model/document.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "geometry/stopwatch.h"
#include "io/facet_readers.h"
#include "mesh/facet_shell.h"
#include "mesh/frontal_remesh.h"
#include "mesh/structured_mesh.h"
#include "model/evaluation_cache.h"
#include "model/internal/flat_surfaces.h"
#include "ops/intersect_mixed.h"
#include "ops/intersection_curves.h"
#include "ops/trim_remesh.h"

namespace shellforge {

const EvaluatedSurface* Evaluation::findSurface(const std::string& name) const {
    for (const auto& s : surfaces)
        if (s.name == name) return &s;
    return nullptr;
}
EvaluatedSurface* Evaluation::findSurface(const std::string& name) {
    for (auto& s : surfaces)
        if (s.name == name) return &s;
    return nullptr;
}

namespace {

std::unique_ptr<Curve> buildCurve(const CurveSpec& c, double tol) {
    switch (c.kind) {
        case CurveKind::Line: return makeLine(c.points[0], c.points[1], tol);
        case CurveKind::Arc: return makeArc(c.center, c.start, c.end, c.normal, c.sweepDeg, tol);
        case CurveKind::Polyline: return makePolyline(c.points, tol);
        case CurveKind::Spline: return makeSpline(c.points, tol);
        case CurveKind::Bezier: return makeBezier(c.control, tol);
        case CurveKind::Nurbs: {
            std::vector<double> weights = c.weights.empty() ? std::vector<double>(c.control.size(), 1.0) : c.weights;
            return makeNurbsCurve(c.degree, c.control, weights, c.knots, tol);
        }
    }
    throw GeometryError("unknown curve kind");
}

// Node parameters of a curve as the model discretizes it.
std::vector<double> curveNodes(const CurveSpec& spec, const Curve& curve) {
    if (!spec.segments && spec.kind == CurveKind::Polyline) {
        // One segment per polyline piece: nodes at its corners (arc-length parameters).
        std::vector<double> t{0.0};
        for (double b : curve.breakPoints()) t.push_back(b);
        t.push_back(1.0);
        return t;
    }
    return discretizeCurve(curve, spec.segments.value_or(1), spec.grading.value_or(1.0));
}

// Every kind but coons.
std::shared_ptr<const Surface> buildPrimitive(const SurfaceSpec& s, double tol) {
    switch (s.kind) {
        case SurfaceKind::Coons:
        case SurfaceKind::Mesh: break;
        case SurfaceKind::Plane: return makePlane(s.origin, s.u, s.v, tol);
        case SurfaceKind::Cylinder: return makeCylinder(s.center, s.axis, s.radius, s.height, s.anglesDeg, tol);
        case SurfaceKind::Cone: return makeCone(s.center, s.axis, s.coneRadius[0], s.coneRadius[1], s.height, tol);
        case SurfaceKind::Sphere: return makeSphere(s.center, s.axis, s.radius, tol);
        case SurfaceKind::Torus: return makeTorus(s.center, s.axis, s.majorRadius, s.minorRadius, tol);
        case SurfaceKind::Nurbs: {
            auto weights = s.weights;
            if (weights.empty())
                for (const auto& row : s.control) weights.emplace_back(row.size(), 1.0);
            return makeNurbsSurface(s.degree[0], s.degree[1], s.control, weights, s.knotsU, s.knotsV, tol);
        }
    }
    throw GeometryError("a Coons patch or a faceted surface is not a primitive");
}

// A faceted surface's file, relative to the model file's folder unless absolute.
std::string facetFilePath(const SurfaceSpec& s, const EvaluateOptions& options) {
    if (s.file.empty() || s.file.front() == '/') return s.file;
    if (!options.modelFolder.empty()) return options.modelFolder + "/" + s.file;
    const auto slash = options.fileName.find_last_of('/');
    return slash == std::string::npos ? s.file : options.fileName.substr(0, slash + 1) + s.file;
}

// Reads and repairs a faceted surface's file in the file's own frame, then places it: so a
// drag, which changes only the placement, re-uses the repair and the shell (options.cache).
// Welding within t after a placement of scale s is welding within t / s before it. Without a
// cache nothing of the file's frame is kept (a large import is not held twice). The readers'
// and the repair's errors name the file; the caller adds the model file and the surface's path.
void buildFacetedSurface(const SurfaceSpec& s, const EvaluateOptions& options, double tolerance,
                         EvaluatedSurface& out) {
    const MeshTransform transform = s.transform.value_or(MeshTransform{});
    const double weld = s.weldTolerance.value_or(tolerance) / transform.scale;
    const std::string path = facetFilePath(s, options);
    const RigidMotion placement = placementMotion(transform);
    const auto placeReport = [&](const RepairedFacets& repaired) {
        out.import = std::make_shared<const FacetImportReport>(
            placedFacetReport(repaired.report, placement.rotation, placement.translation, transform.scale,
                              repaired.mesh.triangles.empty()));
    };
    if (!options.cache) {
        const RepairedFacets repaired = repairFacets(readPolygonSoup(path), weld);
        out.mesh = placedShell(buildFacetShell(repaired.mesh).mesh, placement);
        placeReport(repaired);
        return;
    }
    auto placed = std::make_shared<PlacedFacets>(PlacedFacets{options.cache->repairedFile(path, weld), placement});
    out.mesh = placedShell(placed->file->shell, placement);
    placeReport(placed->file->repaired);
    out.facets = std::move(placed);
}

// Spec-level checks, so that they are refused before anything is built or allocated.
void checkCoonsSegments(const Model& model, const std::string& file) {
    for (const auto& s : model.surfaces) {
        if (s.kind != SurfaceKind::Coons || s.mesh.type != MesherKind::Structured) continue;
        for (int k = 0; k < 2; ++k) {
            const int a = curveSegmentCount(*model.findCurve(s.boundary[std::size_t(k)]));
            const int b = curveSegmentCount(*model.findCurve(s.boundary[std::size_t(k + 2)]));
            if (a != b) {
                std::ostringstream m;
                m << file << ": surfaces." << s.name << ".boundary: opposite curves \"" << s.boundary[std::size_t(k)]
                  << "\" (" << a << " segments) and \"" << s.boundary[std::size_t(k + 2)] << "\" (" << b
                  << " segments) must have equal segment counts";
                throw ModelError(m.str());
            }
        }
    }
}

const Curve* builtCurve(const Model& model, const Evaluation& ev, const std::string& name) {
    for (std::size_t i = 0; i < model.curves.size(); ++i)
        if (model.curves[i].name == name) return ev.curves[i].second.get();
    return nullptr;
}

// A Coons patch over its four curves (built in ev.curves), and how its sides run along them.
std::shared_ptr<const Surface> buildCoons(const Model& model, const SurfaceSpec& s, const Evaluation& ev,
                                          std::array<CoonsSide, 4>& coonsSides) {
    std::array<const Curve*, 4> curves{};
    for (std::size_t k = 0; k < 4; ++k) curves[k] = builtCurve(model, ev, s.boundary[k]);
    return makeCoons(curves, s.boundary, ev.tolerance, &coonsSides);
}

// A Coons side's node parameters from its curve's: reversed where the patch runs it backwards.
std::vector<double> sideNodes(std::vector<double> curveParameters, const CoonsSide& side) {
    if (side.reversed) {
        for (double& t : curveParameters) t = 1.0 - t;
        std::reverse(curveParameters.begin(), curveParameters.end());
    }
    return curveParameters;
}

bool frontal(const SurfaceSpec& s) { return s.mesh.type == MesherKind::Frontal; }

// A surface between being built and being meshed.
struct BuiltSurface {
    std::shared_ptr<const Surface> surface;     // null for a faceted surface
    std::array<CoonsSide, 4> coonsSides{};
    std::shared_ptr<const SizeField> sizeField;  // frontal surfaces
};

// The nodes of every curve a frontal surface uses, decided once for all the surfaces using it
// so that their meshes share them: the curve's own discretization (its segments) when a
// structured surface uses it too, else unit length in the finest of the users' metrics.
std::map<std::string, std::vector<double>> sharedCurveNodes(const Model& model, const Evaluation& ev,
                                                            const std::vector<BuiltSurface>& built) {
    std::map<std::string, std::vector<CurveUser>> users;
    std::map<std::string, bool> structuredUser;
    for (std::size_t i = 0; i < model.surfaces.size(); ++i) {
        const SurfaceSpec& s = model.surfaces[i];
        for (const auto& name : boundingCurves(s)) {
            if (frontal(s)) users[name].push_back({built[i].surface.get(), built[i].sizeField.get()});
            else structuredUser[name] = true;
        }
    }
    std::map<std::string, std::vector<double>> nodes;
    for (const auto& [name, list] : users) {
        const Curve* curve = builtCurve(model, ev, name);
        try {
            nodes[name] = structuredUser[name] ? curveNodes(*model.findCurve(name), *curve)
                                               : metricCurveNodes({name, curve, {}}, list, ev.tolerance);
        } catch (const Error& e) {
            throw ModelError("curves." + name + ": " + e.what());
        }
    }
    return nodes;
}

std::shared_ptr<const SizeField> buildSizeField(const Model& model, const SurfaceSpec& s, const Evaluation& ev) {
    std::vector<const Curve*> attractorCurves;
    for (const auto& a : s.mesh.size.curves) attractorCurves.push_back(builtCurve(model, ev, a.curve));
    return std::make_shared<const SizeField>(s.mesh.size, attractorCurves);
}

// Meshes a built surface: transfinite from its sides, or frontal with the shared curve nodes.
void meshSurface(const Model& model, const SurfaceSpec& s, const BuiltSurface& b, const Evaluation& ev,
                 const std::map<std::string, std::vector<double>>& nodes, const EvaluateOptions& options,
                 EvaluatedSurface& out) {
    if (!frontal(s)) {
        SideParameters sides;
        if (s.kind == SurfaceKind::Coons) {
            std::array<std::vector<double>, 4> params;
            for (std::size_t k = 0; k < 4; ++k) {
                const Curve* curve = builtCurve(model, ev, s.boundary[k]);
                params[k] = sideNodes(curveNodes(*model.findCurve(s.boundary[k]), *curve), b.coonsSides[k]);
            }
            sides.bottom = params[0];
            sides.right = params[1];
            sides.top = params[2];
            sides.left = params[3];
        } else {
            sides = SideParameters::uniform(s.segments[0], s.segments[1]);
        }
        out.mesh = meshStructured(*out.surface, sides, ev.tolerance);
        return;
    }
    auto frontalCurve = [&](const std::string& name) {
        return FrontalCurve{name, builtCurve(model, ev, name), nodes.at(name)};
    };
    FrontalSurfaceInput input;
    input.surface = out.surface.get();
    input.size = b.sizeField.get();
    input.tolerance = ev.tolerance;
    if (s.kind == SurfaceKind::Coons && !(s.trim && !s.trim->outer.empty()))
        for (std::size_t k = 0; k < 4; ++k) input.sides[k] = sideNodes(nodes.at(s.boundary[k]), b.coonsSides[k]);
    if (s.trim) {
        for (const auto& name : s.trim->outer) input.outer.push_back(frontalCurve(name));
        for (const auto& hole : s.trim->holes) {
            input.holes.emplace_back();
            for (const auto& name : hole) input.holes.back().push_back(frontalCurve(name));
        }
        for (const auto& name : s.trim->cracks) input.cracks.push_back(frontalCurve(name));
    }
    input.adaptivePasses = s.mesh.passes;
    input.mesher.maxNodes = std::size_t(std::max(1.0, options.maxFaces));
    FrontalSurfaceReport report;
    out.mesh = meshFrontalSurface(input, &report);
    out.sizeField = b.sizeField;
    out.frontal = std::move(report);
}

// What an apply function needs besides its spec: the evaluation it edits and how to name
// itself in a message.
struct OperationRun {
    Evaluation& ev;
    std::size_t index;
    std::string path;  // operations[index]
    std::string file;
    EvaluationCache* cache = nullptr;

    ModelError fail(const std::string& where, const std::string& what) const {
        return ModelError(file + ": " + where + ": " + what);
    }
};

// Removal and attributes act on the region holding the face nearest to `near`.
Region& regionNear(const std::string& surface, const Vec3& near, const OperationRun& run) {
    EvaluatedSurface* target = run.ev.findSurface(surface);
    double distance = 0.0;
    const auto f = target->mesh.nearestFace(near, &distance);
    if (!f.is_valid()) throw run.fail(run.path + ".surface", "surface \"" + surface + "\" has no faces (an earlier operation left none): remove or move that operation");
    return target->mesh.regions().at(std::size_t(target->mesh.faceRegion(f)));
}

OperationResult apply(const RemoveRegionSpec& op, OperationRun& run) {
    regionNear(op.surface, op.near, run).removed = true;
    return {};
}

OperationResult apply(const KeepRegionSpec& op, OperationRun& run) {
    const Region& kept = regionNear(op.surface, op.near, run);
    for (Region& r : run.ev.findSurface(op.surface)->mesh.regions()) r.removed = r.id != kept.id;
    return {};
}

OperationResult apply(const SetAttributesSpec& op, OperationRun& run) {
    Region& region = regionNear(op.surface, op.near, run);
    if (op.attributes.material) region.attributes.material = op.attributes.material;
    if (op.attributes.thickness) region.attributes.thickness = op.attributes.thickness;
    if (op.attributes.offset) region.attributes.offset = op.attributes.offset;
    if (op.attributes.wetted) region.attributes.wetted = op.attributes.wetted;
    return {};
}

OperationResult apply(const RemeshSpec& op, OperationRun& run) {
    EvaluatedSurface* target = run.ev.findSurface(op.surface);
    if (!target->surface) throw run.fail(run.path + ".surface", "surface \"" + op.surface + "\" is faceted: it has no (u,v) to mesh in");
    if (target->extrudedBy)
        throw run.fail(run.path + ".surface", "surface \"" + op.surface + "\" was extruded by operations[" +
                                                  std::to_string(*target->extrudedBy) + "]: its mesh is off the surface there");
    const auto seed = target->mesh.nearestFace(op.near);
    if (!seed.is_valid()) throw run.fail(run.path + ".surface", "surface \"" + op.surface + "\" has no faces (an earlier operation left none): remove or move that operation");
    std::vector<const Curve*> attractorCurves;
    for (const auto& a : op.size.curves)
        for (const auto& [name, curve] : run.ev.curves)
            if (name == a.curve) attractorCurves.push_back(curve.get());
    const SizeField size(op.size, attractorCurves);
    OperationResult result;
    result.remesh = remeshRegion(target->mesh, seed, *target->surface, size, op.passes);
    return result;
}

// Two faceted surfaces imprinted on each other (mesh_boolean's imprint), every live face
// included (removed regions stay removed); each region classified against the other mesh.
// Both meshes are replaced only when everything succeeded.
OperationResult intersectFaceted(EvaluatedSurface& a, EvaluatedSurface& b) {
    std::vector<int> regionA, regionB;
    const FacetMesh fa = keptFacets(a.mesh, &regionA, true), fb = keptFacets(b.mesh, &regionB, true);
    const ImprintedPair pair = imprintMeshes(fa, fb);
    ShellMesh newA = reimprintedFacetShell(a.mesh, pair.a, pair.sourceA, regionA, pair.curveEdges);
    ShellMesh newB = reimprintedFacetShell(b.mesh, pair.b, pair.sourceB, regionB, pair.curveEdges);
    FacetIntersectOutcome out;
    out.curves = pair.curveCount;
    out.splitTrianglesA = pair.splitTrianglesA;
    out.splitTrianglesB = pair.splitTrianglesB;
    out.times = pair.times;
    auto sides = [](const ShellMesh& mesh, const FacetMesh& imprinted, const std::vector<Coincidence>& coincident,
                    const FacetMesh& other) {
        MeshRegions regions;
        regions.regionCount = int(mesh.regions().size());
        for (std::size_t t = 0; t < imprinted.triangles.size(); ++t)
            regions.regionOfTriangle.push_back(mesh.faceRegion(mesh.mesh().face_handle(int(t))));
        return classifyRegions(imprinted, regions, coincident, other);
    };
    out.sideA = sides(newA, pair.a, pair.coincidentA, fb);
    out.sideB = sides(newB, pair.b, pair.coincidentB, fa);
    if (pair.curveCount == 0)
        out.warnings.push_back("surfaces \"" + a.name + "\" and \"" + b.name + "\" do not intersect: no curve");
    a.mesh = std::move(newA);
    b.mesh = std::move(newB);
    OperationResult result;
    result.facetIntersect = std::move(out);
    return result;
}

// A faceted x exact intersection as the report takes it, in the operation's order of a and b:
// the curves, band quality and timings as an exact intersection's, the regions' sides as a
// faceted one's.
void mixedIntoResult(MixedIntersectOutcome mixed, bool facetedIsA, OperationResult& result) {
    IntersectOutcome& x = mixed.intersect;
    FacetIntersectOutcome sides;
    sides.curves = int(x.curves.size());
    sides.splitTrianglesA = x.facesChangedA;
    sides.splitTrianglesB = x.facesChangedB;
    sides.sideA = std::move(mixed.sideFaceted);
    sides.sideB = std::move(mixed.sideExact);
    sides.times.intersect = mixed.imprintSeconds + mixed.newtonSeconds;
    sides.times.retriangulate = mixed.facetSeconds;
    sides.warnings = x.warnings;
    if (!facetedIsA) {
        for (auto& c : x.curves) std::swap(c.uvA, c.uvB);
        std::swap(x.facesChangedA, x.facesChangedB);
        std::swap(x.regionsA, x.regionsB);
        std::swap(sides.splitTrianglesA, sides.splitTrianglesB);
        std::swap(sides.sideA, sides.sideB);
    }
    result.intersect = std::move(x);
    result.facetIntersect = std::move(sides);
}

OperationResult apply(const IntersectSpec& op, OperationRun& run) {
    EvaluatedSurface* a = run.ev.findSurface(op.surfaces[0]);
    EvaluatedSurface* b = run.ev.findSurface(op.surfaces[1]);
    for (const EvaluatedSurface* s : {a, b}) {
        if (s->extrudedBy)
            throw run.fail(run.path, "surface \"" + s->name + "\" was extruded by operations[" +
                                         std::to_string(*s->extrudedBy) +
                                         "]: its mesh is no longer on its surface and cannot be intersected (intersect before extruding)");
    }
    if (!a->surface && !b->surface) return intersectFaceted(*a, *b);
    IntersectParameters parameters;
    parameters.tolerance = run.ev.tolerance;
    parameters.spacing = op.spacing.value_or(1.0);
    parameters.smooth = op.smooth.value_or(true);
    OperationResult result;
    if (!a->surface || !b->surface) {
        // Both meshes are replaced only when everything succeeded (intersect_mixed.h).
        EvaluatedSurface& faceted = a->surface ? *b : *a;
        EvaluatedSurface& exact = a->surface ? *a : *b;
        MixedIntersectOutcome mixed;
        try {
            mixed = intersectFacetedWithExact(faceted.name, faceted.mesh, exact.name, *exact.surface, exact.mesh, parameters);
        } catch (const Error& e) {
            throw run.fail(run.path, e.what());
        }
        mixedIntoResult(std::move(mixed), a == &faceted, result);
        return result;
    }
    // Both meshes are edited behind checkpoints: a failure restores them exactly.
    result.intersect = intersectSurfaces(a->name, *a->surface, a->mesh, b->name, *b->surface, b->mesh, parameters);
    return result;
}

OperationResult apply(const ExtrudeSpec& op, OperationRun& run) {
    EvaluatedSurface* target = run.ev.findSurface(op.surface);
    ExtrudeProfile profile;
    profile.points = op.profilePoints;
    profile.stroke = op.profileStroke;
    if (op.profileCamera)
        profile.camera = op.profileCamera;
    ExtrudeOptions options;
    options.tolerance = run.ev.tolerance;
    options.targetLength = op.edgeLength.value_or(0.0);
    OperationResult result;
    try {
        // extrude() edits the mesh in place and restores it exactly on failure.
        result.extrude = extrude(target->mesh, target->surface.get(), op.base, profile, op.direction, options);
    } catch (const ExtrudeError& e) {
        throw run.fail(run.path, "extrude on surface \"" + op.surface + "\": " + e.what());
    }
    if (!target->extrudedBy) target->extrudedBy = run.index;
    return result;
}

// The edges between a triangle that came from one operand and one from the other: where the
// result crosses the curves, which become its trimming edges (the pieces its regions). Each
// edge u-v of a triangle is compared with the other triangles at u (found through a counting
// sort of the corners: linear, no hashing); an edge shared by several triangles is a seam when
// not all of them come from the same operand.
std::vector<std::array<int, 2>> sourceSeams(const BooleanResult& r) {
    const auto& triangles = r.mesh.triangles;
    std::vector<int> first(r.mesh.points.size() + 1, 0);
    for (const auto& tri : triangles)
        for (int v : tri) ++first[std::size_t(v) + 1];
    for (std::size_t i = 1; i < first.size(); ++i) first[i] += first[i - 1];
    std::vector<int> around(std::size_t(first.back()));
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (int v : triangles[t]) around[std::size_t(fill[std::size_t(v)]++)] = int(t);
    // A seam's two ends are points of triangles of both operands: only the curves' points are,
    // so every other edge is passed over without looking around its ends.
    std::vector<std::uint8_t> sides(r.mesh.points.size(), 0);
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (int v : triangles[t]) sides[std::size_t(v)] |= r.source[t] == MeshSource::A ? 1 : 2;
    std::vector<std::array<int, 2>> seams;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const int u = triangles[t][std::size_t(k)], v = triangles[t][std::size_t((k + 1) % 3)];
            if (sides[std::size_t(u)] != 3 || sides[std::size_t(v)] != 3) continue;
            for (int i = first[std::size_t(u)]; i < first[std::size_t(u) + 1]; ++i) {
                const auto s = std::size_t(around[std::size_t(i)]);
                const auto& other = triangles[s];
                if (s <= t || r.source[s] == r.source[t]) continue;  // each pair once
                if (other[0] == v || other[1] == v || other[2] == v) seams.push_back({std::min(u, v), std::max(u, v)});
            }
        }
    }
    return seams;
}

OperationResult apply(const BooleanSpec& op, OperationRun& run) {
    const EvaluatedSurface* a = run.ev.findSurface(op.surfaces[0]);
    const EvaluatedSurface* b = run.ev.findSurface(op.surfaces[1]);
    if (!a || !b) throw run.fail(run.path + ".surfaces", "surface \"" + (a ? op.surfaces[1] : op.surfaces[0]) + "\" does not exist yet");
    if (run.ev.findSurface(op.result)) throw run.fail(run.path + ".result", "surface \"" + op.result + "\" already exists");
    const FacetMesh keptA = keptFacets(a->mesh), keptB = keptFacets(b->mesh);
    const std::array<std::string, 2> names{"\"" + op.surfaces[0] + "\"", "\"" + op.surfaces[1] + "\""};
    BooleanResult r = run.cache ? run.cache->boolean(op.result, op.operation, keptA, keptB, a->facets.get(),
                                                     b->facets.get(), names)
                                : booleanMeshes(keptA, keptB, op.operation, names);
    const std::vector<std::array<int, 2>> seams = sourceSeams(r);
    FacetShellOptions options;
    options.trimmingEdges = &seams;
    EvaluatedSurface out;
    out.name = op.result;
    out.mesh = buildFacetShell(r.mesh, options).mesh;
    run.ev.surfaces.push_back(std::move(out));
    OperationResult result;
    r.mesh = {};
    r.source.clear();
    r.sourceTriangle.clear();
    result.boolean = std::move(r);
    return result;
}

}  // namespace

void checkFaceLimit(const Model& model, const EvaluateOptions& options) {
    const double faces = estimatedFaceCount(model);
    if (faces > options.maxFaces) {
        std::ostringstream m;
        m.precision(6);
        m << options.fileName << ": surfaces: the structured meshes would have " << faces
          << " faces, more than the limit of " << options.maxFaces << " (--max-faces); reduce the segment counts";
        throw ModelError(m.str());
    }
}

Evaluation evaluateModel(const Model& model, const EvaluateOptions& options) {
    const auto t0 = SteadyClock::now();
    const std::string& file = options.fileName;
    checkCoonsSegments(model, file);
    checkFaceLimit(model, options);

    // Every module's error below is shellforge::Error: each gets the file and the JSON path.
    Evaluation ev;
    ev.tolerance = modelTolerance(model);
    for (const auto& c : model.curves) {
        try {
            ev.curves.emplace_back(c.name, buildCurve(c, ev.tolerance));
        } catch (const Error& e) {
            throw ModelError(file + ": curves." + c.name + ": " + e.what());
        }
    }
    // Every exact surface first: a curve shared by frontal surfaces gets its nodes from all of
    // their metrics before any of them is meshed.
    std::vector<BuiltSurface> built(model.surfaces.size());
    for (std::size_t i = 0; i < model.surfaces.size(); ++i) {
        const SurfaceSpec& s = model.surfaces[i];
        try {
            if (s.kind == SurfaceKind::Coons) built[i].surface = buildCoons(model, s, ev, built[i].coonsSides);
            else if (s.kind != SurfaceKind::Mesh) built[i].surface = buildPrimitive(s, ev.tolerance);
            if (frontal(s)) built[i].sizeField = buildSizeField(model, s, ev);
        } catch (const Error& e) {
            throw ModelError(file + ": surfaces." + s.name + ": " + e.what());
        }
    }
    std::map<std::string, std::vector<double>> nodes;
    try {
        nodes = sharedCurveNodes(model, ev, built);
    } catch (const Error& e) {
        throw ModelError(file + ": " + e.what());
    }
    for (std::size_t i = 0; i < model.surfaces.size(); ++i) {
        const SurfaceSpec& s = model.surfaces[i];
        if (!options.meshOnly.empty() && s.name != options.meshOnly) continue;
        EvaluatedSurface out;
        out.name = s.name;
        out.surface = built[i].surface;
        try {
            if (s.kind == SurfaceKind::Mesh) buildFacetedSurface(s, options, ev.tolerance, out);
            else meshSurface(model, s, built[i], ev, nodes, options, out);
        } catch (const Error& e) {
            throw ModelError(file + ": surfaces." + s.name + ": " + e.what());
        }
        ev.surfaces.push_back(std::move(out));
    }
    ev.meshSeconds = secondsSince(t0);

    for (std::size_t i = 0; i < model.operations.size(); ++i) applyOperation(model, i, ev, file, options.cache);
    return ev;
}

void applyOperation(const Model& model, std::size_t index, Evaluation& ev, const std::string& file,
                    EvaluationCache* cache) {
    OperationRun run{ev, index, "operations[" + std::to_string(index) + "]", file, cache};
    const auto start = SteadyClock::now();
    OperationResult result;
    try {
        result = std::visit([&](const auto& op) { return apply(op, run); }, model.operations.at(index));
    } catch (const ModelError&) {
        throw;  // names the file and the operation already
    } catch (const Error& e) {
        throw run.fail(run.path, e.what());
    }
    result.seconds = secondsSince(start);
    ev.operations.push_back(std::move(result));
}

QualityStats surfaceQuality(const ShellMesh& mesh) {
    std::vector<double> alphas;
    alphas.reserve(mesh.mesh().n_faces());
    for (auto f : mesh.mesh().faces())
        if (!mesh.regions()[std::size_t(mesh.faceRegion(f))].removed) alphas.push_back(mesh.faceAlpha(f));
    return qualityStats(alphas);
}

FaceCounts faceCounts(const ShellMesh& mesh) {
    FaceCounts counts;
    counts.regionFaces.assign(mesh.regions().size(), 0);
    counts.regionArea.assign(mesh.regions().size(), 0.0);
    for (auto f : mesh.mesh().faces()) {
        const auto r = std::size_t(mesh.faceRegion(f));
        ++counts.regionFaces[r];
        counts.regionArea[r] += mesh.faceArea(f);
    }
    // Region by region, in the order the report has always summed them (its areas stay exact).
    for (const auto& r : mesh.regions()) {
        const auto i = std::size_t(r.id);
        if (r.removed) {
            counts.removed += counts.regionFaces[i];
        } else {
            counts.kept += counts.regionFaces[i];
            counts.keptArea += counts.regionArea[i];
        }
    }
    return counts;
}

std::vector<std::string> operationWarnings(const Evaluation& ev, std::size_t first) {
    std::vector<std::string> out;
    for (std::size_t i = first; i < ev.operations.size(); ++i) {
        const OperationResult& r = ev.operations[i];
        const std::vector<std::string>* warnings = r.intersect ? &r.intersect->warnings
                                                   : r.facetIntersect ? &r.facetIntersect->warnings
                                                   : r.boolean ? &r.boolean->warnings
                                                   : r.remesh ? &r.remesh->warnings
                                                               : nullptr;
        if (warnings)
            for (const auto& w : *warnings) out.push_back("operations[" + std::to_string(i) + "]: " + w);
    }
    return out;
}

std::vector<std::string> importWarnings(const Evaluation& ev) {
    std::vector<std::string> out;
    for (const auto& s : ev.surfaces)
        if (s.import)
            for (const auto& w : s.import->warnings) out.push_back("surfaces." + s.name + ": " + w);
    return out;
}

namespace detail {

PointBuckets::PointBuckets(double mergeDistance)
    : m_distance(mergeDistance), m_cell(std::max(mergeDistance, 1e-300) * 4.0) {}

PointBuckets::Key PointBuckets::keyOf(const Vec3& p) const {
    return Key{(long long)std::floor(p.x() / m_cell), (long long)std::floor(p.y() / m_cell),
               (long long)std::floor(p.z() / m_cell)};
}

void PointBuckets::insert(const Vec3& p, int id, int owner) { m_buckets[keyOf(p)].emplace_back(id, owner); }

namespace {

// Numbers one surface's vertices as they are met: a vertex on a boundary or trimming edge takes
// a node of an earlier surface within the merge distance, if there is one.
class SurfaceNumbering {
public:
    SurfaceNumbering(const ShellMesh& mesh, int surfaceNumber, FlatSurfaces& out, PointBuckets& buckets)
        : m_mesh(mesh), m_number(surfaceNumber), m_out(out), m_buckets(buckets),
          m_node(mesh.mesh().n_vertices(), -1) {}

    int node(TriMesh::VertexHandle v) {
        int& n = m_node[std::size_t(v.idx())];
        if (n >= 0) return n;
        const Vec3 p = m_mesh.position(v);
        bool onCurve = false;
        for (auto e : m_mesh.mesh().ve_range(v))
            onCurve = onCurve || (m_mesh.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming));
        if (onCurve) n = m_buckets.find(p, m_number, [&](int id) { return m_out.nodes[std::size_t(id)]; });
        if (n < 0) {
            n = int(m_out.nodes.size());
            m_out.nodes.push_back(p);
            if (onCurve) m_buckets.insert(p, n, m_number);
        }
        return n;
    }
    std::vector<int> take() { return std::move(m_node); }

private:
    const ShellMesh& m_mesh;
    int m_number;
    FlatSurfaces& m_out;
    PointBuckets& m_buckets;
    std::vector<int> m_node;
};

}  // namespace

FlatSurfaces flattenKeptFaces(const Evaluation& ev, const std::vector<std::string>& names, double mergeDistance) {
    FlatSurfaces out;
    out.vertexNode.resize(ev.surfaces.size());
    PointBuckets buckets(mergeDistance);
    int surfaceNumber = 0;
    for (std::size_t si = 0; si < ev.surfaces.size(); ++si) {
        const EvaluatedSurface& s = ev.surfaces[si];
        if (!names.empty() && std::find(names.begin(), names.end(), s.name) == names.end()) continue;
        const TriMesh& m = s.mesh.mesh();
        const auto& regions = s.mesh.regions();
        std::vector<int> groupOfRegion(regions.size(), -1);
        for (std::size_t r = 0; r < regions.size(); ++r) {
            if (regions[r].removed) continue;
            groupOfRegion[r] = int(out.groups.size());
            out.groups.push_back({int(si), int(r), s.name + "_r" + std::to_string(regions[r].id)});
        }
        SurfaceNumbering numbering(s.mesh, surfaceNumber, out, buckets);
        for (auto f : m.faces()) {
            const int region = s.mesh.faceRegion(f);
            if (regions[std::size_t(region)].removed) continue;
            for (auto v : m.fv_range(f)) numbering.node(v);
            out.faces.push_back({int(si), f.idx(), groupOfRegion[std::size_t(region)]});
        }
        out.vertexNode[si] = numbering.take();
        ++surfaceNumber;
    }
    return out;
}

}  // namespace detail

IndexedMesh flattenSurfaces(const Evaluation& ev, const std::vector<std::string>& names, double mergeDistance) {
    const detail::FlatSurfaces flat = detail::flattenKeptFaces(ev, names, mergeDistance);
    IndexedMesh out;
    out.nodes = flat.nodes;
    for (const detail::FlatGroup& g : flat.groups) {
        const RegionAttributes& a = ev.surfaces[std::size_t(g.surface)].mesh.regions()[std::size_t(g.region)].attributes;
        out.groups.push_back({g.name, a.material, a.thickness});
    }
    out.triangles.reserve(flat.faces.size());
    for (const detail::FlatFace& face : flat.faces) {
        const ShellMesh& mesh = ev.surfaces[std::size_t(face.surface)].mesh;
        const auto f = mesh.mesh().face_handle(face.face);
        const std::vector<int>& node = flat.vertexNode[std::size_t(face.surface)];
        std::array<int, 3> tri{};
        int k = 0;
        for (auto v : mesh.mesh().fv_range(f)) tri[std::size_t(k++)] = node[std::size_t(v.idx())];
        out.triangles.push_back(tri);
        out.triangleGroup.push_back(face.group);
        out.triangleQuality.push_back(mesh.faceAlpha(f));
    }
    return out;
}

}  // namespace shellforge
