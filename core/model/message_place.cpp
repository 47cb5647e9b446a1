#include "model/message_place.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "model/operations.h"

namespace shellforge {

namespace {

void addSurface(std::vector<std::string>& surfaces, const std::string& name) {
    if (!name.empty() && std::find(surfaces.begin(), surfaces.end(), name) == surfaces.end())
        surfaces.push_back(name);
}

struct WarningsOf {
    const std::vector<std::string>* texts = nullptr;
    const std::vector<WarningPlace>* places = nullptr;
};

// The same choice as operationWarnings (document.cpp): one warnings list per result.
WarningsOf warningsOf(const OperationResult& r) {
    if (r.intersect) return {&r.intersect->warnings, &r.intersect->warningPlaces};
    if (r.facetIntersect) return {&r.facetIntersect->warnings, nullptr};
    if (r.boolean) return {&r.boolean->warnings, nullptr};
    if (r.remesh) return {&r.remesh->warnings, &r.remesh->warningPlaces};
    return {};
}

// "(x, y, z)" starting at text[open] == '(': the three numbers, or nullopt.
std::optional<Vec3> pointAt(const std::string& text, std::size_t open) {
    Vec3 p;
    const char* c = text.c_str() + open + 1;
    for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        const double v = std::strtod(c, &end);
        if (end == c || !std::isfinite(v)) return std::nullopt;
        p[k] = v;
        c = end;
        while (*c == ' ') ++c;
        if (*c != (k < 2 ? ',' : ')')) return std::nullopt;
        ++c;
    }
    return p;
}

void growBox(const Vec3& p, bool& any, Vec3& lo, Vec3& hi) {
    if (!any) {
        lo = hi = p;
        any = true;
    } else {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
}

void meshBox(const ShellMesh& mesh, bool& any, Vec3& lo, Vec3& hi) {
    for (const auto v : mesh.mesh().vertices())
        if (!mesh.mesh().is_isolated(v)) growBox(mesh.position(v), any, lo, hi);
}

void curveBox(const Curve& curve, bool& any, Vec3& lo, Vec3& hi) {
    constexpr int kPieces = 64;
    for (int i = 0; i <= kPieces; ++i) growBox(curve.point(double(i) / kPieces), any, lo, hi);
}

}  // namespace

std::vector<LocatedWarning> locatedOperationWarnings(const Model& model, const Evaluation& ev,
                                                     std::size_t first) {
    std::vector<LocatedWarning> out;
    for (std::size_t i = first; i < ev.operations.size(); ++i) {
        const WarningsOf w = warningsOf(ev.operations[i]);
        if (!w.texts) continue;
        const std::vector<std::string> involved =
            i < model.operations.size() ? involvedSurfaces(model.operations[i]) : std::vector<std::string>{};
        for (std::size_t k = 0; k < w.texts->size(); ++k) {
            LocatedWarning located;
            located.text = "operations[" + std::to_string(i) + "]: " + (*w.texts)[k];
            if (w.places)
                for (const WarningPlace& p : *w.places)
                    if (p.warning == k) {
                        located.place.point = p.point;
                        addSurface(located.place.surfaces, p.surface);
                    }
            if (located.place.surfaces.empty())
                for (const std::string& s : involved) addSurface(located.place.surfaces, s);
            out.push_back(std::move(located));
        }
    }
    return out;
}

std::vector<LocatedWarning> locatedImportWarnings(const Evaluation& ev) {
    std::vector<LocatedWarning> out;
    for (const auto& s : ev.surfaces) {
        if (!s.import) continue;
        for (std::size_t k = 0; k < s.import->warnings.size(); ++k) {
            LocatedWarning located{"surfaces." + s.name + ": " + s.import->warnings[k], MessagePlace{std::nullopt, {s.name}}};
            for (const WarningPlace& p : s.import->warningPlaces)
                if (p.warning == k) located.place.point = p.point;
            out.push_back(std::move(located));
        }
    }
    return out;
}

MessagePlace placeOfMessage(const std::string& text, const Model& model) {
    MessagePlace place;
    for (const std::string& marker : {std::string("near ("), std::string("at (")}) {
        for (std::size_t at = text.find(marker); at != std::string::npos; at = text.find(marker, at + 1)) {
            if (const auto p = pointAt(text, at + marker.size() - 1)) {
                place.point = p;
                break;  // the first point is the place; later ones are details (other ends, ...)
            }
        }
        if (place.point) break;
    }
    for (const SurfaceSpec& s : model.surfaces)
        if (text.find("\"" + s.name + "\"") != std::string::npos || text.find("surfaces." + s.name + ":") != std::string::npos ||
            text.find("surfaces." + s.name + ".") != std::string::npos)
            addSurface(place.surfaces, s.name);
    const std::string ops = "operations[";
    if (const std::size_t at = text.find(ops); at != std::string::npos) {
        const std::size_t i = std::strtoul(text.c_str() + at + ops.size(), nullptr, 10);
        if (i < model.operations.size())
            for (const std::string& s : involvedSurfaces(model.operations[i])) addSurface(place.surfaces, s);
    }
    return place;
}

std::optional<ViewFrame> frameOfPlace(const MessagePlace& place, const Evaluation& ev) {
    std::vector<const EvaluatedSurface*> looked;
    for (const std::string& name : place.surfaces)
        if (const EvaluatedSurface* s = ev.findSurface(name); s && s->mesh.mesh().n_vertices() > 0) looked.push_back(s);
    if (place.point) {
        if (looked.empty())
            for (const EvaluatedSurface& s : ev.surfaces) looked.push_back(&s);
        const Vec3& p = *place.point;
        double best = std::numeric_limits<double>::infinity();
        double localEdge = 0.0;
        std::vector<double> lengths;
        for (const EvaluatedSurface* s : looked) {
            const TriMesh& m = s->mesh.mesh();
            for (const auto v : m.vertices()) {
                if (m.is_isolated(v)) continue;
                const double d = (s->mesh.position(v) - p).squaredNorm();
                if (!(d < best)) continue;
                lengths.clear();
                for (const auto w : m.vv_range(v)) lengths.push_back((s->mesh.position(w) - s->mesh.position(v)).norm());
                if (lengths.empty()) continue;
                best = d;
                // The median: a sliver's vertex has one edge across the whole coarse face.
                std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
                localEdge = lengths[lengths.size() / 2];
            }
        }
        // A point inside a large face (a sliver's centroid) is far from every vertex: the frame
        // reaches the nearest one too.
        double radius = std::max(kFrameEdgeLengths * localEdge,
                                 std::isfinite(best) ? kFrameNearestVertex * std::sqrt(best) : 0.0);
        // With no mesh near (a curve-only model, a failed first evaluation): the model's size.
        if (!(radius > 0.0)) {
            Vec3 lo, hi;
            radius = evaluationBounds(ev, lo, hi) ? 0.1 * (hi - lo).norm() : 1.0;
        }
        if (!(radius > 0.0)) radius = 1.0;
        return ViewFrame{p, radius};
    }
    bool any = false;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    for (const EvaluatedSurface* s : looked) meshBox(s->mesh, any, lo, hi);
    if (!any)
        for (const std::string& name : place.surfaces)
            for (const auto& [curveName, curve] : ev.curves)
                if (curveName == name && curve) curveBox(*curve, any, lo, hi);
    if (!any) return std::nullopt;
    const double radius = 0.5 * (hi - lo).norm();
    return ViewFrame{0.5 * (lo + hi), radius > 0.0 ? radius : std::max(1.0, hi.norm()) * 1e-3};
}

bool evaluationBounds(const Evaluation& ev, Vec3& min, Vec3& max) {
    bool any = false;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    for (const EvaluatedSurface& s : ev.surfaces) meshBox(s.mesh, any, lo, hi);
    Vec3 curveLo, curveHi;
    if (curveBounds(ev, curveLo, curveHi)) {
        lo = any ? lo.cwiseMin(curveLo) : curveLo;
        hi = any ? hi.cwiseMax(curveHi) : curveHi;
        any = true;
    }
    if (any) {
        min = lo;
        max = hi;
    }
    return any;
}

bool curveBounds(const Evaluation& ev, Vec3& min, Vec3& max) {
    bool any = false;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    for (const auto& [name, curve] : ev.curves)
        if (curve) curveBox(*curve, any, lo, hi);
    if (any) {
        min = lo;
        max = hi;
    }
    return any;
}

}  // namespace shellforge
