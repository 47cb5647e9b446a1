#pragma once
// The document model as read from a model file (schema version 1): named curves, named
// surfaces, an ordered list of operations and the exports. Plain data, validated on reading;
// evaluation (document.h) turns it into meshed surfaces. The JSON library stays out of here.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/types.h"
#include "io/fe_model.h"
#include "mesh/size_field.h"
#include "model/kinds.h"
#include "model/operations.h"

namespace shellforge {

inline constexpr int kModelSchemaVersion = 1;

// Bad model input. what() is the full message, e.g.
// `tjoint.json: surfaces.deck.boundary[2]: curve "topp" is not defined`.
class ModelError : public Error {
public:
    using Error::Error;
};

struct CurveSpec {
    std::string name;
    CurveKind kind = CurveKind::Line;
    std::vector<Vec3> points;        // line (2), polyline, spline
    Vec3 center = Vec3::Zero(), start = Vec3::Zero(), end = Vec3::Zero();  // arc
    std::optional<Vec3> normal;      // arc
    std::optional<double> sweepDeg;  // arc
    int degree = 0;                  // nurbs
    std::vector<Vec3> control;       // bezier, nurbs
    std::vector<double> weights;     // nurbs (optional: all 1)
    std::vector<double> knots;       // nurbs
    std::optional<int> segments;     // required except for polylines (default: one per piece)
    std::optional<double> grading;   // last / first segment length

    bool operator==(const CurveSpec&) const = default;
};

// Placement of a faceted surface, applied to the file's points after reading, in this order:
// scale about the origin, rotation about `rotateCenter`, translation.
struct MeshTransform {
    Vec3 translate = Vec3::Zero();
    Vec3 rotateAxis = Vec3(0, 0, 1);   // not zero
    double rotateDeg = 0.0;
    Vec3 rotateCenter = Vec3::Zero();
    double scale = 1.0;                // > 0

    bool isIdentity() const { return translate.isZero(0.0) && rotateDeg == 0.0 && scale == 1.0; }
    Vec3 apply(const Vec3& p) const;
    bool operator==(const MeshTransform&) const = default;
};

// "mesh": {"type": "frontal", "size": SIZE, "passes": n}; the default is structured.
struct SurfaceMeshSpec {
    MesherKind type = MesherKind::Structured;
    SizeFieldSpec size;  // frontal: the metric field (mesh/size_field.h)
    int passes = 2;      // frontal: adaptive passes after the first, >= 0

    bool operator==(const SurfaceMeshSpec&) const = default;
};

// "trim": {"outer": [curves], "holes": [[curves], ...], "cracks": [curves]}: model curves on the
// surface. Outer empty: the surface's natural boundary.
struct TrimSpec {
    std::vector<std::string> outer;
    std::vector<std::vector<std::string>> holes;
    std::vector<std::string> cracks;

    bool operator==(const TrimSpec&) const = default;
};

struct SurfaceSpec {
    std::string name;
    SurfaceKind kind = SurfaceKind::Plane;
    std::array<std::string, 4> boundary;  // coons
    Vec3 origin = Vec3::Zero(), u = Vec3::Zero(), v = Vec3::Zero();  // plane
    Vec3 center = Vec3::Zero();
    Vec3 axis = Vec3(0, 0, 1);
    double radius = 0.0;                          // cylinder, sphere
    std::array<double, 2> coneRadius{0.0, 0.0};   // cone [base, top]
    double height = 0.0;                          // cylinder, cone
    std::optional<std::array<double, 2>> anglesDeg;  // cylinder angular range
    double majorRadius = 0.0, minorRadius = 0.0;  // torus
    std::array<int, 2> degree{0, 0};              // nurbs
    std::vector<std::vector<Vec3>> control;       // nurbs [u][v]
    std::vector<std::vector<double>> weights;     // nurbs (optional: all 1)
    std::vector<double> knotsU, knotsV;           // nurbs
    std::array<int, 2> segments{0, 0};            // all but coons and mesh; frontal: unused (0)
    SurfaceMeshSpec mesh;                         // all but kind mesh
    std::optional<TrimSpec> trim;                 // frontal only
    std::string file;                             // mesh: path as written (relative to the model file)
    std::optional<double> weldTolerance;          // mesh: >= 0; default the model tolerance
    std::optional<MeshTransform> transform;       // mesh

    // The transform, made the identity first when there is none (for edits of one field).
    MeshTransform& meshTransform() {
        if (!transform) transform.emplace();
        return *transform;
    }
    bool operator==(const SurfaceSpec&) const = default;
};

struct ExportSpec {
    std::string path;
    std::vector<std::string> surfaces;  // empty: all
    bool ascii = false;                 // STL only
    // Element shape of the solver decks (.inp .bdf .fem): Quad4/Quad8 give quads where the mesh
    // is still the structured grid and triangles elsewhere; Tri6/Quad8 have mid-side nodes on
    // the exact surface. Other formats take Tri3 only.
    ElementShape elements = ElementShape::Tri3;
    // Pressures and gravity of the solver decks as element loads or as equivalent nodal forces
    // ("loads": "nodal"; DeckLoads, io/fe_model.h).
    DeckLoads loads = DeckLoads::Element;

    bool operator==(const ExportSpec&) const = default;
};

// "materials": {"S355": {"E": 2.1e11, "nu": 0.3, "rho": 7850, "yield": 3.55e8}}.
struct MaterialSpec {
    std::string name;
    double youngsModulus = 0.0;         // "E" > 0
    double poissonRatio = 0.0;          // "nu", in (-1, 0.5)
    std::optional<double> density;      // "rho" > 0
    std::optional<double> yieldStress;  // "yield" > 0

    bool operator==(const MaterialSpec&) const = default;
};

enum class SupportKind { Fixed, Pinned, Dofs, Symmetry };

// A support of the "analysis" section. Fixed/Pinned/Dofs hold the boundary or trimming curve of
// `surface` nearest to `near` (the chain of flagged edges between junctions and corners), or
// with `onPlane` every node on the plane; Symmetry holds every node on the plane (within the
// model tolerance) in the symmetry conditions of its normal, which must be along x, y or z.
struct SupportSpec {
    SupportKind kind = SupportKind::Fixed;
    std::array<bool, 6> dofs{};          // the degrees of freedom held (from kind, or the list)
    std::string surface;                 // Fixed, Pinned, Dofs on a curve
    Vec3 near = Vec3::Zero();
    bool onPlane = false;                // Fixed, Pinned, Dofs on a plane (always for Symmetry)
    Vec3 planePoint = Vec3::Zero();
    Vec3 planeNormal = Vec3(0, 0, 1);    // not zero; as the file gives it

    bool operator==(const SupportSpec&) const = default;
};

struct LoadSpec {
    LoadKind kind = LoadKind::Pressure;
    std::string surface;                 // Pressure
    std::optional<Vec3> near;            // Pressure: one region; unset: all kept regions of surface
    double value = 0.0;                  // Pressure, along S_u x S_v when positive
    double waterLevel = 0.0;             // Hydrostatic: z of the water plane
    double density = 1025.0;             // Hydrostatic: sea water
    double g = 9.81;                     // Hydrostatic
    Vec3 acceleration = Vec3(0, 0, -9.81);  // Gravity
    Vec3 point = Vec3::Zero();           // Force: applied at the nearest node
    Vec3 force = Vec3::Zero();           // Force

    bool operator==(const LoadSpec&) const = default;
};

struct LoadCaseSpec {
    std::string name;
    std::vector<LoadSpec> loads;

    bool operator==(const LoadCaseSpec&) const = default;
};

// The "analysis" section: supports and load cases ("loads": one case named LOAD1; "cases": named).
struct AnalysisSpec {
    std::vector<SupportSpec> supports;
    std::vector<LoadCaseSpec> cases;
    bool namedCases = false;             // written back as "cases" rather than "loads"

    bool empty() const { return supports.empty() && cases.empty(); }
    bool operator==(const AnalysisSpec&) const = default;
};

struct Model {
    int schema = kModelSchemaVersion;
    std::string name;
    std::string units = "m";
    std::optional<double> tolerance;  // absolute; default 1e-9 x bounding-box diagonal
    std::vector<CurveSpec> curves;    // in file order
    std::vector<SurfaceSpec> surfaces;
    std::vector<MaterialSpec> materials;  // in file order
    std::vector<OperationSpec> operations;
    std::optional<AnalysisSpec> analysis;
    std::vector<ExportSpec> exports;

    const CurveSpec* findCurve(const std::string& name) const;
    const SurfaceSpec* findSurface(const std::string& name) const;
    const MaterialSpec* findMaterial(const std::string& name) const;
    // Same in every field a model file holds.
    bool operator==(const Model&) const = default;
};

// Reads and validates a model file. Every error names the file, the JSON path and what was
// expected; references between entries are checked; numbers must be finite. Throws ModelError.
Model readModelFile(const std::string& path);
// Same from text; `fileName` is used in messages only.
Model parseModel(const std::string& text, const std::string& fileName);
// The model as JSON text that parseModel reads back to the same model.
std::string writeModelJson(const Model& model);

// A curve or surface built in code, checked exactly as readModelFile checks one in a file
// (surfaces may name the curves of `model`): returned as a model file would give it back.
// Throws ModelError with the reader's message, naming `fileName` and the JSON path, e.g.
// `deck.json: surfaces.column.radius: must be > 0, got 0`. operations.h has the same for
// operations (checkedOperation).
CurveSpec checkedCurve(const CurveSpec& curve, const std::string& fileName);
SurfaceSpec checkedSurface(const SurfaceSpec& surface, const Model& model, const std::string& fileName);
// The same for one material (path "materials.<name>") and for the whole "analysis" section
// (surfaces named in it must be surfaces of `model`), e.g.
// `deck.json: materials.S355.nu: must be in (-1, 0.5), got 0.7`.
MaterialSpec checkedMaterial(const MaterialSpec& material, const std::string& fileName);
AnalysisSpec checkedAnalysis(const AnalysisSpec& analysis, const Model& model, const std::string& fileName);

// Whether `name` is a surface of the model: one of model.surfaces or the result of one of
// model.operations' Booleans.
bool modelHasSurface(const Model& model, const std::string& name);
// The index of the Boolean operation whose result is `name`, or nothing (a surface of
// model.surfaces, or no surface).
std::optional<std::size_t> booleanProducing(const Model& model, const std::string& name);
// Every surface name in evaluation order: model.surfaces, then the Booleans' results.
std::vector<std::string> allSurfaceNames(const Model& model);

// The model curves a surface uses: a Coons patch's sides, its trimming curves, its size field's
// curve attractors (each once, in that order).
std::vector<std::string> curvesUsedBy(const SurfaceSpec& surface);
// The curves that bound or trim it (Coons sides, trim loops and cracks): those whose nodes its
// mesh shares with the other surfaces using them.
std::vector<std::string> boundingCurves(const SurfaceSpec& surface);

// Absolute tolerance: model.tolerance, else 1e-9 x the diagonal of the box of all the
// model's defining points (0 extent gives 1e-9).
double modelTolerance(const Model& model);

// Segments a curve is cut into: `segments`, or one per piece of a polyline without it.
int curveSegmentCount(const CurveSpec& curve);

// Faces the structured meshes of the model's surfaces will have (before operations), counted
// from the segment numbers without building anything; saturates instead of overflowing.
double estimatedFaceCount(const Model& model);

}  // namespace shellforge
