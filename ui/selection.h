#pragma once
// What the user has selected, shared by the viewport, the model tree and the panels. Entities
// are named as in the model, so a selection survives re-evaluation and undo as long as the
// entity exists.
#include <string>

namespace shellforge {

struct Selection {
    enum class Kind { None, Curve, CurvePoint, Surface, Region, Operation, Analysis, Support, Load };
    Kind kind = Kind::None;
    std::string name;  // curve or surface name
    int region = -1;   // Region: region id
    std::string key;   // CurvePoint: the field (points, start, control, ...)
    int index = -1;    // CurvePoint: index in the field; Operation, Support, Load: its index
    int loadCase = -1;  // Load: the index of its case in the analysis section

    static Selection none() { return {}; }
    static Selection curve(const std::string& name) { return {Kind::Curve, name, -1, {}, -1}; }
    static Selection surface(const std::string& name) { return {Kind::Surface, name, -1, {}, -1}; }
    static Selection regionOf(const std::string& name, int region) {
        return {Kind::Region, name, region, {}, -1};
    }
    static Selection operation(int index) { return {Kind::Operation, {}, -1, {}, index}; }
    static Selection curvePoint(const std::string& name, const std::string& key, int index) {
        return {Kind::CurvePoint, name, -1, key, index};
    }
    static Selection analysis() { return {Kind::Analysis, {}, -1, {}, -1}; }
    static Selection support(int index) { return {Kind::Support, {}, -1, {}, index}; }
    static Selection load(int loadCase, int index) { return {Kind::Load, {}, -1, {}, index, loadCase}; }
    bool isAnalysisLike() const { return kind == Kind::Analysis || kind == Kind::Support || kind == Kind::Load; }
    bool isSurfaceLike() const { return kind == Kind::Surface || kind == Kind::Region; }
    bool isCurveLike() const { return kind == Kind::Curve || kind == Kind::CurvePoint; }
    bool operator==(const Selection&) const = default;
};

}  // namespace shellforge
