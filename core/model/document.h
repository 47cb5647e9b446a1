#pragma once
// Evaluation of a model: curves and surfaces built, surfaces meshed, operations run in order.
// The same code path serves the CLI, the GUI and the tests.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/curve.h"
#include "geometry/surface.h"
#include "io/mesh_io.h"
#include "mesh/facet_repair.h"
#include "mesh/frontal_remesh.h"
#include "mesh/frontal_surface.h"
#include "mesh/quality.h"
#include "mesh/shell_mesh.h"
#include "model/model.h"
#include "ops/extrude.h"
#include "ops/intersect.h"
#include "ops/mesh_boolean.h"

namespace shellforge {

class EvaluationCache;  // model/evaluation_cache.h
struct PlacedFacets;    // model/evaluation_cache.h

struct EvaluatedSurface {
    std::string name;
    std::shared_ptr<const Surface> surface;  // null for a faceted surface (kind mesh, a Boolean's result)
    ShellMesh mesh;
    // Index of the first extrude operation that changed the mesh: from then on part of the mesh
    // is off the exact surface, so it can no longer be intersected.
    std::optional<std::size_t> extrudedBy;
    // A faceted surface read from a file: what was read and repaired (shared by copies).
    std::shared_ptr<const FacetImportReport> import;
    // A surface meshed by the frontal mesher: its size field (shared by copies; it refers to the
    // evaluation's curves) and what the mesher did.
    std::shared_ptr<const SizeField> sizeField;
    std::optional<FrontalSurfaceReport> frontal;
    // A faceted surface read from a file through an evaluation cache: its repaired facets in
    // the file's frame and the placement applied to them (shared by copies; null without a
    // cache). Kept as read: an operation that changes the mesh does not clear it, so whoever
    // relies on it checks the mesh against it.
    std::shared_ptr<const PlacedFacets> facets;
};

// An intersection of two faceted surfaces: the curves imprinted on both, and where each region
// of one lies with respect to the other (by its generalized winding number).
struct FacetIntersectOutcome {
    int curves = 0;
    int splitTrianglesA = 0, splitTrianglesB = 0;
    std::vector<RegionSide> sideA, sideB;  // [region id] after the operation
    ImprintTimes times;
    std::vector<std::string> warnings;
};

// What operation i of the model did (Evaluation::operations[i]).
struct OperationResult {
    double seconds = 0.0;
    std::optional<IntersectOutcome> intersect;  // for an IntersectSpec: curves, timings, quality
    std::optional<FacetIntersectOutcome> facetIntersect;  // for an IntersectSpec of faceted surfaces
    std::optional<ExtrudeResult> extrude;       // for an ExtrudeSpec: faces, rings, timings, quality
    std::optional<BooleanResult> boolean;       // for a BooleanSpec: counts, volume, timings (mesh left empty)
    std::optional<RegionRemeshResult> remesh;   // for a RemeshSpec: faces, timings, quality
};

struct Evaluation {
    // Curves are shared: Coons patches refer to them, and copies of an evaluation share them.
    std::vector<std::pair<std::string, std::shared_ptr<const Curve>>> curves;
    std::vector<EvaluatedSurface> surfaces;  // in model order
    std::vector<OperationResult> operations;
    double tolerance = 0.0;
    double meshSeconds = 0.0;

    const EvaluatedSurface* findSurface(const std::string& name) const;
    EvaluatedSurface* findSurface(const std::string& name);
};

struct EvaluateOptions {
    std::string fileName = "model";  // for messages
    // Where the relative paths of faceted surfaces' files start; empty: the folder of fileName.
    std::string modelFolder;
    double maxFaces = 50e6;          // refuse models whose structured meshes would be larger
    // Mesh only this surface (the others are built, not meshed: they decide the nodes of the
    // curves they share with it). Empty: every surface. For a model without operations.
    std::string meshOnly;
    // Faceted files' repairs kept between evaluations (EditableDocument's); null: every
    // faceted file is read and repaired. The evaluation is the same either way.
    EvaluationCache* cache = nullptr;
};

// Builds and meshes everything and runs the operations. Throws ModelError naming the file, the
// JSON path and the reason (geometry errors, meshing errors, operations that cannot run);
// nothing is returned then.
Evaluation evaluateModel(const Model& model, const EvaluateOptions& options = {});

// Throws ModelError when the model's structured meshes would have more faces than
// options.maxFaces (estimatedFaceCount), before anything is built.
void checkFaceLimit(const Model& model, const EvaluateOptions& options);

// Runs operation `index` of the model on `evaluation` (whose surfaces are meshed and whose
// earlier operations have run) and appends its result. Throws ModelError naming the file,
// `operations[index]` and the reason, whatever module refused it; on failure the evaluation
// is left as it was (meshes, regions and results).
// With `cache`, a Boolean of faceted surfaces read from files may run through its LiveBoolean
// (model/evaluation_cache.h): the same result as without.
void applyOperation(const Model& model, std::size_t index, Evaluation& evaluation,
                    const std::string& fileName, EvaluationCache* cache = nullptr);

// The kept faces (regions not removed) of the named surfaces (all when empty) as one indexed
// mesh with a group per region named "<surface>_r<id>". Nodes of different surfaces closer than
// `mergeDistance` are written once, so surfaces that share boundary curves give a conforming
// mesh. Only vertices on boundary or trimming edges are candidates, so this is linear in size.
IndexedMesh flattenSurfaces(const Evaluation& evaluation, const std::vector<std::string>& names,
                            double mergeDistance);

// Quality over a surface's kept faces.
QualityStats surfaceQuality(const ShellMesh& mesh);

// A surface's face counts as the report, the GUI and the export state them: live faces only
// (faces deleted by local edits and not yet collected are not counted), per region (indexed by
// region id, removed regions included) and in total over the regions that are kept. O(faces).
struct FaceCounts {
    std::vector<std::size_t> regionFaces;  // [region id]: live faces in that region
    std::vector<double> regionArea;        // [region id]: their area
    std::size_t kept = 0;                  // live faces of regions not removed
    std::size_t removed = 0;               // live faces of removed regions
    double keptArea = 0.0;                 // area of the kept faces, summed region by region
};
FaceCounts faceCounts(const ShellMesh& mesh);

// The warnings of an evaluation's operations, as the CLI prints them after "warning: <file>: ":
// "operations[i]: <warning>" for each operation i >= `first`, in order. Never throws.
std::vector<std::string> operationWarnings(const Evaluation& evaluation, std::size_t first = 0);

// The repairs and defects of the faceted surfaces' files, as the CLI prints them:
// "surfaces.<name>: <warning>" in surface order. Never throws.
std::vector<std::string> importWarnings(const Evaluation& evaluation);

}  // namespace shellforge
