#pragma once
// The mesh part of a solver deck: an evaluation's kept faces as shell elements of the shape an
// export asks for, with the nodes shared across surfaces, and the map back from elements and
// nodes to the surfaces' meshes that the analysis (model/analysis.h) resolves supports and
// loads through.
#include <array>
#include <string>
#include <vector>

#include "io/fe_model.h"
#include "model/document.h"
#include "model/model.h"

namespace shellforge {

// Where the FE model's elements and nodes come from.
struct FeMeshMap {
    struct ElementSource {
        int surface = 0;                 // index into Evaluation::surfaces
        int region = 0;                  // region id on that surface
        std::array<int, 2> faces{-1, -1};  // face indices of the ShellMesh: one triangle, or the two of a quad
    };
    std::vector<ElementSource> elements;  // one per FeModel element
    // vertexNode[s][v]: the FE node of vertex v of surface s's mesh, -1 where the vertex is in
    // no element (deleted, or only in removed regions or surfaces left out).
    std::vector<std::vector<int>> vertexNode;
    // edgeNode[s][e]: the mid-side FE node of edge e of surface s's mesh (Tri6/Quad8), else -1.
    std::vector<std::vector<int>> edgeNode;
};

// The kept faces (regions not removed) of the named surfaces (all when empty) as elements of
// `shape`:
//   Tri3  one element per face; nodes, node order and groups as flattenSurfaces gives them;
//   Tri6  plus a mid-side node per edge on the exact surface: S at the middle of the edge's
//         (u,v) (across seams: the unwrapped middle); on a trimming edge the point on both
//         surfaces (Newton from that point); where the mesh is off its surface (an extruded
//         part) the straight middle;
//   Quad4 two faces of one structured grid cell that both survive as one quad, other faces
//         as triangles; Quad8 the same with mid-side nodes (the cell diagonal gets none).
// Nodes of different surfaces closer than the merge distance (flattenSurfaces') are one node,
// mid-side nodes included, so the deck is conforming. Groups are "<surface>_r<id>" with the
// region's attributes: material as an index into FeModel::materials (the model's materials in
// file order, all of them), thickness and offset. Elements come group by group. With `map`,
// fills it. Throws ModelError naming `fileName` when a region's material is not one of the
// model's materials. O(faces) plus the Newton steps of the trimming edges.
FeModel assembleFeMesh(const Model& model, const Evaluation& evaluation,
                       const std::vector<std::string>& surfaces, ElementShape shape,
                       const std::string& fileName, FeMeshMap* map = nullptr);

}  // namespace shellforge
