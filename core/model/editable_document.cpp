#include "model/editable_document.h"

#include <cstdio>
#include <filesystem>

#include <algorithm>
#include <set>

#include "geometry/surface.h"
#include "io/mesh_io.h"
#include "mesh/quality.h"
#include "mesh/structured_mesh.h"

namespace shellforge {

namespace {

// The surfaces whose meshes an operation changes: those it involves, but for a Boolean only its
// result (its operands are only read). Their stages keep copies after it and get new versions.
std::vector<std::string> changedSurfaces(const OperationSpec& op) {
    if (const auto* boolean = std::get_if<BooleanSpec>(&op)) return {boolean->result};
    return involvedSurfaces(op);
}

bool changes(const OperationSpec& op, const std::string& surface) {
    const auto names = changedSurfaces(op);
    return std::find(names.begin(), names.end(), surface) != names.end();
}

bool usesCurve(const SurfaceSpec& s, const std::string& curve) {
    const auto names = curvesUsedBy(s);
    return std::find(names.begin(), names.end(), curve) != names.end();
}

// Frontal surfaces share the nodes of a bounding curve, decided from all their metrics: a change
// to one re-meshes the others on that curve.
bool sharesNodes(const SurfaceSpec& a, const SurfaceSpec& b) {
    if (a.name == b.name || a.mesh.type != MesherKind::Frontal || b.mesh.type != MesherKind::Frontal) return false;
    const auto curves = boundingCurves(b);
    for (const auto& c : boundingCurves(a))
        if (std::find(curves.begin(), curves.end(), c) != curves.end()) return true;
    return false;
}

}  // namespace

// --- EditableDocument ---------------------------------------------------------------------

EditableDocument::EditableDocument() = default;

EditableDocument::EditableDocument(Model model, EvaluateOptions options)
    : m_options(std::move(options)) {
    setModel(std::move(model));
}

void EditableDocument::setModel(Model model) {
    m_model = std::move(model);
    m_curveStages.clear();
    m_surfaceStages.clear();
    m_operationStages.assign(m_model.operations.size(), {});
    m_stageTolerance = 0.0;
    m_good.reset();
    m_goodVersions.clear();
    m_partial.reset();
    m_error.clear();
    touched();
}

void EditableDocument::replaceModel(const Model& model) {
    const Model old = m_model;
    m_model = model;
    touched();

    // Operations first: the list decides which operation stages survive at all.
    std::size_t keep = 0;
    while (keep < old.operations.size() && keep < m_model.operations.size() &&
           old.operations[keep] == m_model.operations[keep])
        ++keep;
    // What the dropped or changed operations did to their surfaces is no longer the
    // surfaces' state: new versions, so the last good evaluation's meshes are not reused.
    for (std::size_t i = keep; i < old.operations.size(); ++i) forgetResultsOf(old.operations[i]);
    m_operationStages.resize(m_model.operations.size());
    invalidateOperationsFrom(keep);

    std::set<std::string> names;
    for (const auto& c : m_model.curves) {
        names.insert(c.name);
        const CurveSpec* before = old.findCurve(c.name);
        if (!before || *before != c) invalidateCurve(c.name);
    }
    std::erase_if(m_curveStages, [&](const auto& entry) { return !names.count(entry.first); });
    names.clear();
    for (const auto& s : m_model.surfaces) {
        names.insert(s.name);
        const SurfaceSpec* before = old.findSurface(s.name);
        if (!before || *before != s) invalidateSurface(s.name);
    }
    std::erase_if(m_surfaceStages, [&](const auto& entry) { return !names.count(entry.first); });
}

namespace {

std::string folderOf(const std::string& path) {
    return std::filesystem::absolute(std::filesystem::path(path)).parent_path().lexically_normal().string();
}

// The model with each relative faceted file rewritten from folder `from` to folder `to`.
void rebaseFacetFiles(Model& model, const std::string& from, const std::string& to) {
    namespace fs = std::filesystem;
    if (from.empty() || to.empty() || from == to) return;
    for (SurfaceSpec& s : model.surfaces) {
        if (s.kind != SurfaceKind::Mesh || s.file.empty() || fs::path(s.file).is_absolute()) continue;
        const fs::path target = (fs::path(from) / s.file).lexically_normal();
        const fs::path relative = target.lexically_relative(to);
        s.file = relative.empty() ? target.string() : relative.string();
    }
}

}  // namespace

void EditableDocument::open(const std::string& path) {
    Model model = readModelFile(path);
    const auto slash = path.find_last_of('/');
    m_options.fileName = slash == std::string::npos ? path : path.substr(slash + 1);
    setModel(std::move(model));
    m_options.modelFolder = folderOf(path);
}

void EditableDocument::save(const std::string& path) const {
    Model written = m_model;
    rebaseFacetFiles(written, m_options.modelFolder, folderOf(path));
    writeFileAtomically(path, writeModelJson(written));
}


void EditableDocument::fail(const std::string& path, const std::string& what) const {
    throw ModelError(m_options.fileName + ": " + path + ": " + what);
}

void EditableDocument::touched() {
    ++m_revision;
    m_dirty = true;
}

CurveSpec* EditableDocument::curveSpec(const std::string& name) {
    for (auto& c : m_model.curves)
        if (c.name == name) return &c;
    fail("curves." + name, "no such curve");
}

SurfaceSpec* EditableDocument::surfaceSpec(const std::string& name) {
    for (auto& s : m_model.surfaces)
        if (s.name == name) return &s;
    fail("surfaces." + name, "no such surface");
}

void EditableDocument::invalidateCurve(const std::string& name) {
    m_curveStages[name].valid = false;
    for (const auto& s : m_model.surfaces)
        if (usesCurve(s, name)) invalidateSurface(s.name);
}

void EditableDocument::invalidateSurface(const std::string& name) {
    std::vector<std::string> names{name};
    if (const SurfaceSpec* spec = m_model.findSurface(name))
        for (const auto& other : m_model.surfaces)
            if (sharesNodes(*spec, other)) names.push_back(other.name);
    for (const auto& n : names) {
        m_surfaceStages[n].valid = false;
        for (std::size_t i = 0; i < m_model.operations.size(); ++i) {
            if (involves(m_model.operations[i], n)) {
                invalidateOperationsFrom(i);
                break;
            }
        }
    }
}

void EditableDocument::invalidateOperationsFrom(std::size_t index) {
    for (std::size_t i = index; i < m_operationStages.size(); ++i) m_operationStages[i] = {};
    for (std::size_t i = index; i < m_model.operations.size(); ++i) forgetResultsOf(m_model.operations[i]);
}

void EditableDocument::forgetResultsOf(const OperationSpec& op) {
    for (const auto& name : changedSurfaces(op)) m_surfaceVersion[name] = m_nextVersion++;
}

bool EditableDocument::invalidatePreviews() {
    for (std::size_t i = 0; i < m_operationStages.size(); ++i) {
        if (!m_operationStages[i].preview) continue;
        invalidateOperationsFrom(i);
        return true;
    }
    return false;
}

bool EditableDocument::endDrag() {
    m_dragging = false;
    if (!invalidatePreviews()) return false;
    touched();
    return true;
}

void EditableDocument::invalidateAll() {
    for (auto& [name, stage] : m_curveStages) stage.valid = false;
    for (auto& [name, stage] : m_surfaceStages) stage.valid = false;
    invalidateOperationsFrom(0);
}

void EditableDocument::replaceCurveSpec(const CurveSpec& spec) {
    CurveSpec* c = curveSpec(spec.name);
    if (*c == spec) return;
    *c = spec;
    touched();
    invalidateCurve(spec.name);
}

void EditableDocument::replaceSurfaceSpec(const SurfaceSpec& spec) {
    SurfaceSpec* s = surfaceSpec(spec.name);
    if (*s == spec) return;
    *s = spec;
    touched();
    invalidateSurface(spec.name);
}

void EditableDocument::replaceRemeshSizeSpec(std::size_t index, const SizeFieldSpec& size) {
    if (index >= m_model.operations.size()) return;
    auto* remesh = std::get_if<RemeshSpec>(&m_model.operations[index]);
    if (!remesh || remesh->size == size) return;
    invalidateOperationsFrom(index);
    remesh->size = size;
    touched();
}

// --- edits --------------------------------------------------------------------------------
// Each builds the edited spec, has the reader's checks pass on it (checkedCurve, ...) and only
// then puts it in the model, so a refused edit changes nothing.

void EditableDocument::setCurvePoint(const std::string& curve, const std::string& key, int index,
                                     const Vec3& p) {
    CurveSpec c = *curveSpec(curve);
    const std::string path = "curves." + curve + "." + key;
    if (!hasCurvePointField(c.kind, key))
        fail(path, "a " + std::string(kindName(c.kind)) + " curve has no point field \"" + key + "\"");
    const std::size_t count = key == "points" ? c.points.size() : key == "control" ? c.control.size() : 1;
    if (index < 0 || std::size_t(index) >= count)
        fail(path + "[" + std::to_string(index) + "]", "no such point (the curve has " + std::to_string(count) + ")");
    setCurvePointField(c, key, index, p);
    replaceCurveSpec(checkedCurve(c, m_options.fileName));
}

void EditableDocument::setCurveSegments(const std::string& curve, int segments) {
    CurveSpec c = *curveSpec(curve);
    c.segments = segments;
    replaceCurveSpec(checkedCurve(c, m_options.fileName));
}

void EditableDocument::setSurfaceParameter(const std::string& surface, const std::string& key,
                                           double value) {
    SurfaceSpec s = *surfaceSpec(surface);
    const SurfaceKind k = s.kind;
    const bool cone = k == SurfaceKind::Cone, torus = k == SurfaceKind::Torus;
    if (key == "radius" && (k == SurfaceKind::Cylinder || k == SurfaceKind::Sphere))
        s.radius = value;
    else if (key == "height" && (k == SurfaceKind::Cylinder || cone))
        s.height = value;
    else if (key == "radius_base" && cone)
        s.coneRadius[0] = value;
    else if (key == "radius_top" && cone)
        s.coneRadius[1] = value;
    else if (key == "major_radius" && torus)
        s.majorRadius = value;
    else if (key == "minor_radius" && torus)
        s.minorRadius = value;
    else if (key == "scale" && k == SurfaceKind::Mesh)
        s.meshTransform().scale = value;
    else if (key == "rotate_deg" && k == SurfaceKind::Mesh)
        s.meshTransform().rotateDeg = value;
    else if (key == "weld_tolerance" && k == SurfaceKind::Mesh)
        s.weldTolerance = value;
    else
        fail("surfaces." + surface + "." + key, "a " + std::string(kindName(k)) + " surface has no parameter \"" + key + "\"");
    replaceSurfaceSpec(checkedSurface(s, m_model, m_options.fileName));
}

void EditableDocument::setSurfaceVector(const std::string& surface, const std::string& key,
                                        const Vec3& value) {
    SurfaceSpec s = *surfaceSpec(surface);
    const SurfaceKind k = s.kind;
    const bool revolved = k == SurfaceKind::Cylinder || k == SurfaceKind::Cone || k == SurfaceKind::Sphere ||
                          k == SurfaceKind::Torus;
    const bool plane = k == SurfaceKind::Plane;
    if (key == "center" && revolved)
        s.center = value;
    else if (key == "axis" && revolved)
        s.axis = value;
    else if (key == "origin" && plane)
        s.origin = value;
    else if (key == "u" && plane)
        s.u = value;
    else if (key == "v" && plane)
        s.v = value;
    else if (key == "translate" && k == SurfaceKind::Mesh)
        s.meshTransform().translate = value;
    else if (key == "rotate_axis" && k == SurfaceKind::Mesh)
        s.meshTransform().rotateAxis = value;
    else if (key == "rotate_center" && k == SurfaceKind::Mesh)
        s.meshTransform().rotateCenter = value;
    else
        fail("surfaces." + surface + "." + key, "a " + std::string(kindName(k)) + " surface has no point field \"" + key + "\"");
    replaceSurfaceSpec(checkedSurface(s, m_model, m_options.fileName));
}

void EditableDocument::setSurfaceSegments(const std::string& surface, int nu, int nv) {
    SurfaceSpec s = *surfaceSpec(surface);
    if (s.kind == SurfaceKind::Coons)
        fail("surfaces." + surface + ".segments", "a Coons patch takes its segments from its curves");
    if (s.kind == SurfaceKind::Mesh)
        fail("surfaces." + surface + ".segments", "a faceted surface has the faces of its file");
    if (s.mesh.type == MesherKind::Frontal)
        fail("surfaces." + surface + ".segments", "a frontal mesh takes its element sizes from mesh.size, not segments");
    s.segments = {nu, nv};
    replaceSurfaceSpec(checkedSurface(s, m_model, m_options.fileName));
}

const EvaluatedSurface* EditableDocument::meshedSurface(const std::string& name) const {
    if (auto it = m_surfaceStages.find(name); it != m_surfaceStages.end() && it->second.valid)
        return &it->second.surface;
    return m_good ? m_good->findSurface(name) : nullptr;
}

void EditableDocument::refuseFaceted(const SurfaceSpec& s) const {
    if (s.kind != SurfaceKind::Mesh) return;
    // The reader's own words: a faceted surface with a "mesh" key, checked as a file would be.
    SurfaceSpec probe = s;
    probe.mesh.type = MesherKind::Frontal;
    probe.mesh.size = SizeFieldSpec{};
    probe.mesh.size.defaultSize = 1.0;
    checkedSurface(probe, m_model, m_options.fileName);
    fail("surfaces." + s.name + ".mesh", "a faceted surface (type mesh) has the faces of its file: it is not meshed again");
}

void EditableDocument::setSurfaceMesher(const std::string& surface, MesherKind kind) {
    SurfaceSpec s = *surfaceSpec(surface);
    refuseFaceted(s);
    if (s.mesh.type == kind) return;
    const std::string path = "surfaces." + surface + ".mesh";
    const EvaluatedSurface* meshed = meshedSurface(surface);
    if (kind == MesherKind::Frontal) {
        const double size = meshed ? meanEdgeLength(meshed->mesh) : 0.0;
        if (!(size > 0.0)) fail(path, "has no mesh yet to take an element size from: evaluate the model first");
        s.mesh.type = MesherKind::Frontal;
        s.mesh.size = SizeFieldSpec{};
        s.mesh.size.defaultSize = size;
        s.segments = {0, 0};
    } else {
        const double size = s.mesh.size.defaultSize;
        s.mesh = SurfaceMeshSpec{};
        if (s.trim) {
            s.segments = {1, 1};  // refused below with the reader's message: a trim needs the frontal mesher
        } else if (s.kind != SurfaceKind::Coons) {  // a Coons patch has its curves' segments
            if (!meshed || !meshed->surface)
                fail(path, "has no geometry yet to count segments on: evaluate the model first");
            try {
                s.segments = structuredSegmentsForSize(*meshed->surface, size);
            } catch (const MeshingError& e) {
                fail(path + ".size", e.what());
            }
        }
    }
    replaceSurfaceSpec(checkedSurface(s, m_model, m_options.fileName));
}

void EditableDocument::setFrontalSize(const std::string& surface, const SizeFieldSpec& size) {
    SurfaceSpec s = *surfaceSpec(surface);
    refuseFaceted(s);
    if (s.mesh.type != MesherKind::Frontal)
        fail("surfaces." + surface + ".mesh.size", "a structured mesh takes segments, not a size: make mesh.type frontal first");
    s.mesh.size = size;
    replaceSurfaceSpec(checkedSurface(s, m_model, m_options.fileName));
}

void EditableDocument::setFrontalPasses(const std::string& surface, int passes) {
    SurfaceSpec s = *surfaceSpec(surface);
    refuseFaceted(s);
    if (s.mesh.type != MesherKind::Frontal)
        fail("surfaces." + surface + ".mesh.passes", "a structured mesh has no adaptive passes: make mesh.type frontal first");
    s.mesh.passes = passes;
    replaceSurfaceSpec(checkedSurface(s, m_model, m_options.fileName));
}

void EditableDocument::addSurface(const SurfaceSpec& surface) {
    if (surface.name.empty()) fail("surfaces", "a surface needs a name");
    if (modelHasSurface(m_model, surface.name))
        fail("surfaces." + surface.name, "a surface named \"" + surface.name + "\" exists already");
    m_model.surfaces.push_back(checkedSurface(surface, m_model, m_options.fileName));
    touched();
}

void EditableDocument::addCurve(const CurveSpec& curve) {
    if (curve.name.empty()) fail("curves", "a curve needs a name");
    if (m_model.findCurve(curve.name))
        fail("curves." + curve.name, "a curve named \"" + curve.name + "\" exists already");
    CurveSpec checked = checkedCurve(curve, m_options.fileName);
    Model with = m_model;
    with.curves.push_back(checked);
    Model sub;
    sub.tolerance = modelTolerance(with);
    sub.curves = {checked};
    evaluateModel(sub, m_options);  // throws the CLI's message for a curve that does not build
    m_model.curves.push_back(std::move(checked));
    touched();
}

void EditableDocument::addEntities(const std::vector<CurveSpec>& curves, const std::vector<SurfaceSpec>& surfaces) {
    Model with = m_model;
    std::vector<CurveSpec> checkedCurves;
    for (const CurveSpec& curve : curves) {
        if (curve.name.empty()) fail("curves", "a curve needs a name");
        if (with.findCurve(curve.name))
            fail("curves." + curve.name, "a curve named \"" + curve.name + "\" exists already");
        checkedCurves.push_back(checkedCurve(curve, m_options.fileName));
        with.curves.push_back(checkedCurves.back());
    }
    if (!checkedCurves.empty()) {
        Model sub;
        sub.tolerance = modelTolerance(with);
        sub.curves = checkedCurves;
        evaluateModel(sub, m_options);  // throws the CLI's message for a curve that does not build
    }
    for (const SurfaceSpec& surface : surfaces) {
        if (surface.name.empty()) fail("surfaces", "a surface needs a name");
        if (modelHasSurface(with, surface.name))
            fail("surfaces." + surface.name, "a surface named \"" + surface.name + "\" exists already");
        with.surfaces.push_back(checkedSurface(surface, with, m_options.fileName));
    }
    if (curves.empty() && surfaces.empty()) return;
    m_model = std::move(with);
    touched();
}

void EditableDocument::moveEntities(const EntitySet& set, const Placement& placement) {
    Model moved;
    try {
        moved = movedEntities(m_model, set, placement);
    } catch (const ModelError& e) {
        throw ModelError(m_options.fileName + ": " + e.what());
    }
    parseModel(writeModelJson(moved), m_options.fileName);  // the reader's message, unchanged model
    replaceModel(moved);
}

void EditableDocument::removeEntities(const EntitySet& roots) {
    if (roots.empty()) return;
    Model without;
    try {
        without = withoutEntities(m_model, roots);
    } catch (const ModelError& e) {
        throw ModelError(m_options.fileName + ": " + e.what());
    }
    parseModel(writeModelJson(without), m_options.fileName);
    replaceModel(without);
}

void EditableDocument::addOperation(const OperationSpec& op, std::optional<std::size_t> index) {
    const std::size_t at =
        std::min(index.value_or(m_model.operations.size()), m_model.operations.size());
    OperationSpec checked = checkedOperation(op, m_model, at, m_options.fileName);
    m_model.operations.insert(m_model.operations.begin() + std::ptrdiff_t(at), std::move(checked));
    m_operationStages.insert(m_operationStages.begin() + std::ptrdiff_t(at), OperationStage{});
    invalidateOperationsFrom(at);
    touched();
}

void EditableDocument::setRemeshSize(std::size_t index, const SizeFieldSpec& size, int passes) {
    const std::string path = "operations[" + std::to_string(index) + "]";
    if (index >= m_model.operations.size()) fail(path, "no such operation");
    const auto* remesh = std::get_if<RemeshSpec>(&m_model.operations[index]);
    if (!remesh) fail(path, "is not a remesh operation: it has no size field");
    RemeshSpec changed = *remesh;
    changed.size = size;
    changed.passes = passes;
    OperationSpec checked = checkedOperation(changed, m_model, index, m_options.fileName);
    if (checked == m_model.operations[index]) return;
    invalidateOperationsFrom(index);
    m_model.operations[index] = std::move(checked);
    touched();
}

void EditableDocument::removeOperation(std::size_t index) {
    if (index >= m_model.operations.size())
        fail("operations[" + std::to_string(index) + "]", "no such operation");
    // What the rest of the model names must still exist (a Boolean's result used later): the
    // reader checks the model without the operation, with its own message.
    Model without = m_model;
    without.operations.erase(without.operations.begin() + std::ptrdiff_t(index));
    try {
        parseModel(writeModelJson(without), m_options.fileName);
    } catch (const ModelError& e) {
        std::string why = e.what();
        if (why.rfind(m_options.fileName + ": ", 0) == 0) why = why.substr(m_options.fileName.size() + 2);
        // The reader numbered the operations after the deleted one one lower: name them as now.
        std::size_t later = 0;
        if (std::sscanf(why.c_str(), "operations[%zu]", &later) == 1 && later >= index) {
            const std::string before = "operations[" + std::to_string(later) + "]";
            why.replace(0, before.size(), "operations[" + std::to_string(later + 1) + "]");
        }
        fail("operations[" + std::to_string(index) + "]", "cannot be deleted: without it, " + why);
    }
    forgetResultsOf(m_model.operations[index]);
    m_model.operations.erase(m_model.operations.begin() + std::ptrdiff_t(index));
    m_operationStages.erase(m_operationStages.begin() + std::ptrdiff_t(index));
    invalidateOperationsFrom(index);
    touched();
}

void EditableDocument::setMaterial(const MaterialSpec& material) {
    MaterialSpec checked = checkedMaterial(material, m_options.fileName);
    for (auto& m : m_model.materials) {
        if (m.name != checked.name) continue;
        if (m == checked) return;
        m = std::move(checked);
        touched();
        return;
    }
    m_model.materials.push_back(std::move(checked));
    touched();
}

void EditableDocument::removeMaterial(const std::string& name) {
    const std::string path = "materials." + name;
    if (!m_model.findMaterial(name)) fail(path, "no such material");
    for (std::size_t i = 0; i < m_model.operations.size(); ++i) {
        const auto* op = std::get_if<SetAttributesSpec>(&m_model.operations[i]);
        if (op && op->attributes.material == name)
            fail(path, "material \"" + name + "\" is used by operations[" + std::to_string(i) +
                           "] (set_attributes on " + op->surface + "); remove or change that first");
    }
    std::erase_if(m_model.materials, [&](const MaterialSpec& m) { return m.name == name; });
    touched();
}

void EditableDocument::setAnalysis(AnalysisSpec analysis) {
    // Written as one "loads" list, a second case or another name would be lost on reading.
    analysis.namedCases = analysis.cases.size() > 1 || (analysis.cases.size() == 1 && analysis.cases[0].name != "LOAD1");
    for (std::size_t i = 0; i < analysis.cases.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (analysis.cases[i].name == analysis.cases[j].name)
                fail("analysis.cases." + analysis.cases[i].name, "a load case of this name exists already");
    std::optional<AnalysisSpec> next;
    if (!analysis.empty()) next = checkedAnalysis(analysis, m_model, m_options.fileName);
    if (next == m_model.analysis) return;
    m_model.analysis = std::move(next);
    touched();
}

void EditableDocument::addSupport(const SupportSpec& support) {
    AnalysisSpec a = m_model.analysis.value_or(AnalysisSpec{});
    a.supports.push_back(support);
    setAnalysis(std::move(a));
}

void EditableDocument::removeSupport(std::size_t index) {
    AnalysisSpec a = m_model.analysis.value_or(AnalysisSpec{});
    if (index >= a.supports.size())
        fail("analysis.supports[" + std::to_string(index) + "]", "no such support");
    a.supports.erase(a.supports.begin() + std::ptrdiff_t(index));
    setAnalysis(std::move(a));
}

void EditableDocument::addLoad(const std::string& caseName, const LoadSpec& load) {
    AnalysisSpec a = m_model.analysis.value_or(AnalysisSpec{});
    auto it = std::find_if(a.cases.begin(), a.cases.end(), [&](const LoadCaseSpec& c) { return c.name == caseName; });
    if (it == a.cases.end()) {
        a.cases.push_back({caseName, {}});
        it = a.cases.end() - 1;
    }
    it->loads.push_back(load);
    setAnalysis(std::move(a));
}

void EditableDocument::removeLoad(std::size_t caseIndex, std::size_t loadIndex) {
    AnalysisSpec a = m_model.analysis.value_or(AnalysisSpec{});
    if (caseIndex >= a.cases.size() || loadIndex >= a.cases[caseIndex].loads.size())
        fail("analysis.cases[" + std::to_string(caseIndex) + "][" + std::to_string(loadIndex) + "]", "no such load");
    auto& loads = a.cases[caseIndex].loads;
    loads.erase(loads.begin() + std::ptrdiff_t(loadIndex));
    if (loads.empty()) a.cases.erase(a.cases.begin() + std::ptrdiff_t(caseIndex));
    setAnalysis(std::move(a));
}

void EditableDocument::replaceSupport(std::size_t index, const SupportSpec& support) {
    AnalysisSpec a = m_model.analysis.value_or(AnalysisSpec{});
    if (index >= a.supports.size())
        fail("analysis.supports[" + std::to_string(index) + "]", "no such support");
    a.supports[index] = support;
    setAnalysis(std::move(a));
}

void EditableDocument::replaceLoad(std::size_t caseIndex, std::size_t loadIndex, const LoadSpec& load) {
    AnalysisSpec a = m_model.analysis.value_or(AnalysisSpec{});
    if (caseIndex >= a.cases.size() || loadIndex >= a.cases[caseIndex].loads.size())
        fail("analysis.cases[" + std::to_string(caseIndex) + "][" + std::to_string(loadIndex) + "]", "no such load");
    a.cases[caseIndex].loads[loadIndex] = load;
    setAnalysis(std::move(a));
}

std::vector<Handle> EditableDocument::handles() const {
    // Handles edit the document they came from: const here because finding them does not.
    auto* self = const_cast<EditableDocument*>(this);
    return modelHandles(
        m_model, modelTolerance(m_model), [self](const CurveSpec& c) { self->replaceCurveSpec(c); },
        [self](const SurfaceSpec& s) { self->replaceSurfaceSpec(s); },
        [self](std::size_t index, const SizeFieldSpec& size) { self->replaceRemeshSizeSpec(index, size); });
}

std::optional<std::string> EditableDocument::nearestCurve(const Vec3& p, double maxDistance) const {
    if (!m_good) return std::nullopt;
    std::optional<std::string> best;
    double bestDistance = maxDistance;
    constexpr int kPieces = 256;
    for (const auto& [name, curve] : m_good->curves) {
        Vec3 a = curve->point(0.0);
        for (int i = 1; i <= kPieces; ++i) {
            const Vec3 b = curve->point(double(i) / kPieces);
            const Vec3 ab = b - a;
            const double len2 = ab.squaredNorm();
            const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
            const double d = (a + t * ab - p).norm();
            if (d <= bestDistance) {
                bestDistance = d;
                best = name;
            }
            a = b;
        }
    }
    return best;
}

const Evaluation* EditableDocument::displayEvaluation() const {
    if (m_good) return &*m_good;
    return m_partial ? &*m_partial : nullptr;
}

// --- evaluation ---------------------------------------------------------------------------
// Each stage is evaluated by evaluateModel() on a model holding just what it needs (subModel),
// so it is built exactly as inside the whole model. Operations start from copies of the cached
// meshes (or meshes borrowed from the last good evaluation, see gatherSurfaces) and run
// through applyOperation(), the code evaluateModel() uses.

namespace {

// A model holding just what one stage needs, with the full model's tolerance.
Model subModel(const Model& model, double tolerance) {
    Model sub;
    sub.schema = model.schema;
    sub.name = model.name;
    sub.units = model.units;
    sub.tolerance = tolerance;
    return sub;
}

}  // namespace

// A model without an explicit tolerance gets one from its size, which moves with every drag;
// the stages are kept while it stays within a factor of 2 of the one they were built with.
void EditableDocument::checkStageTolerance(double tolerance) {
    if (!(m_stageTolerance > 0.0) || tolerance > 2.0 * m_stageTolerance || tolerance < 0.5 * m_stageTolerance) {
        invalidateAll();
        m_stageTolerance = tolerance;
    }
}

void EditableDocument::buildCurves(double tolerance, Evaluation& ev) {
    for (const auto& c : m_model.curves) {
        CurveStage& stage = m_curveStages[c.name];
        if (!stage.valid) {
            Model sub = subModel(m_model, tolerance);
            sub.curves = {c};
            Evaluation built = evaluateModel(sub, m_options);
            stage.curve = built.curves.at(0).second;
            stage.valid = true;
            ++m_stats.curvesBuilt;
        }
        ev.curves.emplace_back(c.name, stage.curve);
    }
}

void EditableDocument::meshSurfaces(double tolerance) {
    for (const auto& s : m_model.surfaces) {
        SurfaceStage& stage = m_surfaceStages[s.name];
        if (stage.valid) continue;
        Model sub = subModel(m_model, tolerance);
        // With the frontal surfaces it shares curve nodes with (built, not meshed), so that the
        // nodes are those of the whole model's evaluation.
        sub.surfaces = {s};
        for (const auto& other : m_model.surfaces)
            if (sharesNodes(s, other)) sub.surfaces.push_back(other);
        for (const auto& c : m_model.curves)
            for (const auto& user : sub.surfaces)
                if (usesCurve(user, c.name)) {
                    sub.curves.push_back(c);
                    break;
                }
        EvaluateOptions options = m_options;
        options.meshOnly = s.name;
        options.cache = m_caching ? &m_cache : nullptr;
        Evaluation built = evaluateModel(sub, options);
        EvaluatedSurface& out = built.surfaces.at(0);
        // A Coons patch and a size field point at their curves without owning them: what is
        // handed out keeps the sub-evaluation's curves alive, however long any copy of it lives.
        struct Owner {
            std::shared_ptr<const Surface> surface;
            std::shared_ptr<const SizeField> sizeField;
            std::vector<std::pair<std::string, std::shared_ptr<const Curve>>> curves;
        };
        auto owner = std::make_shared<Owner>(Owner{out.surface, out.sizeField, std::move(built.curves)});
        stage.surface.name = s.name;
        stage.surface.surface = std::shared_ptr<const Surface>(owner, owner->surface.get());
        stage.surface.sizeField = owner->sizeField ? std::shared_ptr<const SizeField>(owner, owner->sizeField.get()) : nullptr;
        stage.surface.mesh = std::move(out.mesh);
        stage.surface.import = out.import;
        stage.surface.frontal = out.frontal;
        stage.surface.facets = out.facets;
        stage.valid = true;
        m_surfaceVersion[s.name] = m_nextVersion++;
        ++m_stats.surfacesMeshed;
    }
}

std::size_t EditableDocument::firstInvalidOperation() const {
    std::size_t first = 0;
    // A preview's stage keeps no copies of its results (runOperations): it runs again.
    while (first < m_operationStages.size() && m_operationStages[first].valid && !m_operationStages[first].preview)
        ++first;
    return first;
}

// Each surface as operation `first` finds it: as the last valid operation involving it left
// it, or as meshed, and marked as extruded by the first extrusion of it before `first` (every
// operation before `first` succeeded), as applyOperation marks it.
void EditableDocument::gatherSurfaces(std::size_t first, Evaluation& ev, Borrowed& borrowed) {
    for (std::size_t k = 0; k < m_model.surfaces.size(); ++k) {
        const SurfaceSpec& s = m_model.surfaces[k];
        const auto& surface = m_surfaceStages.at(s.name).surface.surface;
        std::optional<std::size_t> extrudedBy;
        for (std::size_t i = 0; i < first && !extrudedBy; ++i)
            if (const auto* e = std::get_if<ExtrudeSpec>(&m_model.operations[i]); e && e->surface == s.name)
                extrudedBy = i;
        bool laterOperation = false;
        for (std::size_t i = first; i < m_model.operations.size(); ++i)
            laterOperation = laterOperation || changes(m_model.operations[i], s.name);
        // A large surface the edit did not touch is moved from the last good evaluation
        // rather than copied (copying millions of faces would dominate a drag step); it
        // goes back there if this evaluation fails.
        if (!laterOperation && m_good && k < m_good->surfaces.size() && m_good->surfaces[k].name == s.name &&
            k < m_goodVersions.size() && m_goodVersions[k] == m_surfaceVersion[s.name]) {
            const EvaluatedSurface& stage = m_surfaceStages.at(s.name).surface;
            ev.surfaces.push_back({s.name, surface, std::move(m_good->surfaces[k].mesh), extrudedBy, stage.import,
                                   stage.sizeField, stage.frontal, stage.facets});
            borrowed.emplace_back(ev.surfaces.size() - 1, k);
            continue;
        }
        const ShellMesh* mesh = &m_surfaceStages.at(s.name).surface.mesh;
        for (std::size_t i = 0; i < first; ++i) {
            auto it = m_operationStages[i].after.find(s.name);
            if (it != m_operationStages[i].after.end()) mesh = &it->second;
        }
        const EvaluatedSurface& stage = m_surfaceStages.at(s.name).surface;
        ev.surfaces.push_back({s.name, surface, *mesh, extrudedBy, stage.import, stage.sizeField, stage.frontal, stage.facets});
    }
    // The results of the Booleans before `first`, in operation order as evaluateModel adds them,
    // as the last operation before `first` involving them left them.
    for (std::size_t i = 0; i < first; ++i) {
        const auto* boolean = std::get_if<BooleanSpec>(&m_model.operations[i]);
        if (!boolean) continue;
        const ShellMesh* mesh = nullptr;
        for (std::size_t j = i; j < first; ++j) {
            auto it = m_operationStages[j].after.find(boolean->result);
            if (it != m_operationStages[j].after.end()) mesh = &it->second;
        }
        if (mesh) ev.surfaces.push_back({boolean->result, nullptr, *mesh, std::nullopt, nullptr, nullptr, std::nullopt, nullptr});
    }
    for (std::size_t i = 0; i < first; ++i) ev.operations.push_back(m_operationStages[i].result);
}

// Operations assume they change only the surfaces they involve: their stage keeps copies of
// those meshes after them.
void EditableDocument::runOperations(std::size_t first, Evaluation& ev) {
    for (std::size_t i = first; i < m_model.operations.size(); ++i) {
        applyOperation(m_model, i, ev, m_options.fileName, m_caching ? &m_cache : nullptr);
        OperationStage& stage = m_operationStages[i];
        stage.after.clear();
        // A drag's step keeps no copy of the meshes (a Boolean's result: 100k faces copied per
        // step): the next step or the end of the drag runs the operation again anyway.
        stage.preview = m_dragging && m_caching;
        for (const auto& name : changedSurfaces(m_model.operations[i])) {
            if (const EvaluatedSurface* s = ev.findSurface(name); s && !stage.preview) stage.after.emplace(name, s->mesh);
            m_surfaceVersion[name] = m_nextVersion++;
        }
        stage.result = ev.operations.back();
        stage.valid = true;
        ++m_stats.operationsRun;
    }
}

void EditableDocument::setCaching(bool on) {
    m_caching = on;
    if (!on) m_cache.clear();
}

void EditableDocument::trimCache() {
    std::set<const RepairedFile*> files;
    // Stages invalidated by an evaluation that failed before re-meshing them count too: the
    // next evaluation most likely reads the same file again.
    for (const auto& surface : m_model.surfaces)
        if (auto it = m_surfaceStages.find(surface.name); it != m_surfaceStages.end() && it->second.surface.facets)
            files.insert(it->second.surface.facets->file.get());
    std::set<std::string> results;
    for (const auto& op : m_model.operations)
        if (const auto* boolean = std::get_if<BooleanSpec>(&op)) results.insert(boolean->result);
    m_cache.retainOnly(files, results);
}

bool EditableDocument::finishEvaluation(Evaluation ev, const Borrowed& borrowed, const std::string& error,
                                        SteadyClock::time_point start) {
    trimCache();
    m_stats.seconds = secondsSince(start);
    m_dirty = false;
    m_error = error;
    if (error.empty()) {
        m_goodVersions.clear();
        for (const auto& surface : m_model.surfaces) m_goodVersions.push_back(m_surfaceVersion[surface.name]);
        m_good = std::move(ev);
        m_partial.reset();
        return true;
    }
    // The last good evaluation gets its meshes back, as they were.
    for (const auto& [in, from] : borrowed) m_good->surfaces[from].mesh = std::move(ev.surfaces[in].mesh);
    if (m_good)
        m_partial.reset();
    else
        m_partial = std::move(ev);
    return false;
}

bool EditableDocument::evaluate() {
    m_stats = {};
    // Outside a drag nothing previewed stays (a drag left without endDrag, an undo in mid-drag).
    if (!m_dragging && invalidatePreviews()) m_dirty = true;
    if (!m_dirty) return m_error.empty();
    m_cache.setPreview(m_dragging);
    const auto start = SteadyClock::now();
    Evaluation ev;
    Borrowed borrowed;
    try {
        const double tolerance = modelTolerance(m_model);
        checkStageTolerance(tolerance);
        ev.tolerance = tolerance;
        checkFaceLimit(m_model, m_options);
        buildCurves(tolerance, ev);
        const auto meshStart = SteadyClock::now();
        meshSurfaces(tolerance);
        const std::size_t first = firstInvalidOperation();
        gatherSurfaces(first, ev, borrowed);
        ev.meshSeconds = secondsSince(meshStart);
        runOperations(first, ev);
    } catch (const ModelError& e) {
        return finishEvaluation(std::move(ev), borrowed, e.what(), start);
    } catch (const std::exception& e) {
        // Not expected from evaluateModel, but a GUI must survive it (e.g. std::bad_alloc).
        return finishEvaluation(std::move(ev), borrowed, m_options.fileName + ": " + e.what(), start);
    }
    return finishEvaluation(std::move(ev), borrowed, "", start);
}

}  // namespace shellforge
