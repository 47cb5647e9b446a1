// Reading and writing the model file's "materials" and "analysis" sections (supports, loads,
// load cases). Every error names the file, the JSON path and what was expected, as the rest of
// the reader does.
#include <cmath>

#include "model/internal/model_json.h"
#include "model/model.h"

namespace shellforge::model_json {

namespace {

MaterialSpec readMaterial(const Reader& r, const Json& j, const std::string& path, const std::string& name) {
    r.expectObject(j, path);
    r.onlyKeys(j, path, {"E", "nu", "rho", "yield"});
    MaterialSpec m;
    m.name = name;
    m.youngsModulus = r.positive(j, path, "E");
    m.poissonRatio = r.number(j, path, "nu");
    if (!(m.poissonRatio > -1.0 && m.poissonRatio < 0.5))
        r.fail(Reader::child(path, "nu"), "must be in (-1, 0.5), got " + formatNumber(m.poissonRatio, 12));
    if (j.contains("rho")) m.density = r.positive(j, path, "rho");
    if (j.contains("yield")) m.yieldStress = r.positive(j, path, "yield");
    return m;
}

// Which degrees of freedom the symmetry conditions hold for a plane with this normal: the
// translation along it and the rotations about the two axes in the plane.
std::array<bool, 6> symmetryDofs(const Reader& r, const Vec3& normal, const std::string& path) {
    const double length = normal.norm();
    if (!(length > 0.0)) r.fail(path, "must not be the zero vector");
    for (int axis = 0; axis < 3; ++axis) {
        if (std::abs(std::abs(normal[axis]) / length - 1.0) < 1e-9) {
            std::array<bool, 6> dofs{};
            dofs[axis] = true;
            for (int other = 0; other < 3; ++other)
                if (other != axis) dofs[3 + other] = true;
            return dofs;
        }
    }
    r.fail(path, "a symmetry plane's normal must be along x, y or z (got " + formatPoint(normal) +
                     "); for another plane, hold the degrees of freedom by a list");
}

std::array<bool, 6> dofList(const Reader& r, const Json& j, const std::string& path) {
    if (j.empty()) r.fail(path, "expected at least one degree of freedom (1-6)");
    std::array<bool, 6> dofs{};
    for (std::size_t i = 0; i < j.size(); ++i) {
        const int dof = r.integer(j[i], Reader::item(path, i), 1);
        if (dof > 6) r.fail(Reader::item(path, i), "must be a degree of freedom 1-6, got " + std::to_string(dof));
        if (dofs[dof - 1]) r.fail(Reader::item(path, i), "degree of freedom " + std::to_string(dof) + " is listed twice");
        dofs[dof - 1] = true;
    }
    return dofs;
}

SupportSpec readSupport(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    r.expectObject(j, path);
    const Json& kind = r.required(j, path, "support");
    const std::string kp = Reader::child(path, "support");
    SupportSpec s;
    if (kind.is_array()) {
        s.kind = SupportKind::Dofs;
        s.dofs = dofList(r, kind, kp);
    } else {
        const std::string word = r.string(kind, kp);
        if (word == "fixed") {
            s.kind = SupportKind::Fixed;
            s.dofs = {true, true, true, true, true, true};
        } else if (word == "pinned") {
            s.kind = SupportKind::Pinned;
            s.dofs = {true, true, true, false, false, false};
        } else if (word == "symmetry") {
            s.kind = SupportKind::Symmetry;
        } else {
            r.fail(kp, "expected \"fixed\", \"pinned\", \"symmetry\" or a list of degrees of freedom 1-6, got \"" + word + "\"");
        }
    }
    if (s.kind == SupportKind::Symmetry || j.contains("plane")) {
        r.onlyKeys(j, path, {"support", "plane"});
        const Json& plane = r.required(j, path, "plane");
        const std::string pp = Reader::child(path, "plane");
        r.expectObject(plane, pp);
        r.onlyKeys(plane, pp, {"point", "normal"});
        s.onPlane = true;
        s.planePoint = r.vec3(plane, pp, "point");
        s.planeNormal = r.vec3(plane, pp, "normal");
        if (s.kind == SupportKind::Symmetry) s.dofs = symmetryDofs(r, s.planeNormal, Reader::child(pp, "normal"));
        else if (!(s.planeNormal.norm() > 0.0)) r.fail(Reader::child(pp, "normal"), "must not be the zero vector");
        return s;
    }
    r.onlyKeys(j, path, {"support", "surface", "near", "plane"});
    s.surface = readSurfaceName(r, r.required(j, path, "surface"), Reader::child(path, "surface"), model);
    s.near = r.vec3(j, path, "near");
    return s;
}

LoadSpec readLoad(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    r.expectObject(j, path);
    const std::string kind = r.string(r.required(j, path, "load"), Reader::child(path, "load"));
    LoadSpec l;
    const std::optional<LoadKind> known = kindFromName<LoadKind>(kind);
    if (!known)
        r.fail(Reader::child(path, "load"), "expected \"pressure\", \"hydrostatic\", \"gravity\" or \"force\", got \"" + kind + "\"");
    l.kind = *known;
    switch (l.kind) {
        case LoadKind::Pressure:
            r.onlyKeys(j, path, {"load", "surface", "near", "value"});
            l.surface = readSurfaceName(r, r.required(j, path, "surface"), Reader::child(path, "surface"), model);
            if (j.contains("near")) l.near = r.vec3(j, path, "near");
            l.value = r.number(j, path, "value");
            break;
        case LoadKind::Hydrostatic:
            r.onlyKeys(j, path, {"load", "water_level", "density", "g"});
            l.waterLevel = r.number(j, path, "water_level");
            if (j.contains("density")) l.density = r.positive(j, path, "density");
            if (j.contains("g")) l.g = r.positive(j, path, "g");
            break;
        case LoadKind::Gravity:
            r.onlyKeys(j, path, {"load", "acceleration"});
            if (j.contains("acceleration")) l.acceleration = r.vec3(j, path, "acceleration");
            if (!(l.acceleration.norm() > 0.0)) r.fail(Reader::child(path, "acceleration"), "must not be the zero vector");
            break;
        case LoadKind::Force:
            r.onlyKeys(j, path, {"load", "point", "value"});
            l.point = r.vec3(j, path, "point");
            l.force = r.vec3(j, path, "value");
            break;
    }
    return l;
}

LoadCaseSpec readCase(const Reader& r, const Json& j, const std::string& path, const std::string& name,
                      const Model& model) {
    r.expectArray(j, path);
    if (j.empty()) r.fail(path, "a load case needs at least one load");
    LoadCaseSpec c;
    c.name = name;
    for (std::size_t i = 0; i < j.size(); ++i) c.loads.push_back(readLoad(r, j[i], Reader::item(path, i), model));
    return c;
}

}  // namespace

std::vector<MaterialSpec> readMaterials(const Reader& r, const Json& j) {
    r.expectObject(j, "materials");
    std::vector<MaterialSpec> materials;
    for (auto it = j.begin(); it != j.end(); ++it) {
        if (it.key().empty()) r.fail("materials", "a material name must not be empty");
        materials.push_back(readMaterial(r, it.value(), "materials." + it.key(), it.key()));
    }
    return materials;
}

AnalysisSpec readAnalysis(const Reader& r, const Json& j, const Model& model) {
    r.expectObject(j, "analysis");
    r.onlyKeys(j, "analysis", {"supports", "loads", "cases"});
    AnalysisSpec a;
    if (j.contains("supports")) {
        r.expectArray(j["supports"], "analysis.supports");
        for (std::size_t i = 0; i < j["supports"].size(); ++i)
            a.supports.push_back(readSupport(r, j["supports"][i], Reader::item("analysis.supports", i), model));
    }
    if (j.contains("loads") && j.contains("cases"))
        r.fail("analysis", "give either \"loads\" (one load case) or \"cases\" (named load cases), not both");
    if (j.contains("loads")) a.cases.push_back(readCase(r, j["loads"], "analysis.loads", "LOAD1", model));
    if (j.contains("cases")) {
        a.namedCases = true;
        r.expectObject(j["cases"], "analysis.cases");
        if (j["cases"].empty()) r.fail("analysis.cases", "expected at least one load case");
        for (auto it = j["cases"].begin(); it != j["cases"].end(); ++it) {
            if (it.key().empty()) r.fail("analysis.cases", "a load case name must not be empty");
            a.cases.push_back(readCase(r, it.value(), "analysis.cases." + it.key(), it.key(), model));
        }
    }
    return a;
}

namespace {

Json supportJson(const SupportSpec& s) {
    Json j;
    switch (s.kind) {
        case SupportKind::Fixed: j["support"] = "fixed"; break;
        case SupportKind::Pinned: j["support"] = "pinned"; break;
        case SupportKind::Symmetry: j["support"] = "symmetry"; break;
        case SupportKind::Dofs: {
            Json dofs = Json::array();
            for (int k = 0; k < 6; ++k)
                if (s.dofs[k]) dofs.push_back(k + 1);
            j["support"] = dofs;
            break;
        }
    }
    if (s.onPlane) {
        j["plane"] = Json{{"point", pointJson(s.planePoint)}, {"normal", pointJson(s.planeNormal)}};
    } else {
        j["surface"] = s.surface;
        j["near"] = pointJson(s.near);
    }
    return j;
}

Json loadJson(const LoadSpec& l) {
    Json j;
    j["load"] = kindName(l.kind);
    switch (l.kind) {
        case LoadKind::Pressure:
            j["surface"] = l.surface;
            if (l.near) j["near"] = pointJson(*l.near);
            j["value"] = l.value;
            break;
        case LoadKind::Hydrostatic:
            j["water_level"] = l.waterLevel;
            j["density"] = l.density;
            j["g"] = l.g;
            break;
        case LoadKind::Gravity:
            j["acceleration"] = pointJson(l.acceleration);
            break;
        case LoadKind::Force:
            j["point"] = pointJson(l.point);
            j["value"] = pointJson(l.force);
            break;
    }
    return j;
}

Json loadsJson(const LoadCaseSpec& c) {
    Json loads = Json::array();
    for (const auto& l : c.loads) loads.push_back(loadJson(l));
    return loads;
}

}  // namespace

Json materialsJson(const std::vector<MaterialSpec>& materials) {
    Json j = Json::object();
    for (const auto& m : materials) {
        Json e;
        e["E"] = m.youngsModulus;
        e["nu"] = m.poissonRatio;
        if (m.density) e["rho"] = *m.density;
        if (m.yieldStress) e["yield"] = *m.yieldStress;
        j[m.name] = e;
    }
    return j;
}

Json analysisJson(const AnalysisSpec& a) {
    Json j = Json::object();
    Json supports = Json::array();
    for (const auto& s : a.supports) supports.push_back(supportJson(s));
    j["supports"] = supports;
    if (a.namedCases) {
        Json cases = Json::object();
        for (const auto& c : a.cases) cases[c.name] = loadsJson(c);
        j["cases"] = cases;
    } else if (!a.cases.empty()) {
        j["loads"] = loadsJson(a.cases.front());
    }
    return j;
}

}  // namespace shellforge::model_json
