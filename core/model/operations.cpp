// The operation registry: each operation's reader/writer entry (readSpec / writeSpec), found
// by its "op" word through the alternatives of OperationSpec. operations.h says how to add an
// operation. Messages here are the ones model files get: tests/cli/bad/* pin some of them.
#include "model/operations.h"

#include <algorithm>
#include <type_traits>

#include "model/internal/model_json.h"
#include "model/model.h"

namespace shellforge {

namespace model_json {

namespace {

// --- intersect ----------------------------------------------------------------------------

IntersectSpec readSpec(std::type_identity<IntersectSpec>, const Reader& r, const Json& j,
                       const std::string& path, const Model& model) {
    auto child = [&](const std::string& key) { return Reader::child(path, key); };
    r.onlyKeys(j, path, {"op", "surfaces", "spacing", "smooth"});
    IntersectSpec o;
    const Json& s = r.required(j, path, "surfaces");
    if (!s.is_array() || s.size() != 2) r.fail(child("surfaces"), "expected the names of two surfaces");
    for (std::size_t i = 0; i < 2; ++i)
        o.surfaces[i] = readSurfaceName(r, s[i], Reader::item(child("surfaces"), i), model);
    if (o.surfaces[0] == o.surfaces[1]) r.fail(child("surfaces"), "a surface cannot be intersected with itself");
    if (j.contains("spacing")) {
        o.spacing = r.number(j["spacing"], child("spacing"));
        if (!(*o.spacing > 0.0)) r.fail(child("spacing"), "must be > 0, got " + formatNumber(*o.spacing, 12));
    }
    if (j.contains("smooth")) o.smooth = r.boolean(j["smooth"], child("smooth"));
    return o;
}

void writeSpec(const IntersectSpec& o, Json& j) {
    j["surfaces"] = Json::array({o.surfaces[0], o.surfaces[1]});
    if (o.spacing) j["spacing"] = *o.spacing;
    if (o.smooth) j["smooth"] = *o.smooth;
}

// --- remove_region and set_attributes -----------------------------------------------------

RemoveRegionSpec readSpec(std::type_identity<RemoveRegionSpec>, const Reader& r, const Json& j,
                          const std::string& path, const Model& model) {
    r.onlyKeys(j, path, {"op", "surface", "near"});
    RemoveRegionSpec o;
    o.surface = readSurfaceName(r, r.required(j, path, "surface"), Reader::child(path, "surface"), model);
    o.near = r.vec3(j, path, "near");
    return o;
}

void writeSpec(const RemoveRegionSpec& o, Json& j) {
    j["surface"] = o.surface;
    j["near"] = pointJson(o.near);
}

KeepRegionSpec readSpec(std::type_identity<KeepRegionSpec>, const Reader& r, const Json& j,
                        const std::string& path, const Model& model) {
    const RemoveRegionSpec region = readSpec(std::type_identity<RemoveRegionSpec>{}, r, j, path, model);
    return KeepRegionSpec{region.surface, region.near};
}

void writeSpec(const KeepRegionSpec& o, Json& j) {
    j["surface"] = o.surface;
    j["near"] = pointJson(o.near);
}

SetAttributesSpec readSpec(std::type_identity<SetAttributesSpec>, const Reader& r, const Json& j,
                           const std::string& path, const Model& model) {
    r.onlyKeys(j, path, {"op", "surface", "near", "attributes"});
    SetAttributesSpec o;
    o.surface = readSurfaceName(r, r.required(j, path, "surface"), Reader::child(path, "surface"), model);
    o.near = r.vec3(j, path, "near");
    const Json& a = r.required(j, path, "attributes");
    const std::string ap = Reader::child(path, "attributes");
    r.expectObject(a, ap);
    r.onlyKeys(a, ap, {"material", "thickness", "offset", "wetted"});
    if (a.empty()) r.fail(ap, "expected at least one of: material, thickness, offset, wetted");
    if (a.contains("material")) {
        const std::string mp = Reader::child(ap, "material");
        o.attributes.material = r.string(a["material"], mp);
        if (!model.findMaterial(*o.attributes.material)) {
            std::string known;
            for (const auto& m : model.materials) known += (known.empty() ? "" : ", ") + m.name;
            r.fail(mp, "material \"" + *o.attributes.material + "\" is not defined in \"materials\"" +
                           (known.empty() ? std::string(" (the model defines none)") : " (defined: " + known + ")") +
                           "; define it (Materials panel, or \"materials\" in the file) or name a defined one");
        }
    }
    if (a.contains("thickness")) o.attributes.thickness = r.positive(a, ap, "thickness");
    o.attributes.offset = r.optionalNumber(a, ap, "offset");
    if (a.contains("wetted")) {
        const std::string wp = Reader::child(ap, "wetted");
        const std::string side = r.string(a["wetted"], wp);
        o.attributes.wetted = kindFromName<WettedSide>(side);
        if (!o.attributes.wetted)
            r.fail(wp, "expected \"normal\" (the sea on the side of S_u x S_v) or \"opposite\", got \"" + side + "\"");
    }
    return o;
}

void writeSpec(const SetAttributesSpec& o, Json& j) {
    j["surface"] = o.surface;
    j["near"] = pointJson(o.near);
    Json a = Json::object();
    if (o.attributes.material) a["material"] = *o.attributes.material;
    if (o.attributes.thickness) a["thickness"] = *o.attributes.thickness;
    if (o.attributes.offset) a["offset"] = *o.attributes.offset;
    if (o.attributes.wetted) a["wetted"] = kindName(*o.attributes.wetted);
    j["attributes"] = a;
}

// --- extrude ------------------------------------------------------------------------------

// A column-major 4x4 matrix: exactly 16 numbers.
std::array<double, 16> matrix(const Reader& r, const Json& obj, const std::string& path, const std::string& key) {
    const Json& j = r.required(obj, path, key);
    const std::string p = Reader::child(path, key);
    if (!j.is_array() || j.size() != 16)
        r.fail(p, "expected 16 numbers (a column-major 4x4 matrix), got " +
                      (j.is_array() ? "an array of " + std::to_string(j.size()) : describe(j)));
    std::array<double, 16> m{};
    for (std::size_t i = 0; i < 16; ++i) m[i] = r.number(j[i], Reader::item(p, i));
    return m;
}

std::vector<Vec2> screenStroke(const Reader& r, const Json& stroke, const std::string& sp) {
    r.expectArray(stroke, sp);
    if (stroke.size() < 2) r.fail(sp, "expected at least 2 points, got " + std::to_string(stroke.size()));
    std::vector<Vec2> points;
    for (std::size_t i = 0; i < stroke.size(); ++i) {
        const std::string ip = Reader::item(sp, i);
        if (!stroke[i].is_array() || stroke[i].size() != 2)
            r.fail(ip, "expected a screen point [x, y] in pixels, got " +
                           (stroke[i].is_array() ? "an array of " + std::to_string(stroke[i].size()) : describe(stroke[i])));
        points.emplace_back(r.number(stroke[i][0], Reader::item(ip, 0)), r.number(stroke[i][1], Reader::item(ip, 1)));
    }
    return points;
}

ScreenCamera screenCamera(const Reader& r, const Json& camera, const std::string& cp) {
    r.expectObject(camera, cp);
    r.onlyKeys(camera, cp, {"view", "projection", "viewport"});
    ScreenCamera c;
    c.view = matrix(r, camera, cp, "view");
    c.projection = matrix(r, camera, cp, "projection");
    const Json& viewport = r.required(camera, cp, "viewport");
    const std::string vp = Reader::child(cp, "viewport");
    if (!viewport.is_array() || viewport.size() != 2) r.fail(vp, "expected [width, height] in pixels");
    for (std::size_t i = 0; i < 2; ++i) {
        c.viewport[i] = r.number(viewport[i], Reader::item(vp, i));
        if (!(c.viewport[i] > 0.0)) r.fail(Reader::item(vp, i), "must be > 0, got " + formatNumber(c.viewport[i], 12));
    }
    return c;
}

void readProfile(const Reader& r, const Json& profile, const std::string& pp, ExtrudeSpec& o) {
    r.expectObject(profile, pp);
    r.onlyKeys(profile, pp, {"stroke", "camera", "points"});
    if (profile.contains("points") == profile.contains("stroke"))
        r.fail(pp, "expected either \"stroke\" (screen points, with \"camera\") or \"points\" (the profile in 3D)");
    if (profile.contains("points")) {
        if (profile.contains("camera")) r.fail(Reader::child(pp, "camera"), "only a screen \"stroke\" takes a camera");
        o.profilePoints = r.points(profile["points"], Reader::child(pp, "points"), 2);
        return;
    }
    o.profileStroke = screenStroke(r, profile["stroke"], Reader::child(pp, "stroke"));
    o.profileCamera = screenCamera(r, r.required(profile, pp, "camera"), Reader::child(pp, "camera"));
}

ExtrudeSpec readSpec(std::type_identity<ExtrudeSpec>, const Reader& r, const Json& j,
                     const std::string& path, const Model& model) {
    auto child = [&](const std::string& key) { return Reader::child(path, key); };
    r.onlyKeys(j, path, {"op", "surface", "base", "profile", "direction", "edge_length"});
    ExtrudeSpec o;
    o.surface = readSurfaceName(r, r.required(j, path, "surface"), child("surface"), model);
    o.base = r.points(r.required(j, path, "base"), child("base"), 3);
    readProfile(r, r.required(j, path, "profile"), child("profile"), o);
    if (j.contains("direction")) {
        const std::string direction = r.string(j["direction"], child("direction"));
        const auto d = kindFromName<ExtrudeDirection>(direction);
        if (!d) r.fail(child("direction"), "expected \"out\" (a boss) or \"in\" (a cavity), got \"" + direction + "\"");
        o.direction = *d;
    }
    if (j.contains("edge_length")) o.edgeLength = r.positive(j, path, "edge_length");
    return o;
}

// Writes every profile field the spec holds, so that checkedOperation refuses a spec with both
// kinds of profile, or a camera without a stroke, as the reader would.
void writeSpec(const ExtrudeSpec& o, Json& j) {
    j["surface"] = o.surface;
    j["base"] = pointsJson(o.base);
    Json profile = Json::object();
    if (!o.profilePoints.empty()) profile["points"] = pointsJson(o.profilePoints);
    if (!o.profileStroke.empty()) {
        Json stroke = Json::array();
        for (const Vec2& p : o.profileStroke) stroke.push_back(Json::array({p.x(), p.y()}));
        profile["stroke"] = stroke;
    }
    if (o.profileCamera)
        profile["camera"] = Json{{"view", o.profileCamera->view},
                                 {"projection", o.profileCamera->projection},
                                 {"viewport", o.profileCamera->viewport}};
    j["profile"] = profile;
    j["direction"] = std::string(kindName(o.direction));
    if (o.edgeLength) j["edge_length"] = *o.edgeLength;
}

// --- boolean ------------------------------------------------------------------------------

BooleanSpec readSpec(std::type_identity<BooleanSpec>, const Reader& r, const Json& j, const std::string& path,
                     const Model& model) {
    auto child = [&](const std::string& key) { return Reader::child(path, key); };
    r.onlyKeys(j, path, {"op", "operation", "surfaces", "result"});
    BooleanSpec o;
    const std::string operation = r.string(r.required(j, path, "operation"), child("operation"));
    const auto kind = kindFromName<BooleanOperation>(operation);
    if (!kind) r.fail(child("operation"), "expected one of " + kindNameList<BooleanOperation>() + ", got \"" + operation + "\"");
    o.operation = *kind;
    const Json& s = r.required(j, path, "surfaces");
    if (!s.is_array() || s.size() != 2) r.fail(child("surfaces"), "expected the names of two surfaces");
    for (std::size_t i = 0; i < 2; ++i)
        o.surfaces[i] = readSurfaceName(r, s[i], Reader::item(child("surfaces"), i), model);
    o.result = r.string(r.required(j, path, "result"), child("result"));
    if (o.result.empty()) r.fail(child("result"), "must not be empty");
    if (modelHasSurface(model, o.result))
        r.fail(child("result"), "surface \"" + o.result + "\" already exists: name a new surface");
    return o;
}

void writeSpec(const BooleanSpec& o, Json& j) {
    j["operation"] = std::string(kindName(o.operation));
    j["surfaces"] = Json::array({o.surfaces[0], o.surfaces[1]});
    j["result"] = o.result;
}

// --- remesh -------------------------------------------------------------------------------

RemeshSpec readSpec(std::type_identity<RemeshSpec>, const Reader& r, const Json& j, const std::string& path,
                    const Model& model) {
    r.onlyKeys(j, path, {"op", "surface", "near", "size", "passes"});
    RemeshSpec o;
    o.surface = readSurfaceName(r, r.required(j, path, "surface"), Reader::child(path, "surface"), model);
    if (const SurfaceSpec* s = model.findSurface(o.surface); !s || s->kind == SurfaceKind::Mesh)
        r.fail(Reader::child(path, "surface"), "surface \"" + o.surface + "\" is faceted (or a Boolean's result): it has no (u,v) to mesh in");
    o.near = r.vec3(j, path, "near");
    o.size = readSizeField(r, r.required(j, path, "size"), Reader::child(path, "size"), model);
    if (j.contains("passes")) o.passes = readPasses(r, j["passes"], Reader::child(path, "passes"));
    return o;
}

void writeSpec(const RemeshSpec& o, Json& j) {
    j["surface"] = o.surface;
    j["near"] = pointJson(o.near);
    j["size"] = sizeFieldJson(o.size);
    if (o.passes != 2) j["passes"] = o.passes;
}

// --- the registry -------------------------------------------------------------------------

// The alternative of OperationSpec whose kName is `name`, read by its readSpec.
template <std::size_t I = 0>
OperationSpec readNamed(const std::string& name, const Reader& r, const Json& j, const std::string& path,
                        const Model& model) {
    if constexpr (I < std::variant_size_v<OperationSpec>) {
        using Spec = std::variant_alternative_t<I, OperationSpec>;
        if (name == Spec::kName) return readSpec(std::type_identity<Spec>{}, r, j, path, model);
        return readNamed<I + 1>(name, r, j, path, model);
    } else {
        r.fail(Reader::child(path, "op"), "unknown operation \"" + name + "\" (expected one of: " + operationNameList() + ")");
    }
}

template <std::size_t... I>
std::string nameList(std::index_sequence<I...>) {
    std::string list;
    ((list += (I == 0 ? "" : ", ") + std::string(std::variant_alternative_t<I, OperationSpec>::kName)), ...);
    return list;
}

}  // namespace

OperationSpec readOperation(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    r.expectObject(j, path);
    const std::string name = r.string(r.required(j, path, "op"), Reader::child(path, "op"));
    return readNamed(name, r, j, path, model);
}

Json operationJson(const OperationSpec& op) {
    Json j;
    j["op"] = std::string(operationName(op));
    std::visit([&](const auto& spec) { writeSpec(spec, j); }, op);
    return j;
}

}  // namespace model_json

std::string_view operationName(const OperationSpec& op) {
    return std::visit([](const auto& spec) { return std::decay_t<decltype(spec)>::kName; }, op);
}

std::string operationNameList() {
    return model_json::nameList(std::make_index_sequence<std::variant_size_v<OperationSpec>>{});
}

std::vector<std::string> involvedSurfaces(const OperationSpec& op) {
    return std::visit([](const auto& spec) { return spec.involvedSurfaces(); }, op);
}

bool involves(const OperationSpec& op, const std::string& surface) {
    const auto names = involvedSurfaces(op);
    return std::find(names.begin(), names.end(), surface) != names.end();
}

OperationSpec checkedOperation(const OperationSpec& op, const Model& model, std::size_t index,
                               const std::string& fileName) {
    using namespace model_json;
    return readOperation(Reader(fileName), operationJson(op), "operations[" + std::to_string(index) + "]", model);
}

}  // namespace shellforge
