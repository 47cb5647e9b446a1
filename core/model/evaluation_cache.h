#pragma once
// What evaluation keeps between evaluations of a document being edited, so that a drag of a
// faceted surface (an edit of its "transform" only) neither reads nor repairs its file again,
// and a Boolean of two such surfaces re-runs through a LiveBoolean (ops/live_boolean.h) whose
// indexes were built at the first step of the drag.
//
//   - Faceted files: the repaired facets in the file's own frame (the placement is applied after
//     the repair, by evaluation), keyed by the absolute path and the weld tolerance in that
//     frame, and checked against the file's size and modification time at every look-up: a file
//     changed on disk is read again.
//   - Booleans, keyed by their result's name: the operands' cached files and placements at the
//     last evaluation, and once exactly one operand's placement changed, a LiveBoolean with the
//     other operand fixed (which may be any surface: a Boolean's result, a file). A step goes
//     through it only when the operands evaluation hands over are, point for point, the fixed
//     operand it holds and its moving operand's file placed by the new motion: then its result is
//     what booleanMeshes gives for them (the same kept triangles; only the order of the triangles
//     and the numbering of new points may differ). Anything else is computed from scratch by
//     booleanMeshes.
//
// Bounded by retainOnly(): the EditableDocument keeps the files of its current surfaces and the
// Booleans of its current operations. Memory: per file its repaired facets and their ShellMesh
// (about as much again as the placed surface's mesh), per live Boolean LiveBoolean's copies of
// the operands and its indexes. No Qt; not thread-safe (one evaluation at a time).
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>

#include "mesh/facet_repair.h"
#include "mesh/shell_mesh.h"
#include "model/model.h"
#include "ops/live_boolean.h"

namespace shellforge {

// A faceted file repaired in its own frame, and its facets as a ShellMesh in that frame
// (buildFacetShell(repaired.mesh)): edge flags and regions depend on the triangles only, so
// placing the surface is a copy with moved points (placedShell).
struct RepairedFile {
    RepairedFacets repaired;
    ShellMesh shell;
};

// A faceted surface's facets as its file gave them, and the motion that places them in the
// model (evaluation's EvaluatedSurface::facets).
struct PlacedFacets {
    std::shared_ptr<const RepairedFile> file;
    RigidMotion placement;
};

// `shell` with every vertex moved by `motion` and its face index deferred (built when first
// needed, ShellMesh::deferFaceIndex): the ShellMesh that buildFacetShell gives for the moved
// facets (same vertices, faces, flags, regions). Never throws but std::bad_alloc. O(n) (plus a
// copy unless moved in; O(n log n) later if its index is asked for).
ShellMesh placedShell(ShellMesh shell, const RigidMotion& motion);

// The motion of a faceted surface's "transform": p -> R (s p - c) + c + t as the arithmetic of
// RigidMotion (linear part s R, translation c - R c + t; exactly s p + t without a rotation).
// Never throws. O(1).
RigidMotion placementMotion(const MeshTransform& transform);

// The file at `path` read and repaired (readPolygonSoup + repairFacets) and its shell built,
// for the cache. Throws their errors, which name the file. O(file).
std::shared_ptr<const RepairedFile> readAndRepair(const std::string& path, double weldTolerance);

class EvaluationCache {
public:
    struct Stats {
        int fileRepairs = 0;    // files read and repaired (cache misses)
        int fileHits = 0;       // look-ups answered from the cache
        int liveBuilds = 0;     // LiveBooleans built (the first step of a drag)
        int liveSteps = 0;      // Booleans computed through a LiveBoolean
        int freshBooleans = 0;  // Booleans computed by booleanMeshes
        int previews = 0;       // Booleans computed without the quality pass (setPreview)
    };

    EvaluationCache() = default;
    EvaluationCache(const EvaluationCache&) = delete;
    EvaluationCache& operator=(const EvaluationCache&) = delete;

    // The repaired facets of the file at `path` (as evaluation resolved it) welded within
    // `weldTolerance` (in the file's frame): the cached ones while the file has the size and
    // modification time they were read with, else read and repaired again. Throws the readers'
    // and the repair's errors (naming the file); the cache is then unchanged. O(1) plus a file
    // status on a hit, O(file) on a miss.
    std::shared_ptr<const RepairedFile> repairedFile(const std::string& path, double weldTolerance);

    // a op b for the Boolean whose result is named `result`. keptA and keptB are what
    // booleanMeshes would be given (keptFacets of the operands' meshes); placedA and placedB the
    // operands' file facets (null for a surface not read from a file, which then is never the
    // moving one). Limits: the first operand of a difference moving, or both operands moving
    // at once, are computed afresh at every step; the first operand of a union or intersection
    // moving runs as b op a, so faces the two share in one plane (an exact coincidence, rare in
    // a drag) come from b's triangulation of them rather than a's. Through the LiveBoolean
    // when the file comment's condition holds, else booleanMeshes(keptA, keptB, op, names).
    // Throws BooleanError as booleanMeshes does; the cache stays usable (its LiveBoolean
    // serves the next motion). O(n) checks plus the Boolean (see LiveBoolean::apply).
    BooleanResult boolean(const std::string& result, BooleanOperation op, const FacetMesh& keptA,
                          const FacetMesh& keptB, const PlacedFacets* placedA,
                          const PlacedFacets* placedB, const std::array<std::string, 2>& names);

    // Preview on (EditableDocument::beginDrag): boolean() skips the quality pass (the planar
    // re-mesh of booleanMeshes, LiveBoolean::Pass::Preview), whether it runs through a
    // LiveBoolean or afresh: the same kept surface and volume, the imprint's slivers kept, the
    // quality figures those of the unpassed mesh. Off (the default) gives booleanMeshes'
    // result. Whoever turns it on re-runs what it computed once it is off again. Never throws.
    void setPreview(bool on) { m_preview = on; }
    bool preview() const { return m_preview; }

    // Drops the files not among `files` (by identity) and the Booleans whose result is not in
    // `booleanResults`. Never throws. O(entries log entries).
    void retainOnly(const std::set<const RepairedFile*>& files,
                    const std::set<std::string>& booleanResults);
    void clear();

    const Stats& stats() const { return m_stats; }

private:
    struct FileEntry {
        std::uintmax_t size = 0;
        std::int64_t modified = 0;  // file time ticks
        std::shared_ptr<const RepairedFile> file;
    };
    struct BooleanEntry {
        BooleanOperation operation = BooleanOperation::Union;
        std::array<std::shared_ptr<const RepairedFile>, 2> files;
        std::array<RigidMotion, 2> motions;  // of the last evaluation
        int moving = -1;                     // the operand the LiveBoolean moves
        std::unique_ptr<LiveBoolean> live;
    };

    // The LiveBoolean for moving operand `moving` (built when needed), or null when the
    // operands are not what it can compute exactly.
    LiveBoolean* liveFor(BooleanEntry& entry, int moving,
                         const std::array<const FacetMesh*, 2>& kept,
                         const std::array<const PlacedFacets*, 2>& placed,
                         const std::array<std::string, 2>& names);

    std::map<std::pair<std::string, double>, FileEntry> m_files;
    std::map<std::string, BooleanEntry> m_booleans;
    Stats m_stats;
    bool m_preview = false;
};

}  // namespace shellforge
