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
        std::array<int, 2> faces{-1, -1};  // ShellMesh faces: a triangle's and -1, or a quad's two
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
//   Tri3  one element per face; nodes, node order and groups as flattenSurfaces gives them with
//         the exports' merge distance max(evaluation.tolerance, 1e-12) (the elements regrouped:
//         see below);
//   Tri6  plus a mid-side node per edge on the exact surface: S at the middle of the edge's
//         (u,v) (across seams: the unwrapped middle; at a pole the meridian); on a trimming
//         edge the point on both surfaces (Newton from that point, in the plane across the
//         chord; the other surface is the one whose mesh has the same edge, exported or not);
//         where the mesh is off its surface (an end's (u,v) not at its position within the
//         tolerance: an extruded part) the straight middle, and also where S's middle is
//         farther than half the chord from the chord's middle (the edge's (u,v) do not
//         describe it);
//   Quad4 two faces of one structured grid cell (ShellMesh::structuredCell) that both survive,
//         in one region and across an edge without flags, as one quad (corners
//         counter-clockwise like the faces), other faces as triangles; Quad8 the same with
//         mid-side nodes (the cell diagonal gets none).
// Corner nodes of different surfaces closer than the merge distance are one node (on boundary
// and trimming edges, as flattenSurfaces); a mid-side node is keyed by its side's two corner
// nodes, so neighbours, also across surfaces, share it and the deck is conforming. Mid-side
// nodes follow the corner nodes, in order of first use. Where a plate goes on beyond a
// junction (the region inside a column kept), a side has three elements. Groups are
// "<surface>_r<id>" with the region's attributes: material as an index into FeModel::materials
// (the model's materials in file order, all of them), thickness and offset (0 when unset).
// Elements come group by group, within a group in face order (a quad at its lower face). With
// `map`, fills it (every surface of the evaluation has its vectors; surfaces left out hold -1).
// Throws ModelError naming `fileName`, the surface and the region when a region's material is
// not one of the model's materials. O(faces + trimming edges of all surfaces) plus the Newton
// steps of the trimming edges.
FeModel assembleFeMesh(const Model& model, const Evaluation& evaluation,
                       const std::vector<std::string>& surfaces, ElementShape shape,
                       const std::string& fileName, FeMeshMap* map = nullptr);

}  // namespace shellforge
