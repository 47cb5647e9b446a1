// Regions, classification, selection and merging of the faceted Booleans (imprintMeshes is in
// internal/boolean_imprint.cpp).
#include "ops/mesh_boolean.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "geometry/stopwatch.h"
#include "mesh/quality.h"
#include "ops/internal/boolean_stages.h"
#include "ops/internal/mesh_adjacency.h"
#include "ops/internal/union_find.h"
#include "ops/planar_patch_remesh.h"

namespace shellforge {
namespace {

using boolean_internal::EdgeMates;
using boolean_internal::edgeMates;
using boolean_internal::UnionFind;

std::uint64_t undirectedKey(int u, int v) {
    if (u > v) std::swap(u, v);
    return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v);
}

// Components of triangles joined across edges with exactly two triangles, except `cut` edges.
MeshRegions components(const FacetMesh& m, const EdgeMates& mates,
                       const std::unordered_set<std::uint64_t>* cut) {
    // Points on a cut edge: the hash set is only asked about edges between two of them.
    std::vector<bool> onCut(cut ? m.points.size() : 0, false);
    if (cut)
        for (std::uint64_t e : *cut)
            onCut[std::size_t(e >> 32)] = onCut[std::size_t(e & 0xffffffffu)] = true;
    UnionFind uf(m.triangles.size());
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const auto& f = m.triangles[t];
        for (int k = 0; k < 3; ++k) {
            const int s = mates.mate[3 * t + std::size_t(k)];
            if (s < int(t)) continue;  // no mate, or joined from the mate's side
            const int u = f[std::size_t(k)], v = f[std::size_t((k + 1) % 3)];
            if (cut && onCut[std::size_t(u)] && onCut[std::size_t(v)] &&
                cut->count(undirectedKey(u, v)))
                continue;
            uf.join(int(t), s);
        }
    }
    MeshRegions out;
    out.regionOfTriangle.assign(m.triangles.size(), -1);
    std::vector<int> label(m.triangles.size(), -1);
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const int r = uf.find(int(t));
        if (label[std::size_t(r)] < 0) label[std::size_t(r)] = out.regionCount++;
        out.regionOfTriangle[t] = label[std::size_t(r)];
    }
    return out;
}

bool isClosed(const FacetMesh& m, const EdgeMates& mates) {
    if (m.triangles.empty()) return false;
    for (std::size_t h = 0; h < mates.mate.size(); ++h)
        if (mates.mate[h] < 0 || !mates.opposite[h]) return false;
    return true;
}

double triangleArea(const FacetMesh& m, const std::array<int, 3>& t) {
    const Vec3& a = m.points[std::size_t(t[0])];
    return 0.5 * (m.points[std::size_t(t[1])] - a).cross(m.points[std::size_t(t[2])] - a).norm();
}

}  // namespace

double meshVolume(const FacetMesh& mesh) {
    double v = 0.0;
    for (const auto& t : mesh.triangles)
        v += mesh.points[std::size_t(t[0])].dot(
            mesh.points[std::size_t(t[1])].cross(mesh.points[std::size_t(t[2])]));
    return v / 6.0;
}

double meshArea(const FacetMesh& mesh) {
    double a = 0.0;
    for (const auto& t : mesh.triangles) a += triangleArea(mesh, t);
    return a;
}

MeshRegions findRegions(const FacetMesh& mesh, const std::vector<std::array<int, 2>>& curveEdges) {
    std::unordered_set<std::uint64_t> cut;
    cut.reserve(curveEdges.size() * 2);
    for (const auto& e : curveEdges) cut.insert(undirectedKey(e[0], e[1]));
    const EdgeMates mates = edgeMates(mesh);
    MeshRegions out = components(mesh, mates, &cut);
    out.closed = isClosed(mesh, mates);
    return out;
}

namespace {
// Winding numbers of `mesh` at several points in one pass over its triangles (each triangle
// and its points are loaded once for all of them). Solid angles by Van Oosterom and Strackee.
std::vector<double> windingNumbers(const FacetMesh& mesh, const std::vector<Vec3>& samples) {
    std::vector<double> sum(samples.size(), 0.0);
    for (const auto& t : mesh.triangles) {
        const Vec3& pa = mesh.points[std::size_t(t[0])];
        const Vec3& pb = mesh.points[std::size_t(t[1])];
        const Vec3& pc = mesh.points[std::size_t(t[2])];
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const Vec3 a = pa - samples[i], b = pb - samples[i], c = pc - samples[i];
            const double la = a.norm(), lb = b.norm(), lc = c.norm();
            const double det = a.dot(b.cross(c));
            const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
            sum[i] += std::atan2(det, den);
        }
    }
    for (double& w : sum) w /= 2.0 * M_PI;  // 2 atan2 per triangle over 4 pi
    return sum;
}
}  // namespace

double windingNumber(const FacetMesh& mesh, const Vec3& p) { return windingNumbers(mesh, {p})[0]; }

std::vector<RegionSide> classifyRegions(const FacetMesh& imprinted, const MeshRegions& regions,
                                        const std::vector<Coincidence>& coincident,
                                        const FacetMesh& other) {
    return boolean_internal::classifyRegionsWith(
        imprinted, regions, coincident, [&](const std::vector<Vec3>& samples) {
            const std::vector<double> w = windingNumbers(other, samples);
            std::vector<bool> inside(w.size());
            for (std::size_t i = 0; i < w.size(); ++i) inside[i] = w[i] > 0.5;
            return inside;
        });
}

std::vector<RegionSide> boolean_internal::classifyRegionsWith(
    const FacetMesh& imprinted, const MeshRegions& regions,
    const std::vector<Coincidence>& coincident,
    const std::function<std::vector<bool>(const std::vector<Vec3>&)>& insideAt) {
    std::vector<int> best(std::size_t(regions.regionCount), -1);
    std::vector<double> bestArea(std::size_t(regions.regionCount), -1.0);
    for (std::size_t t = 0; t < imprinted.triangles.size(); ++t) {
        const int r = regions.regionOfTriangle[t];
        const double area = triangleArea(imprinted, imprinted.triangles[t]);
        if (area > bestArea[std::size_t(r)])
            bestArea[std::size_t(r)] = area, best[std::size_t(r)] = int(t);
    }
    std::vector<RegionSide> out(std::size_t(regions.regionCount), RegionSide::Outside);
    std::vector<Vec3> samples;
    std::vector<int> sampled;  // region of each sample
    for (int r = 0; r < regions.regionCount; ++r) {
        const int t = best[std::size_t(r)];
        if (t < 0) continue;
        const Coincidence c = coincident.empty() ? Coincidence::None : coincident[std::size_t(t)];
        if (c != Coincidence::None) {
            out[std::size_t(r)] =
                c == Coincidence::Same ? RegionSide::OnSame : RegionSide::OnOpposite;
            continue;
        }
        const auto& f = imprinted.triangles[std::size_t(t)];
        samples.push_back((imprinted.points[std::size_t(f[0])] +
                           imprinted.points[std::size_t(f[1])] +
                           imprinted.points[std::size_t(f[2])]) /
                          3.0);
        sampled.push_back(r);
    }
    const std::vector<bool> inside = insideAt(samples);
    for (std::size_t i = 0; i < inside.size(); ++i)
        out[std::size_t(sampled[i])] = inside[i] ? RegionSide::Inside : RegionSide::Outside;
    return out;
}

namespace {

bool keepFromA(BooleanOperation op, RegionSide s) {
    switch (op) {
        case BooleanOperation::Union:
            return s == RegionSide::Outside || s == RegionSide::OnSame;
        case BooleanOperation::Intersection:
            return s == RegionSide::Inside || s == RegionSide::OnSame;
        case BooleanOperation::Difference:
            return s == RegionSide::Outside || s == RegionSide::OnOpposite;
    }
    return false;
}

bool keepFromB(BooleanOperation op, RegionSide s) {
    return op == BooleanOperation::Union ? s == RegionSide::Outside : s == RegionSide::Inside;
}

std::string emptyMessage(BooleanOperation op, const std::string& a, const std::string& b) {
    switch (op) {
        case BooleanOperation::Union:
            return "the union of " + a + " and " + b + " is empty";
        case BooleanOperation::Intersection:
            return "the intersection of " + a + " and " + b + " is empty";
        case BooleanOperation::Difference:
            return "the difference " + a + " - " + b + " is empty";
    }
    return "the result is empty";
}

// Which result triangles are new (their input triangle was split into more than one piece), for
// the quality pass: the pieces per input triangle (saturating at 2) and the new triangles, found
// while the result is assembled rather than by a pass over it.
struct NewTriangles {
    std::vector<std::uint8_t> piecesA, piecesB;
    std::vector<int> triangles;  // ascending
    NewTriangles(const ImprintedPair& imprint, const FacetMesh& a, const FacetMesh& b)
        : piecesA(a.triangles.size(), 0), piecesB(b.triangles.size(), 0) {
        for (int s : imprint.sourceA) piecesA[std::size_t(s)] = std::uint8_t(std::min(2, piecesA[std::size_t(s)] + 1));
        for (int s : imprint.sourceB) piecesB[std::size_t(s)] = std::uint8_t(std::min(2, piecesB[std::size_t(s)] + 1));
    }
};

// f(0) and f(1), the two sides' work, on two threads when `parallel` (they must share nothing
// they write). If f(0) throws, the future's destructor waits for f(1) to end; f(1)'s error is
// reported only when f(0) succeeded, as in sequence.
template <class SideWork>
auto bothSides(bool parallel, const SideWork& f) {
    auto second = std::async(parallel ? std::launch::async : std::launch::deferred, [&] { return f(1); });
    auto first = f(0);
    return std::pair{std::move(first), second.get()};
}

// The triangles of the kept regions of one side, from the regions' sizes: the result's arrays
// are reserved once instead of growing by doubling (copies and fresh pages at 1M faces).
std::size_t keptTriangles(const MeshRegions& regions, const std::vector<bool>& keep) {
    std::size_t n = 0;
    for (int r : regions.regionOfTriangle) n += keep[std::size_t(r)];
    return n;
}

// Appends the kept triangles of one imprinted side to the result, by point index; the new ones
// are listed in `pieces`' list when given (`pieces`: that side's piece counts).
void appendKept(const FacetMesh& side, const std::vector<int>& source, const MeshRegions& regions,
                const std::vector<bool>& keep, bool flip, MeshSource tag, std::vector<int>& remap,
                const std::vector<std::uint8_t>* pieces, std::vector<int>* newTriangles,
                BooleanResult& result) {
    for (std::size_t t = 0; t < side.triangles.size(); ++t) {
        if (!keep[std::size_t(regions.regionOfTriangle[t])]) continue;
        std::array<int, 3> f = side.triangles[t];
        if (flip) std::swap(f[1], f[2]);
        for (int& v : f) {
            int& r = remap[std::size_t(v)];
            if (r < 0) {
                r = int(result.mesh.points.size());
                result.mesh.points.push_back(side.points[std::size_t(v)]);
            }
            v = r;
        }
        if (pieces && (*pieces)[std::size_t(source[t])] > 1)
            newTriangles->push_back(int(result.mesh.triangles.size()));
        result.mesh.triangles.push_back(f);
        result.source.push_back(tag);
        result.sourceTriangle.push_back(source[t]);
    }
}

// What the quality pass reads of a Boolean's result, per triangle asked (ops/planar_patch_remesh.h):
// computed from the result's sources and the inputs, no array over the result's triangles.
class BooleanPassInput final : public PatchRemeshInput {
public:
    BooleanPassInput(const NewTriangles& news, const FacetMesh& a, const FacetMesh& b, const BooleanResult& result)
        : m_a(a), m_b(b), m_result(result), m_new(news) {}
    const std::vector<int>& newTriangles() const override { return m_new.triangles; }
    bool isNew(int t) const override {
        const std::size_t s = std::size_t(m_result.sourceTriangle[std::size_t(t)]);
        return (fromA(t) ? m_new.piecesA : m_new.piecesB)[s] > 1;
    }
    double inputAlpha(int t) const override {
        const std::array<Vec3, 3> c = facetCorners(inputFacet(t));
        return triangleAlpha(c[0], c[1], c[2]);
    }
    bool hasInputFacets() const override { return true; }
    int inputFacet(int t) const override {  // 2 x input triangle + side
        return 2 * m_result.sourceTriangle[std::size_t(t)] + (fromA(t) ? 0 : 1);
    }
    std::array<Vec3, 3> facetCorners(int facet) const override {
        const FacetMesh& in = facet % 2 == 0 ? m_a : m_b;
        const auto& f = in.triangles[std::size_t(facet / 2)];
        return {in.points[std::size_t(f[0])], in.points[std::size_t(f[1])], in.points[std::size_t(f[2])]};
    }
    int group(int t) const override { return fromA(t) ? 0 : 1; }

private:
    bool fromA(int t) const { return m_result.source[std::size_t(t)] == MeshSource::A; }
    const FacetMesh &m_a, &m_b;
    const BooleanResult& m_result;
    const NewTriangles& m_new;
};

// Moves the elements at the holes' positions out of a list of `size` by moving the last ones in
// (holes ascending, distinct, < size): calls move(from, to) per element moved; returns the new
// size. O(holes).
template <class Move>
std::size_t fillFromEnd(const std::vector<int>& holes, std::size_t size, const Move& move) {
    for (auto it = holes.rbegin(); it != holes.rend(); ++it) {
        --size;  // the holes above *it are filled or dropped: the last element is not a hole
        if (std::size_t(*it) < size) move(int(size), *it);
    }
    return size;
}

// The points of the replaced triangles no triangle uses any more (the re-meshed patches'
// interior points), ascending. Reads the pre-pass adjacency: O(corners at those points).
std::vector<int> unusedPoints(const PatchReplacement& r, const FacetMesh& m, const EdgeMates& mates) {
    std::unordered_set<int> candidates, usedByAdded;
    for (int t : r.replaced)
        for (int v : m.triangles[std::size_t(t)]) candidates.insert(v);
    for (const auto& f : r.added)
        for (int v : f) usedByAdded.insert(v);
    std::vector<int> unused;
    const auto& pc = mates.pointCorners;
    for (int v : candidates) {
        if (usedByAdded.count(v)) continue;
        bool used = false;
        for (int i = pc.offset[std::size_t(v)]; i < pc.offset[std::size_t(v) + 1] && !used; ++i)
            used = !std::binary_search(r.replaced.begin(), r.replaced.end(), pc.corners[std::size_t(i)].corner / 3);
        if (!used) unused.push_back(v);
    }
    std::sort(unused.begin(), unused.end());
    return unused;
}

// The pass's replacement applied in place, touching only what it changed: the added triangles
// take the replaced ones' slots (the surplus appended, or the last triangles moved into the
// slots left over); the unused points' slots take the Steiner points, or the last points, whose
// triangles the pre-pass adjacency names. The order of triangles and points therefore differs
// from a compaction's; the mesh, its sources and every point use are the same.
// O(changed triangles and points + the corners at the points moved).
void applyReplacement(PatchReplacement r, const EdgeMates& mates, BooleanResult& result) {
    FacetMesh& m = result.mesh;
    const int oldPoints = int(mates.pointCorners.offset.size()) - 1;  // the Steiner points follow
    const int steiner = int(m.points.size()) - oldPoints;
    const std::vector<int> holes = unusedPoints(r, m, mates);
    // Points: Steiner point i into the i-th hole; the rest of either moved down (a point moved
    // twice is followed: `origin` holds what a moved-to slot holds).
    std::unordered_map<int, int> pointMoved;  // Steiner point -> new index
    const std::size_t filled = std::min(holes.size(), std::size_t(steiner));
    std::size_t pointCount = std::size_t(oldPoints);
    for (int i = 0; i < steiner; ++i) {
        const int to = std::size_t(i) < filled ? holes[std::size_t(i)] : int(pointCount++);
        pointMoved[oldPoints + i] = to;
        m.points[std::size_t(to)] = m.points[std::size_t(oldPoints + i)];  // ascending: sources not yet overwritten
    }
    std::unordered_map<int, int> oldPointMoved, pointOrigin;  // pre-pass point -> new index; slot -> pre-pass point
    if (holes.size() > filled) {
        const std::vector<int> left(holes.begin() + std::ptrdiff_t(filled), holes.end());
        pointCount = fillFromEnd(left, std::size_t(oldPoints), [&](int from, int to) {
            m.points[std::size_t(to)] = m.points[std::size_t(from)];
            const auto it = pointOrigin.find(from);
            const int origin = it == pointOrigin.end() ? from : it->second;
            oldPointMoved[origin] = to, pointOrigin[to] = origin;
        });
    }
    m.points.resize(pointCount);
    for (auto& f : r.added)
        for (int& v : f) {
            const auto it = pointMoved.find(v);
            if (it != pointMoved.end()) v = it->second;
        }
    // Triangles: added i into replaced slot i; the rest appended or the last moved down.
    std::vector<MeshSource> addedSource(r.added.size());
    std::vector<int> addedSourceTriangle(r.added.size());
    for (std::size_t i = 0; i < r.added.size(); ++i) {
        addedSource[i] = result.source[std::size_t(r.addedParent[i])];
        addedSourceTriangle[i] = result.sourceTriangle[std::size_t(r.addedParent[i])];
    }
    auto place = [&](std::size_t i, std::size_t slot) {
        m.triangles[slot] = r.added[i], result.source[slot] = addedSource[i];
        result.sourceTriangle[slot] = addedSourceTriangle[i];
    };
    const std::size_t inSlots = std::min(r.added.size(), r.replaced.size());
    for (std::size_t i = 0; i < inSlots; ++i) place(i, std::size_t(r.replaced[i]));
    std::unordered_map<int, int> triangleMoved, triangleOrigin;  // as pointMoved, pointOrigin
    std::size_t count = m.triangles.size();
    if (r.replaced.size() > inSlots) {
        const std::vector<int> left(r.replaced.begin() + std::ptrdiff_t(inSlots), r.replaced.end());
        count = fillFromEnd(left, count, [&](int from, int to) {
            m.triangles[std::size_t(to)] = m.triangles[std::size_t(from)];
            result.source[std::size_t(to)] = result.source[std::size_t(from)];
            result.sourceTriangle[std::size_t(to)] = result.sourceTriangle[std::size_t(from)];
            const auto it = triangleOrigin.find(from);  // moved twice: follow it
            const int origin = it == triangleOrigin.end() ? from : it->second;
            triangleMoved[origin] = to, triangleOrigin[to] = origin;
        });
        m.triangles.resize(count), result.source.resize(count), result.sourceTriangle.resize(count);
    } else {
        for (std::size_t i = inSlots; i < r.added.size(); ++i) {
            m.triangles.push_back({}), result.source.push_back({}), result.sourceTriangle.push_back(0);
            place(i, m.triangles.size() - 1);
        }
    }
    // The kept triangles at a moved pre-pass point (the added ones use it already renamed).
    const auto& pc = mates.pointCorners;
    for (const auto& [from, to] : oldPointMoved)
        for (int i = pc.offset[std::size_t(from)]; i < pc.offset[std::size_t(from) + 1]; ++i) {
            const int corner = pc.corners[std::size_t(i)].corner, t = corner / 3;
            if (std::binary_search(r.replaced.begin(), r.replaced.end(), t)) continue;
            const auto it = triangleMoved.find(t);
            m.triangles[std::size_t(it == triangleMoved.end() ? t : it->second)][std::size_t(corner % 3)] = to;
        }
}

// The planar re-mesh of the triangles the imprint split (ops/planar_patch_remesh.h), both
// sides' pieces kept apart and the curves kept; then the points compacted again. `mates` is the
// result's adjacency before the pass.
void improveQuality(const ImprintedPair& imprint, const FacetMesh& a, const FacetMesh& b,
                    const std::vector<int>& remap, const EdgeMates& mates, const NewTriangles& news,
                    BooleanResult& result) {
    const BooleanPassInput input(news, a, b, result);
    std::vector<std::array<int, 2>> kept;
    for (const auto& e : imprint.curveEdges) {
        const int u = remap[std::size_t(e[0])], v = remap[std::size_t(e[1])];
        if (u >= 0 && v >= 0) kept.push_back({u, v});
    }
    PatchReplacement replacement;
    result.quality = remeshPlanarPatches(result.mesh, input, mates, kept, replacement);
    if (result.quality.patchesOverBudget > 0)
        result.warnings.push_back(std::to_string(result.quality.patchesOverBudget) +
                                  " planar patches kept their imprint triangles: re-meshing them would take more "
                                  "Steiner points than the budget (curve points closer than the patch's size "
                                  "can resolve)");
    if (replacement.replaced.empty()) return;
    // The pass keeps every patch boundary, checked patch by patch (a patch whose mesh would not
    // conform is kept), so a closed result stays closed without a check over the whole mesh.
    applyReplacement(std::move(replacement), mates, result);
}

}  // namespace

BooleanResult booleanMeshes(const FacetMesh& a, const FacetMesh& b, BooleanOperation op,
                            const std::array<std::string, 2>& names) {
    return boolean_internal::booleanMeshesWithStages(a, b, op, names, {});
}

BooleanResult boolean_internal::booleanMeshesWithStages(const FacetMesh& a, const FacetMesh& b,
                                                        BooleanOperation op,
                                                        const std::array<std::string, 2>& names,
                                                        const BooleanStages& stages) {
    const std::string& nameA = names[0];
    const std::string& nameB = names[1];
    const auto start = SteadyClock::now();
    BooleanResult result;
    ImprintedPair imprint = stages.imprint ? stages.imprint() : imprintMeshes(a, b);
    result.times.index = imprint.times.index;
    result.times.intersect = imprint.times.intersect;
    result.times.retriangulate = imprint.times.retriangulate;
    result.curves = imprint.curveCount;

    const bool large = a.triangles.size() + b.triangles.size() > boolean_internal::kParallelFaces;
    auto t0 = SteadyClock::now();
    // Named, not a structured binding: the classification's lambda captures them, which
    // clang before 16 refuses (scripts/fuzz builds with clang 14).
    const auto regions = bothSides(large, [&](int side) {
        if (stages.regions) return stages.regions(side, imprint);
        return findRegions(side == 0 ? imprint.a : imprint.b, imprint.curveEdges);
    });
    const MeshRegions& ra = regions.first;
    const MeshRegions& rb = regions.second;
    result.regionsA = ra.regionCount;
    result.regionsB = rb.regionCount;
    result.times.regions = secondsSince(t0);

    t0 = SteadyClock::now();
    auto classify = [&](int side, const MeshRegions& r) {
        const FacetMesh& mesh = side == 0 ? imprint.a : imprint.b;
        const auto& coincident = side == 0 ? imprint.coincidentA : imprint.coincidentB;
        if (!stages.insideOther) return classifyRegions(mesh, r, coincident, side == 0 ? b : a);
        return classifyRegionsWith(mesh, r, coincident, [&](const std::vector<Vec3>& samples) {
            return stages.insideOther(side, samples);
        });
    };
    const auto [sideA, sideB] = bothSides(large, [&](int side) { return classify(side, side == 0 ? ra : rb); });
    result.times.classify = secondsSince(t0);

    t0 = SteadyClock::now();
    std::vector<bool> keepA(sideA.size()), keepB(sideB.size());
    for (std::size_t r = 0; r < sideA.size(); ++r)
        result.keptRegionsA += (keepA[r] = keepFromA(op, sideA[r]));
    for (std::size_t r = 0; r < sideB.size(); ++r)
        result.keptRegionsB += (keepB[r] = keepFromB(op, sideB[r]));
    std::vector<int> remap(imprint.a.points.size(), -1);
    result.times.select = secondsSince(t0);
    // The new triangles are found while the result is assembled (counted in the quality stage).
    t0 = SteadyClock::now();
    std::optional<NewTriangles> news;
    if (stages.qualityPass) news.emplace(imprint, a, b);
    double newTrianglesSeconds = secondsSince(t0);
    t0 = SteadyClock::now();
    const std::size_t kept = keptTriangles(ra, keepA) + keptTriangles(rb, keepB);
    result.mesh.triangles.reserve(kept);
    result.source.reserve(kept);
    result.sourceTriangle.reserve(kept);
    result.mesh.points.reserve(kept / 2 + imprint.curveEdges.size() + 16);  // closed: ~1 per 2
    appendKept(imprint.a, imprint.sourceA, ra, keepA, false, MeshSource::A, remap, news ? &news->piecesA : nullptr,
               news ? &news->triangles : nullptr, result);
    appendKept(imprint.b, imprint.sourceB, rb, keepB, op == BooleanOperation::Difference, MeshSource::B, remap,
               news ? &news->piecesB : nullptr, news ? &news->triangles : nullptr, result);
    result.times.select += secondsSince(t0);

    // The adjacency before the pass: the pass reads it, and the closedness, components and
    // open edges it gives hold after the pass too (each re-meshed patch keeps its boundary edges
    // and their triangles on the other side, checked patch by patch, and is edge-connected).
    t0 = SteadyClock::now();
    const EdgeMates mates = edgeMates(result.mesh);
    result.closed = isClosed(result.mesh, mates);
    result.components = components(result.mesh, mates, nullptr).regionCount;
    result.times.select += secondsSince(t0);

    t0 = SteadyClock::now();
    if (stages.qualityPass) improveQuality(imprint, a, b, remap, mates, *news, result);
    result.times.quality = secondsSince(t0) + newTrianglesSeconds;

    t0 = SteadyClock::now();
    result.triangles = int(result.mesh.triangles.size());
    result.volume = meshVolume(result.mesh);
    result.area = meshArea(result.mesh);
    if (result.mesh.triangles.empty()) result.warnings.push_back(emptyMessage(op, nameA, nameB));
    if (!ra.closed && !a.triangles.empty())
        result.warnings.push_back("mesh " + nameA + " is not closed: inside and outside of " + nameB +
                                  "'s regions come from a fractional winding number");
    if (!rb.closed && !b.triangles.empty())
        result.warnings.push_back("mesh " + nameB + " is not closed: inside and outside of " + nameA +
                                  "'s regions come from a fractional winding number");
    if (ra.closed && rb.closed && !result.closed && !result.mesh.triangles.empty()) {
        int open = 0;
        for (int m : mates.mate) open += m < 0;
        result.warnings.push_back(
            "the result is not closed although " + nameA + " and " + nameB + " are: " + std::to_string(open) +
            " triangle edges do not have exactly one neighbour (the meshes touch along "
            "edges or faces: a non-manifold contact)");
    }
    result.times.select += secondsSince(t0);
    result.times.total = secondsSince(start);
    return result;
}

}  // namespace shellforge
