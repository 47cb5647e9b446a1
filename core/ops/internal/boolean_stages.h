#pragma once
// Entry points into the stages of booleanMeshes for callers that keep data between calls
// (LiveBoolean, ops/live_boolean.h): the imprint with candidate pairs found elsewhere, and the
// Boolean with its imprint and region stages supplied. Not a public API.
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ops/mesh_boolean.h"

namespace shellforge::boolean_internal {

// Above this many input faces in all, the Boolean's per-side work (the imprint's assembly, the
// regions, the classification) runs on two threads, one per side: below it a thread's start
// costs more than it saves.
constexpr std::size_t kParallelFaces = 40000;

// imprintMeshes with the candidate pairs given: `pairs` (triangle of a, triangle of b) must
// hold every pair whose closed bounding boxes meet (extra pairs are harmless, missing ones
// lose intersections). `weldB`, when not null, receives per point of b its index in the shared
// point table (a's index when it equals a point of a exactly). times.index is the point table's.
// Throws as imprintMeshes does. Time: imprintMeshes' without the index build, O(n + pairs).
ImprintedPair imprintMeshesWithPairs(const FacetMesh& a, const FacetMesh& b,
                                     const std::vector<std::pair<int, int>>& pairs,
                                     std::vector<int>* weldB);

// classifyRegions with the inside test given: insideAt(samples)[i] must be whether the
// winding number of the other mesh at samples[i] exceeds 0.5, as classifyRegions computes it.
// Throws what insideAt throws. Time: O(triangles) plus one insideAt call with a sample per
// region that is not coincident.
std::vector<RegionSide> classifyRegionsWith(
    const FacetMesh& imprinted, const MeshRegions& regions,
    const std::vector<Coincidence>& coincident,
    const std::function<std::vector<bool>(const std::vector<Vec3>&)>& insideAt);

// The stages of booleanMeshes, each replaceable: `imprint` makes the imprinted pair,
// `regions(side, imprint)` the regions of imprint.a (side 0) or imprint.b (side 1), and
// `insideOther(side, samples)` says which samples (points of that side) the other operand's
// winding number puts inside; they must give what imprintMeshes, findRegions and
// classifyRegions would. Empty functions use those. qualityPass false skips the planar re-mesh
// (the preview of a drag, LiveBoolean::apply): the imprint's triangles are kept as they are,
// the same surface and volume, result.quality all zero. On large meshes (kParallelFaces)
// regions(0, ..) and regions(1, ..), and insideOther(0, ..) and insideOther(1, ..), run at the
// same time on two threads: each must be safe to call beside the other. Throws as
// booleanMeshes does and what the stages throw (side a's error first).
struct BooleanStages {
    std::function<ImprintedPair()> imprint;
    std::function<MeshRegions(int side, const ImprintedPair&)> regions;
    std::function<std::vector<bool>(int side, const std::vector<Vec3>&)> insideOther;
    bool qualityPass = true;
};
BooleanResult booleanMeshesWithStages(const FacetMesh& a, const FacetMesh& b,
                                      BooleanOperation op,
                                      const std::array<std::string, 2>& names,
                                      const BooleanStages& stages);

}  // namespace shellforge::boolean_internal
