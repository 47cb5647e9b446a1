#pragma once
// Internal to core/model: the JSON walker of the model reader and the pieces of the reader
// and writer that operations.cpp (the operation registry) shares. Not installed, not included
// by any public header: the JSON library stays out of those.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/format.h"
#include "model/model.h"

namespace shellforge::model_json {

using Json = nlohmann::ordered_json;

inline std::string describe(const Json& j) {
    switch (j.type()) {
        case Json::value_t::null: return "null";
        case Json::value_t::boolean: return "a boolean";
        case Json::value_t::string: return "a string";
        case Json::value_t::array: return "an array";
        case Json::value_t::object: return "an object";
        default: return "a number";
    }
}

inline std::string join(const std::vector<std::string>& words) {
    std::string s;
    for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
    return s;
}

// Walks the JSON tree with the current JSON path, so every message can say where it is.
class Reader {
public:
    explicit Reader(std::string file) : m_file(std::move(file)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& what) const {
        throw ModelError(m_file + ": " + (path.empty() ? "" : path + ": ") + what);
    }

    static std::string child(const std::string& path, const std::string& key) {
        return path.empty() ? key : path + "." + key;
    }
    static std::string item(const std::string& path, std::size_t i) {
        return path + "[" + std::to_string(i) + "]";
    }

    void expectObject(const Json& j, const std::string& path) const {
        if (!j.is_object()) fail(path, "expected an object, got " + describe(j));
    }
    void expectArray(const Json& j, const std::string& path) const {
        if (!j.is_array()) fail(path, "expected an array, got " + describe(j));
    }

    // A typo must not pass: every key has to be one the schema knows for this entry.
    void onlyKeys(const Json& j, const std::string& path, const std::vector<std::string>& allowed) const {
        for (auto it = j.begin(); it != j.end(); ++it) {
            bool known = false;
            for (const auto& a : allowed) known = known || a == it.key();
            if (!known) fail(child(path, it.key()), "unknown key (expected one of: " + join(allowed) + ")");
        }
    }

    const Json& required(const Json& j, const std::string& path, const std::string& key) const {
        auto it = j.find(key);
        if (it == j.end()) fail(path, "missing required key \"" + key + "\"");
        return *it;
    }

    double number(const Json& j, const std::string& path) const {
        if (!j.is_number()) fail(path, "expected a number, got " + describe(j));
        const double x = j.get<double>();
        // Only a spec built in code gets here (a file's 1e400 fails in parseModel), and dump()
        // would print NaN and infinity as null.
        if (!std::isfinite(x)) fail(path, "expected a finite number, got " + formatNumber(x, 12));
        return x;
    }
    double number(const Json& obj, const std::string& path, const std::string& key) const {
        return number(required(obj, path, key), child(path, key));
    }
    double positive(const Json& obj, const std::string& path, const std::string& key) const {
        const double x = number(obj, path, key);
        if (!(x > 0.0)) fail(child(path, key), "must be > 0, got " + formatNumber(x, 12));
        return x;
    }
    std::optional<double> optionalNumber(const Json& obj, const std::string& path, const std::string& key) const {
        auto it = obj.find(key);
        if (it == obj.end()) return std::nullopt;
        return number(*it, child(path, key));
    }

    int integer(const Json& j, const std::string& path, int minimum) const {
        if (!j.is_number()) fail(path, "expected an integer, got " + describe(j));
        const double x = j.get<double>();
        if (!std::isfinite(x) || x != std::floor(x))
            fail(path, "expected an integer, got " + j.dump());
        if (x < minimum) fail(path, "must be >= " + std::to_string(minimum) + ", got " + j.dump());
        if (x > double(std::numeric_limits<int>::max()))
            fail(path, "too large: " + j.dump() + " (at most " + std::to_string(std::numeric_limits<int>::max()) + ")");
        return int(x);
    }

    bool boolean(const Json& j, const std::string& path) const {
        if (!j.is_boolean()) fail(path, "expected true or false, got " + describe(j));
        return j.get<bool>();
    }

    std::string string(const Json& j, const std::string& path) const {
        if (!j.is_string()) fail(path, "expected a string, got " + describe(j));
        return j.get<std::string>();
    }

    Vec3 vec3(const Json& j, const std::string& path) const {
        if (!j.is_array() || j.size() != 3)
            fail(path, "expected a point [x, y, z], got " + (j.is_array() ? "an array of " + std::to_string(j.size()) : describe(j)));
        return Vec3(number(j[0], item(path, 0)), number(j[1], item(path, 1)), number(j[2], item(path, 2)));
    }
    Vec3 vec3(const Json& obj, const std::string& path, const std::string& key) const {
        return vec3(required(obj, path, key), child(path, key));
    }

    std::vector<Vec3> points(const Json& j, const std::string& path, std::size_t minimum) const {
        expectArray(j, path);
        if (j.size() < minimum)
            fail(path, "expected at least " + std::to_string(minimum) + " points, got " + std::to_string(j.size()));
        std::vector<Vec3> result;
        for (std::size_t i = 0; i < j.size(); ++i) result.push_back(vec3(j[i], item(path, i)));
        return result;
    }

    std::vector<double> numbers(const Json& j, const std::string& path) const {
        expectArray(j, path);
        std::vector<double> result;
        for (std::size_t i = 0; i < j.size(); ++i) result.push_back(number(j[i], item(path, i)));
        return result;
    }

    std::array<int, 2> segmentPair(const Json& obj, const std::string& path) const {
        const Json& j = required(obj, path, "segments");
        const std::string p = child(path, "segments");
        if (!j.is_array() || j.size() != 2)
            fail(p, "expected [nu, nv], two segment counts");
        return {integer(j[0], item(p, 0), 1), integer(j[1], item(p, 1), 1)};
    }

private:
    std::string m_file;
};

// A surface name at `path` that must name a surface of `model`.
std::string readSurfaceName(const Reader& r, const Json& j, const std::string& path, const Model& model);

Json pointJson(const Vec3& p);
Json pointsJson(const std::vector<Vec3>& ps);

// model_reader.cpp / model_writer.cpp: one curve or surface entry, as in the file.
CurveSpec readCurve(const Reader& r, const Json& j, const std::string& path, const std::string& name);
SurfaceSpec readSurface(const Reader& r, const Json& j, const std::string& path, const std::string& name,
                        const Model& model);
Json curveJson(const CurveSpec& c);
Json surfaceJson(const SurfaceSpec& s);

// surface_meshing_json.cpp: a surface's "mesh" and "trim" keys (the surface's kind already read).
void readSurfaceMeshing(const Reader& r, const Json& j, const std::string& path, const Model& model, SurfaceSpec& s);
void writeSurfaceMeshing(const SurfaceSpec& s, Json& j);
// A size field: a number or {"default", "min", "max", "growth", "curvature", "attractors",
// "anisotropic"}; attractor curves must be curves of `model`.
SizeFieldSpec readSizeField(const Reader& r, const Json& j, const std::string& path, const Model& model);
Json sizeFieldJson(const SizeFieldSpec& size);
// "passes" of a frontal mesh or a remesh: 0..10.
int readPasses(const Reader& r, const Json& j, const std::string& path);

// analysis_spec.cpp: the "materials" and "analysis" sections.
std::vector<MaterialSpec> readMaterials(const Reader& r, const Json& j);
AnalysisSpec readAnalysis(const Reader& r, const Json& j, const Model& model);
Json materialsJson(const std::vector<MaterialSpec>& materials);
Json analysisJson(const AnalysisSpec& analysis);

// operations.cpp: one entry of "operations", through the registry.
OperationSpec readOperation(const Reader& r, const Json& j, const std::string& path, const Model& model);
Json operationJson(const OperationSpec& op);

}  // namespace shellforge::model_json
