#include "model/evaluation_cache.h"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "io/facet_readers.h"
#include "mesh/facet_shell.h"
#include "ops/internal/boolean_stages.h"

namespace shellforge {

namespace {

bool sameMotion(const RigidMotion& x, const RigidMotion& y) {
    return x.rotation == y.rotation && x.translation == y.translation;
}

bool sameFacets(const FacetMesh& x, const FacetMesh& y) {
    return x.points == y.points && x.triangles == y.triangles;
}

// `kept` is `own` moved by `motion`, point for point (the arithmetic of movedMesh). O(n).
bool isPlaced(const FacetMesh& kept, const FacetMesh& own, const RigidMotion& motion) {
    if (kept.points.size() != own.points.size() || kept.triangles != own.triangles) return false;
    for (std::size_t i = 0; i < own.points.size(); ++i)
        if (kept.points[i] != motion(own.points[i])) return false;
    return true;
}

// The result of b op a restated as a op b: union and intersection keep the same triangles
// whichever operand comes first, except where the two share faces in one plane (kept once,
// from the first operand: then from b's triangulation of them, not a's; same surface and
// volume); the per-operand counts and sources change sides.
void swapOperands(BooleanResult& r) {
    std::swap(r.regionsA, r.regionsB);
    std::swap(r.keptRegionsA, r.keptRegionsB);
    for (MeshSource& s : r.source) s = s == MeshSource::A ? MeshSource::B : MeshSource::A;
}

}  // namespace

RigidMotion placementMotion(const MeshTransform& transform) {
    RigidMotion m;
    m.rotation = transform.scale * Eigen::Matrix3d::Identity();
    m.translation = transform.translate;
    if (transform.rotateDeg != 0.0) {
        const Eigen::Matrix3d rotation =
            Eigen::AngleAxisd(transform.rotateDeg * M_PI / 180.0, transform.rotateAxis.normalized())
                .toRotationMatrix();
        m.rotation = transform.scale * rotation;
        m.translation =
            transform.rotateCenter - rotation * transform.rotateCenter + transform.translate;
    }
    return m;
}

std::shared_ptr<const RepairedFile> readAndRepair(const std::string& path, double weldTolerance) {
    auto file = std::make_shared<RepairedFile>();
    file->repaired = repairFacets(readPolygonSoup(path), weldTolerance);
    file->shell = buildFacetShell(file->repaired.mesh).mesh;
    return file;
}

ShellMesh placedShell(ShellMesh shell, const RigidMotion& motion) {
    shell.moveVertices(motion);  // the face index deferred: a dragged operand is rarely queried
    return shell;
}

std::shared_ptr<const RepairedFile> EvaluationCache::repairedFile(const std::string& path,
                                                                  double weldTolerance) {
    namespace fs = std::filesystem;
    std::error_code error;
    const fs::path absolute = fs::absolute(path, error);
    const std::uintmax_t size = error ? 0 : fs::file_size(absolute, error);
    const auto modified = error ? fs::file_time_type{} : fs::last_write_time(absolute, error);
    // A file that cannot be looked at is read as usual, for the reader's message; never cached.
    if (error) return readAndRepair(path, weldTolerance);
    const auto key = std::make_pair(absolute.lexically_normal().string(), weldTolerance);
    const std::int64_t ticks = modified.time_since_epoch().count();
    if (auto it = m_files.find(key);
        it != m_files.end() && it->second.size == size && it->second.modified == ticks) {
        ++m_stats.fileHits;
        return it->second.file;
    }
    auto file = readAndRepair(path, weldTolerance);
    m_files[key] = FileEntry{size, ticks, file};
    ++m_stats.fileRepairs;
    return file;
}

LiveBoolean* EvaluationCache::liveFor(BooleanEntry& entry, int moving,
                                      const std::array<const FacetMesh*, 2>& kept,
                                      const std::array<const PlacedFacets*, 2>& placed,
                                      const std::array<std::string, 2>& names) {
    const auto m = std::size_t(moving), fixed = 1 - m;
    const RigidMotion& motion = placed[m]->placement;
    // Only what booleanMeshes would be given: the fixed operand must be what the LiveBoolean
    // holds, and the moving one its file placed (no operation changed it) as the LiveBoolean
    // moves it.
    if (entry.live && entry.moving == moving && sameFacets(entry.live->a(), *kept[fixed]))
        return isPlaced(*kept[m], entry.live->b(), motion) ? entry.live.get() : nullptr;
    entry.live.reset();
    // The file's facets numbered as keptFacets numbers the placed surface's mesh: that
    // numbering depends on the triangles only, not on where the points are.
    FacetMesh own = keptFacets(placed[m]->file->shell);
    if (!isPlaced(*kept[m], own, motion)) return nullptr;
    entry.live = std::make_unique<LiveBoolean>(*kept[fixed], std::move(own),
                                               std::array<std::string, 2>{names[fixed], names[m]});
    entry.moving = moving;
    ++m_stats.liveBuilds;
    return entry.live.get();
}

BooleanResult EvaluationCache::boolean(const std::string& result, BooleanOperation op,
                                       const FacetMesh& keptA, const FacetMesh& keptB,
                                       const PlacedFacets* placedA, const PlacedFacets* placedB,
                                       const std::array<std::string, 2>& names) {
    m_stats.previews += m_preview;
    const auto fresh = [&] {
        ++m_stats.freshBooleans;
        boolean_internal::BooleanStages stages;
        stages.qualityPass = !m_preview;
        return boolean_internal::booleanMeshesWithStages(keptA, keptB, op, names, stages);
    };
    if (!placedA && !placedB) {
        m_booleans.erase(result);
        return fresh();
    }
    // An operand not read from a file (a Boolean's result, a patch) can only be the fixed one;
    // liveFor compares it with what the LiveBoolean holds.
    const std::array<const PlacedFacets*, 2> placed{placedA, placedB};
    BooleanEntry& entry = m_booleans[result];
    std::array<std::shared_ptr<const RepairedFile>, 2> files;
    std::array<RigidMotion, 2> motions;
    std::array<bool, 2> moved{false, false};
    for (std::size_t k = 0; k < 2; ++k) {
        if (!placed[k]) continue;
        files[k] = placed[k]->file;
        motions[k] = placed[k]->placement;
        moved[k] = !sameMotion(entry.motions[k], motions[k]);
    }
    const bool sameOperands = entry.operation == op && entry.files == files;
    // Recorded before computing: whichever way this step ends, the next one compares with it
    // (the choice of the moving operand only; what is computed is checked in liveFor).
    entry.motions = motions;
    if (!sameOperands) {
        entry.operation = op;
        entry.files = files;
        entry.live.reset();
        return fresh();
    }
    // One operand moved, the other stayed: the drag. The first operand of a difference cannot
    // be the moving one (LiveBoolean computes fixed op moving), so it is computed afresh.
    const int moving = moved[0] && moved[1] ? -1 : moved[1] ? 1 : moved[0] ? 0 : entry.moving;
    if (moving < 0 || !placed[std::size_t(moving)] ||
        (moving == 0 && op == BooleanOperation::Difference))
        return fresh();
    LiveBoolean* live = liveFor(entry, moving, {&keptA, &keptB}, placed, names);
    if (!live) return fresh();
    BooleanResult r = live->apply(op, motions[std::size_t(moving)],
                                  m_preview ? LiveBoolean::Pass::Preview : LiveBoolean::Pass::Final);
    ++m_stats.liveSteps;
    if (moving == 0) swapOperands(r);
    return r;
}

void EvaluationCache::retainOnly(const std::set<const RepairedFile*>& files,
                                 const std::set<std::string>& booleanResults) {
    for (auto it = m_files.begin(); it != m_files.end();)
        it = files.count(it->second.file.get()) ? std::next(it) : m_files.erase(it);
    for (auto it = m_booleans.begin(); it != m_booleans.end();)
        it = booleanResults.count(it->first) ? std::next(it) : m_booleans.erase(it);
}

void EvaluationCache::clear() {
    m_files.clear();
    m_booleans.clear();
}

}  // namespace shellforge
