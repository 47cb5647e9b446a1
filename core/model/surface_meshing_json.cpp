// The "mesh" and "trim" keys of a surface entry: which mesher, the frontal mesher's size field
// (mesh/size_field.h) and the trimming curves. Read and written here so that the surface
// readers of model_reader.cpp stay about geometry.
#include <set>

#include "model/internal/model_json.h"

namespace shellforge::model_json {

namespace {

std::string curveName(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    const std::string name = r.string(j, path);
    if (!model.findCurve(name)) r.fail(path, "curve \"" + name + "\" is not defined");
    return name;
}

std::vector<std::string> curveNames(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    r.expectArray(j, path);
    if (j.empty()) r.fail(path, "expected at least one curve");
    std::vector<std::string> names;
    for (std::size_t i = 0; i < j.size(); ++i) names.push_back(curveName(r, j[i], Reader::item(path, i), model));
    return names;
}

double nonNegative(const Reader& r, const Json& obj, const std::string& path, const std::string& key) {
    const double x = r.number(obj, path, key);
    if (x < 0.0) r.fail(Reader::child(path, key), "must be >= 0, got " + formatNumber(x, 12));
    return x;
}

TrimSpec readTrim(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    r.expectObject(j, path);
    r.onlyKeys(j, path, {"outer", "holes", "cracks"});
    TrimSpec trim;
    if (j.contains("outer")) trim.outer = curveNames(r, j["outer"], Reader::child(path, "outer"), model);
    if (j.contains("holes")) {
        const std::string hp = Reader::child(path, "holes");
        r.expectArray(j["holes"], hp);
        for (std::size_t i = 0; i < j["holes"].size(); ++i)
            trim.holes.push_back(curveNames(r, j["holes"][i], Reader::item(hp, i), model));
    }
    if (j.contains("cracks")) trim.cracks = curveNames(r, j["cracks"], Reader::child(path, "cracks"), model);
    if (trim.outer.empty() && trim.holes.empty() && trim.cracks.empty())
        r.fail(path, "expected \"outer\", \"holes\" or \"cracks\"");
    // A curve bounds a surface once: twice would be two coincident boundaries.
    std::set<std::string> seen;
    auto once = [&](const std::string& name, const std::string& where) {
        if (!seen.insert(name).second) r.fail(where, "curve \"" + name + "\" is used twice in the trim");
    };
    for (std::size_t i = 0; i < trim.outer.size(); ++i) once(trim.outer[i], Reader::item(Reader::child(path, "outer"), i));
    for (std::size_t h = 0; h < trim.holes.size(); ++h)
        for (std::size_t i = 0; i < trim.holes[h].size(); ++i)
            once(trim.holes[h][i], Reader::item(Reader::item(Reader::child(path, "holes"), h), i));
    for (std::size_t i = 0; i < trim.cracks.size(); ++i) once(trim.cracks[i], Reader::item(Reader::child(path, "cracks"), i));
    return trim;
}

}  // namespace

SizeFieldSpec readSizeField(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    SizeFieldSpec size;
    if (j.is_number()) {
        size.defaultSize = r.number(j, path);
        if (!(size.defaultSize > 0.0)) r.fail(path, "must be > 0, got " + formatNumber(size.defaultSize, 12));
        return size;
    }
    if (!j.is_object()) r.fail(path, "expected a size (a number) or an object with \"default\", got " + describe(j));
    r.onlyKeys(j, path, {"default", "min", "max", "growth", "curvature", "attractors", "anisotropic"});
    size.defaultSize = r.positive(j, path, "default");
    if (j.contains("min")) size.min = r.positive(j, path, "min");
    if (j.contains("max")) size.max = r.positive(j, path, "max");
    if (size.min && size.max && *size.min > *size.max)
        r.fail(Reader::child(path, "min"), "must be <= max (" + formatNumber(*size.max, 12) + "), got " + formatNumber(*size.min, 12));
    if (j.contains("growth")) {
        size.growth = r.number(j, path, "growth");
        if (!(size.growth > 1.0)) r.fail(Reader::child(path, "growth"), "must be > 1, got " + formatNumber(size.growth, 12));
    }
    if (j.contains("curvature")) {
        const std::string cp = Reader::child(path, "curvature");
        r.expectObject(j["curvature"], cp);
        r.onlyKeys(j["curvature"], cp, {"chord"});
        size.chord = r.positive(j["curvature"], cp, "chord");
    }
    if (j.contains("attractors")) {
        const std::string ap = Reader::child(path, "attractors");
        const Json& list = j["attractors"];
        r.expectArray(list, ap);
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string p = Reader::item(ap, i);
            const Json& a = list[i];
            r.expectObject(a, p);
            const bool point = a.contains("point"), curve = a.contains("curve");
            if (point == curve) r.fail(p, "an attractor takes either \"point\" or \"curve\"");
            if (point) {
                r.onlyKeys(a, p, {"point", "size", "radius"});
                PointAttractor pa;
                pa.point = r.vec3(a, p, "point");
                pa.size = r.positive(a, p, "size");
                if (a.contains("radius")) pa.radius = nonNegative(r, a, p, "radius");
                size.points.push_back(pa);
            } else {
                r.onlyKeys(a, p, {"curve", "size", "radius", "along"});
                CurveAttractor ca;
                ca.curve = curveName(r, a["curve"], Reader::child(p, "curve"), model);
                ca.size = r.positive(a, p, "size");
                if (a.contains("radius")) ca.radius = nonNegative(r, a, p, "radius");
                if (a.contains("along")) ca.along = r.positive(a, p, "along");
                size.curves.push_back(ca);
            }
        }
    }
    if (j.contains("anisotropic")) {
        const std::string zp = Reader::child(path, "anisotropic");
        const Json& list = j["anisotropic"];
        r.expectArray(list, zp);
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string p = Reader::item(zp, i);
            const Json& z = list[i];
            r.expectObject(z, p);
            r.onlyKeys(z, p, {"direction", "size", "across", "region"});
            AnisotropicZone zone;
            zone.direction = r.vec3(z, p, "direction");
            if (!(zone.direction.norm() > 0.0)) r.fail(Reader::child(p, "direction"), "must not be the zero vector");
            zone.size = r.positive(z, p, "size");
            zone.across = r.positive(z, p, "across");
            if (z.contains("region")) {
                const std::string rp = Reader::child(p, "region");
                r.expectObject(z["region"], rp);
                r.onlyKeys(z["region"], rp, {"box"});
                const auto corners = r.points(r.required(z["region"], rp, "box"), Reader::child(rp, "box"), 2);
                if (corners.size() != 2) r.fail(Reader::child(rp, "box"), "expected [[x0, y0, z0], [x1, y1, z1]]");
                if ((corners[0].array() > corners[1].array()).any())
                    r.fail(Reader::child(rp, "box"), "the first corner must be <= the second in x, y and z");
                zone.region = Box3{corners[0], corners[1]};
            }
            size.anisotropic.push_back(zone);
        }
    }
    return size;
}

Json sizeFieldJson(const SizeFieldSpec& size) {
    if (size.isUniform() && size.growth == 1.2) return size.defaultSize;
    Json j;
    j["default"] = size.defaultSize;
    if (size.min) j["min"] = *size.min;
    if (size.max) j["max"] = *size.max;
    if (size.growth != 1.2) j["growth"] = size.growth;
    if (size.chord) j["curvature"] = Json{{"chord", *size.chord}};
    if (!size.points.empty() || !size.curves.empty()) {
        Json list = Json::array();
        for (const auto& a : size.points) {
            Json aj;
            aj["point"] = pointJson(a.point);
            aj["size"] = a.size;
            if (a.radius != 0.0) aj["radius"] = a.radius;
            list.push_back(aj);
        }
        for (const auto& a : size.curves) {
            Json aj;
            aj["curve"] = a.curve;
            aj["size"] = a.size;
            if (a.radius != 0.0) aj["radius"] = a.radius;
            if (a.along) aj["along"] = *a.along;
            list.push_back(aj);
        }
        j["attractors"] = list;
    }
    if (!size.anisotropic.empty()) {
        Json list = Json::array();
        for (const auto& z : size.anisotropic) {
            Json zj;
            zj["direction"] = pointJson(z.direction);
            zj["size"] = z.size;
            zj["across"] = z.across;
            if (z.region) zj["region"] = Json{{"box", Json::array({pointJson(z.region->min), pointJson(z.region->max)})}};
            list.push_back(zj);
        }
        j["anisotropic"] = list;
    }
    return j;
}

int readPasses(const Reader& r, const Json& j, const std::string& path) {
    const int passes = r.integer(j, path, 0);
    if (passes > 10) r.fail(path, "at most 10 adaptive passes, got " + std::to_string(passes));
    return passes;
}

void readSurfaceMeshing(const Reader& r, const Json& j, const std::string& path, const Model& model, SurfaceSpec& s) {
    if (s.kind == SurfaceKind::Mesh) {
        for (const char* key : {"mesh", "trim"})
            if (j.contains(key))
                r.fail(Reader::child(path, key), "a faceted surface (type mesh) has the faces of its file: it is not meshed again");
        return;
    }
    if (j.contains("mesh")) {
        const std::string mp = Reader::child(path, "mesh");
        const Json& m = j["mesh"];
        r.expectObject(m, mp);
        const std::string type = r.string(r.required(m, mp, "type"), Reader::child(mp, "type"));
        const auto kind = kindFromName<MesherKind>(type);
        if (!kind) r.fail(Reader::child(mp, "type"), "unknown mesher \"" + type + "\" (expected one of: " + kindNameList<MesherKind>() + ")");
        s.mesh.type = *kind;
        if (s.mesh.type == MesherKind::Structured) {
            r.onlyKeys(m, mp, {"type"});
        } else {
            r.onlyKeys(m, mp, {"type", "size", "passes"});
            s.mesh.size = readSizeField(r, r.required(m, mp, "size"), Reader::child(mp, "size"), model);
            if (m.contains("passes")) s.mesh.passes = readPasses(r, m["passes"], Reader::child(mp, "passes"));
        }
    }
    if (j.contains("trim")) {
        if (s.mesh.type != MesherKind::Frontal)
            r.fail(Reader::child(path, "trim"),
                   "a trimmed surface is meshed by the frontal mesher: add \"mesh\": {\"type\": \"frontal\", \"size\": ...}");
        s.trim = readTrim(r, j["trim"], Reader::child(path, "trim"), model);
    }
}

void writeSurfaceMeshing(const SurfaceSpec& s, Json& j) {
    if (s.mesh.type == MesherKind::Frontal) {
        Json m;
        m["type"] = kindName(s.mesh.type);
        m["size"] = sizeFieldJson(s.mesh.size);
        if (s.mesh.passes != 2) m["passes"] = s.mesh.passes;
        j["mesh"] = m;
    }
    // Written whatever the mesher, so that checkedSurface gives the reader's refusal of a
    // structured surface with a trim (an edit switching a trimmed surface to structured) rather
    // than dropping the trim.
    if (!s.trim) return;
    Json t = Json::object();
    if (!s.trim->outer.empty()) t["outer"] = s.trim->outer;
    if (!s.trim->holes.empty()) t["holes"] = s.trim->holes;
    if (!s.trim->cracks.empty()) t["cracks"] = s.trim->cracks;
    j["trim"] = t;
}

}  // namespace shellforge::model_json
