#pragma once
// EditableDocument: a Model being edited, plus its evaluation cached per stage, so that an edit
// re-runs only what it touches. This is what the GUI edits; it has no Qt in it.
//
// Stages, in the order evaluateModel() runs them:
//   - "curve C built", one per curve;
//   - "surface S meshed", one per surface (its structured mesh before any operation);
//   - one per operation, in model order.
// An edit of curve C invalidates C, every surface whose boundary uses C, and every operation
// from the first one that involves an invalidated surface; an edit of surface S likewise. An
// edit of operation i invalidates operations i, i+1, ... evaluate() recomputes the invalid
// stages only and gives the same meshes as a fresh evaluateModel() of the same model (the
// tests check vertex positions and regions).
//
// Validation: edits check what they make as the model reader checks a file (checkedCurve,
// checkedSurface, checkedOperation), so a refused edit gets the message a model file would.
//
// Failure: evaluate() never throws for bad model content. It returns false and keeps the
// message (ModelError text, the same as evaluateModel() gives); the model edit stays, the last
// good Evaluation stays available and unchanged, and the stages that did compute stay cached.
//
// Limits written where a reader meets them:
//   - Operations run through applyOperation() (document.h), the code evaluateModel() uses, and
//     are assumed to change only the surfaces they name: an operation's stage keeps copies of
//     those surfaces' meshes after it.
//   - A model without an explicit tolerance gets 1e-9 x its bounding-box diagonal, which moves
//     with every drag. Tolerance only decides welding and validity at that scale, so cached
//     stages are kept while it stays within a factor of 2 of the one they were built with.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "geometry/stopwatch.h"
#include "model/document.h"
#include "model/evaluation_cache.h"
#include "model/handles.h"
#include "model/model.h"
#include "model/model_patterns.h"

namespace shellforge {

class EditableDocument {
public:
    struct Stats {
        int curvesBuilt = 0;
        int surfacesMeshed = 0;
        int operationsRun = 0;
        double seconds = 0.0;
    };

    EditableDocument();
    explicit EditableDocument(Model model, EvaluateOptions options = {});
    EditableDocument(const EditableDocument&) = delete;
    EditableDocument& operator=(const EditableDocument&) = delete;

    const Model& model() const { return m_model; }
    // A new document (open, new): every stage and the last good evaluation are dropped.
    void setModel(Model model);
    // The same document in another state (undo, redo): stages of curves, surfaces and
    // operations equal to the current ones (and not depending on changed ones) are kept, and
    // so is the last good evaluation.
    void replaceModel(const Model& model);

    const EvaluateOptions& options() const { return m_options; }
    // fileName appears in every message; changing it does not invalidate anything.
    void setFileName(const std::string& fileName) { m_options.fileName = fileName; }
    // The folder relative faceted files are found from: open() sets it to the file's folder,
    // and it stays so for the session (save() rewrites the paths for the saved file's folder,
    // so the model in memory, its undo states included, keeps meaning the same files).
    void setModelFolder(const std::string& folder) { m_options.modelFolder = folder; }
    const std::string& modelFolder() const { return m_options.modelFolder; }

    // Reads a model file (readModelFile: throws ModelError, the document unchanged) and makes
    // it the document, named after the file for messages. Does not evaluate.
    void open(const std::string& path);
    // writeModelJson + writeFileAtomically: throws MeshIoError, the file at path untouched.
    // Writes the model, with the relative files of faceted surfaces rewritten to name the same
    // files from `path`'s folder.
    void save(const std::string& path) const;

    // --- edits. Each changes the model at once and invalidates what depends on it; none
    // evaluates. Unknown names, keys or indices throw ModelError naming the field; a value a
    // model file could not hold (not finite, a radius <= 0, segments < 1, ...) throws the
    // reader's ModelError (file name, JSON path, what was expected). The model is then
    // unchanged.
    // key: "points" (line, polyline, spline), "start", "end", "center", "normal" (arc),
    // "control" (bezier, nurbs). index: the point's index in the list (0 for single points).
    void setCurvePoint(const std::string& curve, const std::string& key, int index, const Vec3& p);
    void setCurveSegments(const std::string& curve, int segments);
    // key: radius, height, radius_base, radius_top, major_radius, minor_radius.
    void setSurfaceParameter(const std::string& surface, const std::string& key, double value);
    // key: center, axis, origin, u, v.
    void setSurfaceVector(const std::string& surface, const std::string& key, const Vec3& value);
    void setSurfaceSegments(const std::string& surface, int nu, int nv);
    // The mesher of a surface ("mesh": {"type": ...}); the same kind again changes nothing.
    // Structured -> frontal: a uniform size, the mean 3D edge length (meanEdgeLength,
    // mesh/quality.h) of the surface's mesh as its stage meshed it (or, with the stage not
    // evaluated since an edit, as the last good evaluation holds it, after its operations), the
    // segments cleared; throws ModelError when there is no mesh to measure (evaluate first).
    // Frontal -> structured: segments from the default size (structuredSegmentsForSize,
    // mesh/structured_mesh.h; a Coons patch keeps its curves'), the size field and passes
    // dropped; the surface's geometry comes from the same place as the mesh above. A trimmed
    // surface is refused with the reader's message (a trim needs the frontal mesher), and so is
    // a faceted surface (it has the faces of its file) whichever the kind.
    void setSurfaceMesher(const std::string& surface, MesherKind kind);
    // The size field ("mesh.size") and adaptive passes ("mesh.passes") of a frontal surface,
    // checked as the reader checks them; a structured surface is refused (switch it first).
    void setFrontalSize(const std::string& surface, const SizeFieldSpec& size);
    void setFrontalPasses(const std::string& surface, int passes);
    // Inserts at `index` (default: at the end), checked by checkedOperation (operations.h).
    // Appends a new surface (a faceted import, a primitive), checked as the reader checks one;
    // its name must be new (no surface and no Boolean result has it).
    void addSurface(const SurfaceSpec& surface);
    // Appends a new curve (the creation tools), checked as the reader checks one and then built
    // as evaluation builds it (with the tolerance of the model with the curve), so a curve the
    // CLI would refuse (a line of two equal points, three points on one line for an arc) is
    // refused here with evaluateModel's message (`<file>: curves.<name>: ...`). Its name must be
    // new. O(one curve build).
    void addCurve(const CurveSpec& curve);
    // Appends several new curves and surfaces as one edit (copies, mirrors, arrays:
    // placedCopies, model_patterns.h): names new and distinct, each curve checked and built as
    // addCurve does it, then each surface checked as addSurface does (it may name the new
    // curves). Throws the first ModelError, the model unchanged. O(curve builds).
    void addEntities(const std::vector<CurveSpec>& curves, const std::vector<SurfaceSpec>& surfaces);
    // Moves existing curves and surfaces in place (movedEntities, model_patterns.h), checked as
    // the reader checks the whole file; throws its ModelError, the model unchanged. O(model).
    void moveEntities(const EntitySet& set, const Placement& placement);
    // Deletes the entities and everything depending on them (withoutEntities,
    // model_patterns.h); the result is checked as the reader checks the file (ModelError, the
    // model unchanged, if it were refused). Stages of what stays are kept. O(model).
    void removeEntities(const EntitySet& roots);
    void addOperation(const OperationSpec& op, std::optional<std::size_t> index = std::nullopt);
    void removeOperation(std::size_t index);
    // The size field and adaptive passes of the remesh operation at `index`, checked by
    // checkedOperation (the reader's messages, "operations[i].size..."); another kind of
    // operation, or no operation there, throws ModelError. That operation and the later ones
    // re-run at the next evaluation.
    void setRemeshSize(std::size_t index, const SizeFieldSpec& size, int passes);
    // Materials: adds `material`, or replaces the one of that name, checked by checkedMaterial.
    // removeMaterial refuses one that a set_attributes operation names (the file would not read).
    void setMaterial(const MaterialSpec& material);
    void removeMaterial(const std::string& name);
    // The "analysis" section as a whole, checked by checkedAnalysis; an empty one removes the
    // section. Cases are written as named "cases" once there is more than one, or one not
    // called LOAD1 (a "loads" list is one case, LOAD1). Neither edit invalidates a stage.
    void setAnalysis(AnalysisSpec analysis);
    // Shorthands over setAnalysis: a support at the end; a load at the end of case `caseName`
    // (a new case at the end when none has that name); removals and replacements by index, a case going with
    // its last load (the reader wants at least one load per case).
    void addSupport(const SupportSpec& support);
    void removeSupport(std::size_t index);
    void addLoad(const std::string& caseName, const LoadSpec& load);
    void removeLoad(std::size_t caseIndex, std::size_t loadIndex);
    // In place (the same index, the same case): an edited support or load.
    void replaceSupport(std::size_t index, const SupportSpec& support);
    void replaceLoad(std::size_t caseIndex, std::size_t loadIndex, const LoadSpec& load);

    // Every draggable point of the model (modelHandles, handles.h), applying to this
    // document: the remesh operations' size fields included (HandleEntity::Operation; their
    // apply() replaces the operation's size field as setRemeshSize does, re-running that
    // operation and the later ones). A handle's apply() checks nothing: drags keep radii > 0
    // and zone boxes ordered by construction.
    std::vector<Handle> handles() const;

    // --- drags. Between beginDrag() and endDrag(), evaluate() computes previews: Booleans skip
    // their quality pass (EvaluationCache::setPreview: the same kept surface and volume, the
    // imprint's slivers kept, quality figures of the unpassed mesh), so that a drag step stays
    // interactive. The operation stages a preview computed are marked and keep no copies of
    // their meshes (each step runs them again, as the edit invalidates them); the first evaluate()
    // after endDrag() (or any evaluate() outside a drag, e.g. after an undo in mid-drag) runs
    // them again, so that evaluation() is then what a fresh evaluateModel() gives. endDrag()
    // returns whether such stages exist (the caller should evaluate() once more) and then
    // counts as an edit (revision() increases). Neither throws. O(operations).
    void beginDrag() { m_dragging = true; }
    bool endDrag();
    bool isDragging() const { return m_dragging; }

    // --- evaluation.
    // Recomputes the invalid stages. True on success (evaluation() is then the model's). On
    // failure false, error() says why, evaluation() is the previous good one (or null).
    bool evaluate();
    bool isEvaluated() const { return !m_dirty; }
    // The last good evaluation; null before the first success (or after setModel).
    const Evaluation* evaluation() const { return m_good ? &*m_good : nullptr; }
    // The evaluation to display: the last good one; when there is none yet, what the last
    // failed evaluate() had computed before the failing stage (curves built, surfaces meshed,
    // the operations before it run); null before any evaluate().
    const Evaluation* displayEvaluation() const;
    // The message of the last evaluate(); empty after a success.
    const std::string& error() const { return m_error; }
    bool hasError() const { return !m_error.empty(); }
    // What the last evaluate() recomputed.
    const Stats& lastStats() const { return m_stats; }
    // What evaluation kept between evaluate() calls (model/evaluation_cache.h): the repaired
    // faceted files of the current surfaces and the LiveBooleans of the current Booleans, so
    // that dragging a faceted surface re-reads nothing and re-runs a Boolean of it with the
    // indexes of the drag's first step. Bounded: after every evaluate(), the files no current
    // surface stage uses and the Booleans the model no longer has are dropped.
    const EvaluationCache& cache() const { return m_cache; }
    // Off: every evaluate() reads and repairs the faceted files it re-meshes and runs Booleans
    // from scratch, as a fresh evaluateModel() does (for benchmarks and comparisons; the
    // results are the same). Turning it off empties the cache. On by default.
    void setCaching(bool on);
    // Increases with every edit (not with evaluation).
    std::uint64_t revision() const { return m_revision; }
    // One number per surface of evaluation(), in its order, that changes whenever that
    // surface's mesh or regions were recomputed: a viewer re-uploads only the surfaces whose
    // number changed since it last looked. Empty when there is no good evaluation.
    const std::vector<std::uint64_t>& surfaceVersions() const { return m_goodVersions; }

    // The curve of the last good evaluation nearest to p, if within maxDistance (the curves
    // sampled finely enough for picking: 256 pieces each).
    std::optional<std::string> nearestCurve(const Vec3& p, double maxDistance) const;

private:
    struct CurveStage {
        bool valid = false;
        std::shared_ptr<const Curve> curve;
    };
    struct SurfaceStage {
        bool valid = false;
        EvaluatedSurface surface;
    };
    struct OperationStage {
        bool valid = false;
        std::map<std::string, ShellMesh> after;  // the surfaces the operation changes (a Boolean: its result)
        OperationResult result;
        bool preview = false;  // computed during a drag (see beginDrag)
    };

    // Meshes moved out of m_good into the evaluation being built: (index there, index in m_good).
    using Borrowed = std::vector<std::pair<std::size_t, std::size_t>>;

    [[noreturn]] void fail(const std::string& path, const std::string& what) const;
    CurveSpec* curveSpec(const std::string& name);
    SurfaceSpec* surfaceSpec(const std::string& name);
    // The surface as meshed: its valid stage, else the last good evaluation's; null if neither.
    const EvaluatedSurface* meshedSurface(const std::string& name) const;
    // Throws the reader's ModelError for a faceted surface's "mesh" key.
    void refuseFaceted(const SurfaceSpec& s) const;
    void touched();
    void invalidateCurve(const std::string& name);
    void invalidateSurface(const std::string& name);
    // New versions for the surfaces an operation changed (it was removed or will run again).
    void forgetResultsOf(const OperationSpec& op);
    void invalidateOperationsFrom(std::size_t index);
    void invalidateAll();
    // Invalidates from the first operation stage a drag preview computed; false if none.
    bool invalidatePreviews();
    void replaceCurveSpec(const CurveSpec& spec);
    void replaceSurfaceSpec(const SurfaceSpec& spec);
    // The size field of the remesh operation at `index`, unchecked (a handle's edit); nothing
    // when there is no remesh operation there (a handle kept past another edit).
    void replaceRemeshSizeSpec(std::size_t index, const SizeFieldSpec& size);
    // The stages of evaluate(), in order.
    void checkStageTolerance(double tolerance);
    void buildCurves(double tolerance, Evaluation& ev);
    void meshSurfaces(double tolerance);
    std::size_t firstInvalidOperation() const;
    void gatherSurfaces(std::size_t first, Evaluation& ev, Borrowed& borrowed);
    void runOperations(std::size_t first, Evaluation& ev);
    bool finishEvaluation(Evaluation ev, const Borrowed& borrowed, const std::string& error,
                          SteadyClock::time_point start);

    // Drops from m_cache what the current surface stages and operations no longer use.
    void trimCache();

    EvaluationCache m_cache;  // before the stages: they may hold its files
    bool m_caching = true;
    bool m_dragging = false;
    Model m_model;
    EvaluateOptions m_options;
    std::map<std::string, CurveStage> m_curveStages;
    std::map<std::string, SurfaceStage> m_surfaceStages;
    std::vector<OperationStage> m_operationStages;  // one per model operation
    double m_stageTolerance = 0.0;  // tolerance the cached stages were built with (0: none)
    std::map<std::string, std::uint64_t> m_surfaceVersion;
    std::uint64_t m_nextVersion = 1;
    std::vector<std::uint64_t> m_goodVersions;
    std::optional<Evaluation> m_good;
    std::optional<Evaluation> m_partial;
    std::string m_error;
    bool m_dirty = true;
    Stats m_stats;
    std::uint64_t m_revision = 0;
};

}  // namespace shellforge
