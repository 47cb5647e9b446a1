#pragma once
// ShellMesh: the triangle mesh of one surface. An OpenMesh half-edge TriMesh whose vertices
// carry their (u,v) on the surface, whose edges carry flags (on the surface boundary, on a
// trimming curve) and whose faces carry a region id; plus the regions' attributes and a face
// R-tree. This header includes OpenMesh: include it only where the mesh itself is needed.
//
// Handles passed to the accessors must be valid handles of this mesh (not checked). No member
// throws except through std::bad_alloc; the R-tree is kept current only by the code that edits
// the mesh (rebuildFaceIndex() after edits made through mesh() directly), and nearestFace(),
// rayCast() and pointSelectingRegion() see the mesh as the R-tree knows it.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "geometry/chart.h"
#include "geometry/types.h"
#include "mesh/face_index.h"
#include "mesh/region_attributes.h"

namespace shellforge {

struct ShellMeshTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
    VertexAttributes(OpenMesh::Attributes::Status);
    EdgeAttributes(OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Status);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<ShellMeshTraits>;

enum EdgeFlag : std::uint8_t {
    EdgeOnBoundary = 1,  // lies on the surface's boundary curves
    EdgeOnTrimming = 2,  // lies on a trimming (intersection) curve
};

struct Region {
    int id = 0;
    bool removed = false;
    RegionAttributes attributes;
};

class ShellMesh {
public:
    ShellMesh();  // empty; no regions
    // Copies are deep, O(mesh), and keep spare capacity for local edits (see reserveRoom);
    // moves are O(1).
    ShellMesh(const ShellMesh&);
    ShellMesh& operator=(const ShellMesh&);
    ShellMesh(ShellMesh&&) noexcept;
    ShellMesh& operator=(ShellMesh&&) noexcept;
    ~ShellMesh();

    // The non-const access builds a deferred face index first (see deferFaceIndex), so that
    // an edit through it starts from an index of the mesh as it was.
    TriMesh& mesh() {
        ensureFaceIndex();
        return *m_mesh;
    }
    const TriMesh& mesh() const { return *m_mesh; }

    // Live element counts, O(elements): local edits delete elements without garbage collection
    // (which would renumber faces under the R-tree), so TriMesh::n_faces() etc. also count
    // deleted ones.
    std::size_t vertexCount() const;
    std::size_t edgeCount() const;
    std::size_t faceCount() const;

    // Makes room for this many more elements so that adding them reallocates nothing; when it
    // has to grow, it keeps spare room beyond (as copies and new meshes do) for later edits.
    void reserveRoom(std::size_t vertices, std::size_t edges, std::size_t faces);

    // Periods of the surface's parameters (0 = not periodic). A vertex on a welded seam stores
    // one (u,v); uvNear() gives its copy nearest to a reference, so a face or a walk across
    // the seam sees continuous parameters.
    void setPeriods(double periodU, double periodV);
    double periodU() const { return m_periodU; }
    double periodV() const { return m_periodV; }
    ChartPeriods periods() const { return {m_periodU, m_periodV}; }

    Vec3 position(TriMesh::VertexHandle v) const;
    Vec2 uv(TriMesh::VertexHandle v) const { return m_mesh->property(m_uv, v); }
    void setUv(TriMesh::VertexHandle v, const Vec2& uv) { m_mesh->property(m_uv, v) = uv; }
    Vec2 uvNear(TriMesh::VertexHandle v, const Vec2& reference) const;
    // (u,v) as the mesh stores it: periodic parameters reduced to [0, period), the others
    // clamped to [0, 1]. For values computed in an unwrapped chart.
    Vec2 wrapUv(Vec2 uv) const;
    // The three vertices' (u,v) of a face made continuous across seams (relative to the first).
    std::array<Vec2, 3> faceUv(TriMesh::FaceHandle f) const;

    std::uint8_t edgeFlags(TriMesh::EdgeHandle e) const { return m_mesh->property(m_edgeFlags, e); }
    void setEdgeFlags(TriMesh::EdgeHandle e, std::uint8_t flags) { m_mesh->property(m_edgeFlags, e) = flags; }

    int faceRegion(TriMesh::FaceHandle f) const { return m_mesh->property(m_region, f); }
    void setFaceRegion(TriMesh::FaceHandle f, int region) { m_mesh->property(m_region, f) = region; }

    // The structured grid cell a face is half of (cell index + 1; meshStructured sets it), 0
    // for any other face. Two live faces of one cell sharing an edge are the cell's quad (the
    // FE export's Quad4/Quad8). New faces get 0 (OpenMesh value-initialises the property), so
    // only edits that keep a face's handle but change its vertices (collapse, split, flip)
    // have to clear it, and they do.
    int structuredCell(TriMesh::FaceHandle f) const { return m_mesh->property(m_cell, f); }
    void setStructuredCell(TriMesh::FaceHandle f, int cell) { m_mesh->property(m_cell, f) = cell; }

    std::vector<Region>& regions() { return m_regions; }
    const std::vector<Region>& regions() const { return m_regions; }

    // Sets every live face's region: the regions are the sets of faces connected across edges
    // that are neither boundary nor trimming edges, with ids 0..n-1 in order of their lowest
    // face index. Region i keeps the attributes and the removed flag that region i had before;
    // new ids get defaults. Deleted faces keep whatever region they had. O(F) (near-linear
    // union-find over the faces in storage order).
    void findRegions();

    // findRegions() after a local edit, at the cost of the edit rather than of the mesh.
    // Precondition: the faces in `created` are the edit's new faces (deleted ones are skipped),
    // their region a placeholder (the region they replaced, or -1); every other live face still has
    // the region it had, and the edge flags are final. A region that stays in one piece keeps its
    // id; of a region the edit cut in pieces (a new trimming curve), one piece keeps the id (the
    // one whose search outlasts the others', in practice the largest) and the others get new ids
    // after the last, with the region's attributes and removed flag. Cost: the edit plus the
    // smaller pieces cut off, not the region. Where the edit joined regions it falls back to
    // findRegions() (O(F)), and the ids are then findRegions()'s. With `changed`, every face that
    // existed before and now has another region is appended with the region it had (for
    // MeshCheckpoint::keepRegions). The result equals findRegions()'s up to the ids of the pieces.
    void updateRegions(const std::vector<TriMesh::FaceHandle>& created,
                       std::vector<std::pair<TriMesh::FaceHandle, int>>* changed = nullptr);

    // The bounding box of face f's three vertices.
    Box3 faceBox(TriMesh::FaceHandle f) const;
    // Both build a deferred index first (O(F log F) once).
    FaceIndex& faceIndex() {
        ensureFaceIndex();
        return m_faceIndex;
    }
    const FaceIndex& faceIndex() const {
        ensureFaceIndex();
        return m_faceIndex;
    }
    // The R-tree of every live face's box, built anew: O(F log F).
    void rebuildFaceIndex();
    // The R-tree marked out of date instead of rebuilt: it is rebuilt (rebuildFaceIndex) when
    // first needed, by faceIndex(), the queries below (nearestFace, rayCast,
    // pointSelectingRegion) or the non-const mesh(); a copy of the mesh meanwhile copies no
    // index and is deferred too. For meshes built whole that may never be queried (a Boolean's
    // result at every step of a drag, a placed faceted surface). The deferred build is
    // guarded by a lock, so const queries from several threads stay safe. O(1).
    void deferFaceIndex() { m_faceIndexDeferred.store(true, std::memory_order_release); }
    bool faceIndexDeferred() const { return m_faceIndexDeferred.load(std::memory_order_acquire); }
    // Every vertex moved by `move` (edge flags, regions and (u,v) kept), the face index
    // deferred: O(V), without building an index the move would make stale anyway.
    template <class Move>
    void moveVertices(Move&& move) {
        for (auto v : m_mesh->vertices()) {
            const Vec3 p = move(position(v));
            m_mesh->set_point(v, OpenMesh::Vec3d(p.x(), p.y(), p.z()));
        }
        deferFaceIndex();
    }

    // The face nearest to p (exact point-triangle distance, searched through the R-tree in
    // order of box distance, so typically O(log F)), and that distance. Of faces at the same
    // distance, the first met wins. Invalid handle (and distance infinity) on an empty mesh.
    TriMesh::FaceHandle nearestFace(const Vec3& p, double* distance = nullptr) const;

    // A point that selects region `region` under the rule operations use to resolve a `near`
    // point (remove_region, set_attributes: the region of nearestFace(point)): the centroid of
    // a face of the region none of whose vertices touches a face of another region, so that
    // faces of other regions are kept at a distance; failing one (a region one face wide),
    // the centroid of any of its faces. Every candidate is checked with nearestFace(), so the
    // point returned does select the region. nullopt when the region has no live face or no
    // face's centroid resolves to it (geometry folded onto another region). Needs a current
    // face index. O(F) for the scan, plus O(log F) for each candidate checked (usually one).
    std::optional<Vec3> pointSelectingRegion(int region) const;

    // The first face hit by the ray origin + t direction, 0 < t <= maxT (direction need not be
    // unit; t is in its units), found through the R-tree: candidates are the faces whose boxes
    // the segment meets, each tested exactly (Moller-Trumbore, both sides). nullopt on a miss,
    // on maxT <= 0 and on a zero or non-finite origin or direction. A ray in a face's plane
    // misses that face. With `skipRemoved`, faces of removed regions (not drawn, not
    // exported) are passed through as if absent.
    struct RayHit {
        TriMesh::FaceHandle face;
        double t = 0.0;
        Vec3 point = Vec3::Zero();
        Vec3 barycentric = Vec3::Zero();  // weights of the face's three vertices (fv order)
    };
    std::optional<RayHit> rayCast(const Vec3& origin, const Vec3& direction, double maxT,
                                  bool skipRemoved = false) const;
    double faceArea(TriMesh::FaceHandle f) const;
    double faceAlpha(TriMesh::FaceHandle f) const;  // triangleAlpha (mesh/quality.h)

private:
    void ensureFaceIndex() const {
        if (faceIndexDeferred()) buildDeferredFaceIndex();
    }
    void buildDeferredFaceIndex() const;
    void buildFaceIndex() const;

    // Held by pointer: OpenMesh's kernel has no move operations, so a by-value member would make
    // every move of a ShellMesh a full copy.
    std::unique_ptr<TriMesh> m_mesh;
    OpenMesh::VPropHandleT<Vec2> m_uv;
    OpenMesh::EPropHandleT<std::uint8_t> m_edgeFlags;
    OpenMesh::FPropHandleT<int> m_region;
    OpenMesh::FPropHandleT<int> m_cell;
    std::vector<Region> m_regions;
    mutable FaceIndex m_faceIndex;  // mutable: built when first needed (deferFaceIndex)
    mutable std::atomic<bool> m_faceIndexDeferred{false};
    double m_periodU = 0.0, m_periodV = 0.0;

};

inline Vec3 toVec3(const OpenMesh::Vec3d& p) { return Vec3(p[0], p[1], p[2]); }
inline OpenMesh::Vec3d toOm(const Vec3& p) { return OpenMesh::Vec3d(p.x(), p.y(), p.z()); }

// The point of triangle abc closest to p (Voronoi regions of its vertices, edges and face),
// and its barycentric coordinates; a triangle without area gives its vertex nearest to p.
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                            Vec3* barycentric = nullptr);

// Distance from p to triangle abc.
double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Short handle names for the implementation files of mesh operations
// (`using namespace shellforge::mesh_handles;` inside their anonymous namespace).
namespace mesh_handles {
using VH = TriMesh::VertexHandle;
using HH = TriMesh::HalfedgeHandle;
using EH = TriMesh::EdgeHandle;
using FH = TriMesh::FaceHandle;
}  // namespace mesh_handles

}  // namespace shellforge
