#include "mesh/shell_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Geometry>

#include "mesh/quality.h"

namespace shellforge {

ShellMesh::ShellMesh() : m_mesh(std::make_unique<TriMesh>()) {
    m_mesh->add_property(m_uv, "shellforge:uv");
    m_mesh->add_property(m_edgeFlags, "shellforge:edge_flags");
    m_mesh->add_property(m_region, "shellforge:region");
    m_mesh->add_property(m_cell, "shellforge:structured_cell");
}
namespace {
// Spare capacity a mesh keeps in its element arrays: local edits (an intersection's band, an
// extrusion) then add elements without reallocating and copying every array of a million-face
// mesh, which cost more than the edit itself.
std::size_t withRoom(std::size_t n) { return n + n / 16 + 1024; }
}  // namespace

// The copy keeps room for local edits: an empty kernel is reserved first and then filled by
// assignments that reuse its storage (a copy-constructed OpenMesh kernel has capacity == size,
// so an operation's first added face would reallocate every array). The mesh's properties are
// the ones the constructor adds plus the kernel's points and status; a mesh that has others
// (none does today) takes the kernel's own copy, which copies them all.
ShellMesh::ShellMesh(const ShellMesh& other) : ShellMesh() {
    const TriMesh& from = *other.m_mesh;
    TriMesh& to = *m_mesh;
    if (from.n_vprops() == to.n_vprops() && from.n_eprops() == to.n_eprops() &&
        from.n_fprops() == to.n_fprops() && from.n_hprops() == to.n_hprops()) {
        to.reserve(withRoom(from.n_vertices()), withRoom(from.n_edges()), withRoom(from.n_faces()));
        to.assign_connectivity(from);  // the items (not their status: copied below)
        to.property(to.vertex_status_pph()).data_vector() =
            from.property(from.vertex_status_pph()).data_vector();
        to.property(to.edge_status_pph()).data_vector() =
            from.property(from.edge_status_pph()).data_vector();
        to.property(to.face_status_pph()).data_vector() =
            from.property(from.face_status_pph()).data_vector();
        to.property(to.points_pph()).data_vector() = from.property(from.points_pph()).data_vector();
        to.property(m_uv).data_vector() = from.property(other.m_uv).data_vector();
        to.property(m_edgeFlags).data_vector() = from.property(other.m_edgeFlags).data_vector();
        to.property(m_region).data_vector() = from.property(other.m_region).data_vector();
        to.property(m_cell).data_vector() = from.property(other.m_cell).data_vector();
    } else {
        m_mesh = std::make_unique<TriMesh>(from);
        m_uv = other.m_uv;
        m_edgeFlags = other.m_edgeFlags;
        m_region = other.m_region;
        m_cell = other.m_cell;
    }
    m_regions = other.m_regions;
    if (other.faceIndexDeferred())
        deferFaceIndex();  // built once, by whichever copy needs it
    else
        m_faceIndex = other.m_faceIndex;
    m_periodU = other.m_periodU;
    m_periodV = other.m_periodV;
}
ShellMesh& ShellMesh::operator=(const ShellMesh& other) {
    if (this != &other) *this = ShellMesh(other);
    return *this;
}
ShellMesh::ShellMesh(ShellMesh&& other) noexcept
    : m_mesh(std::move(other.m_mesh)),
      m_uv(other.m_uv),
      m_edgeFlags(other.m_edgeFlags),
      m_region(other.m_region),
      m_cell(other.m_cell),
      m_regions(std::move(other.m_regions)),
      m_faceIndex(std::move(other.m_faceIndex)),
      m_faceIndexDeferred(other.faceIndexDeferred()),
      m_periodU(other.m_periodU),
      m_periodV(other.m_periodV) {}
ShellMesh& ShellMesh::operator=(ShellMesh&& other) noexcept {
    m_mesh = std::move(other.m_mesh);
    m_uv = other.m_uv;
    m_edgeFlags = other.m_edgeFlags;
    m_region = other.m_region;
    m_cell = other.m_cell;
    m_regions = std::move(other.m_regions);
    m_faceIndex = std::move(other.m_faceIndex);
    m_faceIndexDeferred.store(other.faceIndexDeferred());
    m_periodU = other.m_periodU;
    m_periodV = other.m_periodV;
    return *this;
}
ShellMesh::~ShellMesh() = default;

std::size_t ShellMesh::vertexCount() const {
    return std::size_t(std::distance(m_mesh->vertices().begin(), m_mesh->vertices().end()));
}
std::size_t ShellMesh::edgeCount() const {
    return std::size_t(std::distance(m_mesh->edges().begin(), m_mesh->edges().end()));
}
std::size_t ShellMesh::faceCount() const {
    return std::size_t(std::distance(m_mesh->faces().begin(), m_mesh->faces().end()));
}

void ShellMesh::reserveRoom(std::size_t vertices, std::size_t edges, std::size_t faces) {
    TriMesh& mesh = *m_mesh;
    // The custom properties grow with the kernel's arrays: their capacities are the mesh's.
    const std::size_t nv = mesh.n_vertices() + vertices, ne = mesh.n_edges() + edges,
                      nf = mesh.n_faces() + faces;
    if (mesh.property(m_uv).data_vector().capacity() >= nv &&
        mesh.property(m_edgeFlags).data_vector().capacity() >= ne &&
        mesh.property(m_region).data_vector().capacity() >= nf)
        return;
    mesh.reserve(withRoom(nv), withRoom(ne), withRoom(nf));
}

void ShellMesh::setPeriods(double periodU, double periodV) {
    m_periodU = periodU;
    m_periodV = periodV;
}

Vec3 ShellMesh::position(TriMesh::VertexHandle v) const { return toVec3(m_mesh->point(v)); }

Vec2 ShellMesh::uvNear(TriMesh::VertexHandle v, const Vec2& reference) const {
    return unwrapNear(uv(v), reference, periods());
}

std::array<Vec2, 3> ShellMesh::faceUv(TriMesh::FaceHandle f) const {
    auto fv = m_mesh->cfv_iter(f);
    std::array<Vec2, 3> result;
    const auto v0 = *fv;
    result[0] = uv(v0);
    result[1] = uvNear(*++fv, result[0]);
    result[2] = uvNear(*++fv, result[0]);
    return result;
}

void ShellMesh::findRegions() {
    std::vector<Region> previous = std::move(m_regions);
    m_regions.clear();
    const int unset = -1;
    // faces() skips deleted faces: they keep whatever region they had.
    for (auto f : m_mesh->faces()) setFaceRegion(f, unset);

    // The regions are the connected components of "face f reaches face g across an edge that
    // is neither a boundary nor a trimming edge (and g is unset)", the relation a flood fill
    // follows. They are found with a union-find over the faces in index order rather than a
    // flood fill: a flood fill jumps around the mesh and missed the cache on nearly every
    // step (40% of meshing a million faces), while the scan below walks faces and their
    // half-edges in storage order. Ids are then given in order of each region's lowest face
    // index, as the flood fill seeded from the lowest unvisited face did.
    std::vector<int>& region = m_mesh->property(m_region).data_vector();
    const std::vector<std::uint8_t>& flags = m_mesh->property(m_edgeFlags).data_vector();
    std::vector<int> parent(region.size());
    for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
    const auto find = [&](int x) {
        while (parent[std::size_t(x)] != x) {
            parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];  // path halving
            x = parent[std::size_t(x)];
        }
        return x;
    };
    for (auto f : m_mesh->faces()) {
        const auto h0 = m_mesh->halfedge_handle(f);
        auto h = h0;
        do {
            if (!(flags[std::size_t(m_mesh->edge_handle(h).idx())] & (EdgeOnBoundary | EdgeOnTrimming))) {
                const auto g = m_mesh->face_handle(m_mesh->opposite_halfedge_handle(h));
                if (g.is_valid() && region[std::size_t(g.idx())] == unset) {
                    // Union by smaller index: a root is its component's lowest face.
                    const int a = find(f.idx()), b = find(g.idx());
                    if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
                }
            }
            h = m_mesh->next_halfedge_handle(h);
        } while (h != h0);
    }
    // Ids by lowest live face: the first live face met of each component numbers it.
    std::vector<int> idOfRoot(region.size(), unset);
    for (auto f : m_mesh->faces()) {
        int& id = idOfRoot[std::size_t(find(f.idx()))];
        if (id == unset) {
            id = int(m_regions.size());
            m_regions.push_back(Region{id, false, {}});
        }
    }
    for (std::size_t i = 0; i < region.size(); ++i)
        if (region[i] == unset) region[i] = idOfRoot[std::size_t(find(int(i)))];
    // Carry attributes over by region id: a region keeps what it had while the split that
    // created new regions gives the new ones defaults.
    for (std::size_t i = 0; i < previous.size() && i < m_regions.size(); ++i) {
        m_regions[i].removed = previous[i].removed;
        m_regions[i].attributes = previous[i].attributes;
    }
}

// updateRegions' stages, each on explicit inputs: the edited pieces and the region each lies
// in; for a region with several pieces, flood fills from them in lockstep; the new ids.
namespace {
using namespace mesh_handles;

bool crossable(std::uint8_t flags) { return !(flags & (EdgeOnBoundary | EdgeOnTrimming)); }

// A connected piece of the created faces (across crossable edges) and the region around it.
struct EditedPiece {
    std::vector<FH> faces;
    int parent = -1;  // the region it belongs to before any split; -1 when none is known
};

// The created faces' connected pieces, in order of their first face in `created` (deleted ones
// skipped), each with the one old region it touches (or, touching none, the region its first
// face holds). nullopt when a piece touches two regions (the edit joined them) or names a
// region that does not exist: then only the full search is right.
std::optional<std::vector<EditedPiece>> editedPieces(const ShellMesh& shell,
                                                     const std::vector<FH>& created) {
    const TriMesh& m = shell.mesh();
    std::unordered_map<int, int> pieceOf;  // created face -> piece
    for (FH f : created)
        if (!m.status(f).deleted()) pieceOf.emplace(f.idx(), -1);
    std::vector<EditedPiece> pieces;
    for (FH seed : created) {
        auto it = pieceOf.find(seed.idx());
        if (it == pieceOf.end() || it->second >= 0) continue;
        EditedPiece piece;
        const int id = int(pieces.size());
        it->second = id;
        piece.faces.push_back(seed);
        int touched = -1;
        for (std::size_t k = 0; k < piece.faces.size(); ++k)
            for (auto h : m.fh_range(piece.faces[k])) {
                const FH g = m.opposite_face_handle(h);
                if (!g.is_valid() || !crossable(shell.edgeFlags(m.edge_handle(h)))) continue;
                auto gi = pieceOf.find(g.idx());
                if (gi == pieceOf.end()) {
                    const int r = shell.faceRegion(g);
                    if (touched >= 0 && r != touched) return std::nullopt;  // regions joined
                    touched = r;
                } else if (gi->second < 0) {
                    gi->second = id;
                    piece.faces.push_back(g);
                }
            }
        piece.parent = touched >= 0 ? touched : shell.faceRegion(seed);
        if (piece.parent >= int(shell.regions().size())) return std::nullopt;
        pieces.push_back(std::move(piece));
    }
    return pieces;
}

// A new region after the last, with the attributes and removed flag of `parent` (if >= 0).
int addRegionLike(std::vector<Region>& regions, int parent) {
    Region region{int(regions.size()), false, {}};
    if (parent >= 0) {
        region.removed = regions[std::size_t(parent)].removed;
        region.attributes = regions[std::size_t(parent)].attributes;
    }
    regions.push_back(region);
    return region.id;
}

// Flood fills over the faces of `region`, one from each piece, taking kStep faces a turn each,
// until at most one of them (fills that met count as one) is still running: the others have
// then covered their pieces of the region completely, and whatever the region still has
// belongs to the one running. So the work is the smaller pieces', not the region's. Fill g
// marks the faces it takes -(2 + g) in `label` (the region's unvisited faces hold `region`
// >= 0), so it needs no per-face memory beyond the faces visited.
class LockstepFills {
public:
    LockstepFills(const TriMesh& mesh, std::vector<int>& label,
                  const std::vector<std::uint8_t>& flags, int region,
                  const std::vector<const std::vector<FH>*>& pieces)
        : m_mesh(mesh), m_label(label), m_flags(flags), m_region(region),
          m_root(pieces.size()), m_visited(pieces.size()), m_head(pieces.size(), 0),
          m_live(pieces.size()) {
        for (int g = 0; g < count(); ++g) {
            m_root[std::size_t(g)] = g;
            m_visited[std::size_t(g)] = *pieces[std::size_t(g)];
            for (FH f : m_visited[std::size_t(g)]) m_label[std::size_t(f.idx())] = -(2 + g);
        }
    }

    void run() {
        while (liveRoots() > 1)
            for (int g = 0; g < count(); ++g) advance(g);
    }

    int count() const { return int(m_visited.size()); }
    // The merged fill that g belongs to (its lowest fill).
    int find(int g) const {
        while (m_root[std::size_t(g)] != g) g = m_root[std::size_t(g)];
        return g;
    }
    // Fill g's faces: its piece's, then the old faces it reached, in order.
    const std::vector<FH>& visited(int g) const { return m_visited[std::size_t(g)]; }

    // After run(): the merged fill that keeps the region's id, the one still running, or if
    // all ended, the largest (the first of equals).
    int keeper() const {
        std::vector<std::size_t> size(m_visited.size(), 0);
        int keeper = -1;
        for (int g = 0; g < count(); ++g) {
            size[std::size_t(find(g))] += m_visited[std::size_t(g)].size();
            if (running(g)) keeper = find(g);
        }
        if (keeper < 0)
            for (int g = 0; g < count(); ++g)
                if (find(g) == g && (keeper < 0 || size[std::size_t(g)] > size[std::size_t(keeper)]))
                    keeper = g;
        return keeper;
    }

private:
    static constexpr std::size_t kStep = 64;  // faces a fill takes per turn

    bool running(int g) const { return m_head[std::size_t(g)] < m_visited[std::size_t(g)].size(); }

    int liveRoots() {
        std::fill(m_live.begin(), m_live.end(), 0);
        int live = 0;
        for (int g = 0; g < count(); ++g)
            if (running(g) && !m_live[std::size_t(find(g))]) m_live[std::size_t(find(g))] = 1, ++live;
        return live;
    }

    // The fills are most of the work (on a T joint, half the branch): straight on the arrays,
    // a face's three half-edges by next(), an edge by half-edge index / 2.
    void advance(int g) {
        std::vector<FH>& fill = m_visited[std::size_t(g)];
        for (std::size_t k = 0; k < kStep && running(g); ++k) {
            const FH f = fill[m_head[std::size_t(g)]++];
            auto h = m_mesh.halfedge_handle(f);
            for (int side = 0; side < 3; ++side, h = m_mesh.next_halfedge_handle(h)) {
                if (!crossable(m_flags[std::size_t(h.idx() >> 1)])) continue;
                const FH o = m_mesh.face_handle(HH(h.idx() ^ 1));
                if (!o.is_valid()) continue;
                int& l = m_label[std::size_t(o.idx())];
                if (l == m_region) {
                    l = -(2 + g);
                    fill.push_back(o);
                } else if (l <= -2) {
                    const int a = find(g), b = find(-l - 2);
                    if (a != b) m_root[std::size_t(std::max(a, b))] = std::min(a, b);
                }
            }
        }
    }

    const TriMesh& m_mesh;
    std::vector<int>& m_label;
    const std::vector<std::uint8_t>& m_flags;
    const int m_region;
    std::vector<int> m_root;            // union-find of the fills that met
    std::vector<std::vector<FH>> m_visited;
    std::vector<std::size_t> m_head;    // per fill: its next face to expand
    std::vector<char> m_live;           // per root, reused every turn
};

// `region` with several edited pieces in it: the pieces the fills tell apart get new ids
// (region's attributes and removed flag), one keeps `region`. Old faces that leave the region
// are appended to `changed` with `region`.
void splitRegion(const TriMesh& mesh, std::vector<int>& label,
                 const std::vector<std::uint8_t>& flags, std::vector<Region>& regions,
                 int region, const std::vector<const std::vector<FH>*>& pieces,
                 std::vector<std::pair<FH, int>>* changed) {
    LockstepFills fills(mesh, label, flags, region, pieces);
    fills.run();
    const int keeper = fills.keeper();  // its unvisited faces still hold `region`
    std::vector<int> idOfRoot(pieces.size(), -1);
    for (int g = 0; g < fills.count(); ++g) {
        const int r = fills.find(g);
        int& id = idOfRoot[std::size_t(r)];
        if (id < 0) id = r == keeper ? region : addRegionLike(regions, region);
        const std::vector<FH>& fill = fills.visited(g);
        for (FH f : fill) label[std::size_t(f.idx())] = id;
        // Old faces (after the piece's own) that leave the region: recorded for an undo.
        if (changed && id != region)
            for (std::size_t k = pieces[std::size_t(g)]->size(); k < fill.size(); ++k)
                changed->emplace_back(fill[k], region);
    }
}

// findRegions(), appending to `changed` (if given) every face not in `created` whose region
// it changes, with the region the face had.
void findRegionsListingChanges(ShellMesh& shell, const std::vector<FH>& created,
                               std::vector<std::pair<FH, int>>* changed) {
    if (!changed) return shell.findRegions();
    const TriMesh& m = shell.mesh();
    std::vector<int> before(m.n_faces());
    for (auto f : m.all_faces()) before[std::size_t(f.idx())] = shell.faceRegion(f);
    std::unordered_set<int> isNew;
    for (FH f : created) isNew.insert(f.idx());
    shell.findRegions();
    for (auto f : m.faces())
        if (!isNew.count(f.idx()) && shell.faceRegion(f) != before[std::size_t(f.idx())])
            changed->emplace_back(f, before[std::size_t(f.idx())]);
}

}  // namespace

void ShellMesh::updateRegions(const std::vector<TriMesh::FaceHandle>& created,
                              std::vector<std::pair<TriMesh::FaceHandle, int>>* changed) {
    const std::optional<std::vector<EditedPiece>> pieces = editedPieces(*this, created);
    if (!pieces) return findRegionsListingChanges(*this, created, changed);
    std::map<int, std::vector<const std::vector<FH>*>> piecesOf;  // region -> its pieces' faces
    for (const EditedPiece& piece : *pieces) piecesOf[piece.parent].push_back(&piece.faces);
    std::vector<int>& label = m_mesh->property(m_region).data_vector();
    const std::vector<std::uint8_t>& flags = m_mesh->property(m_edgeFlags).data_vector();
    for (const auto& [region, members] : piecesOf) {
        if (region < 0) {  // new faces with no region around them and none they replaced
            for (const std::vector<FH>* faces : members) {
                const int id = addRegionLike(m_regions, -1);
                for (FH f : *faces) setFaceRegion(f, id);
            }
        } else if (members.size() == 1) {  // nothing cut off
            for (FH f : *members[0]) setFaceRegion(f, region);
        } else {
            splitRegion(*m_mesh, label, flags, m_regions, region, members, changed);
        }
    }
}

Vec2 ShellMesh::wrapUv(Vec2 uv) const { return wrapIntoDomain(uv, periods()); }

Box3 ShellMesh::faceBox(TriMesh::FaceHandle f) const {
    Box3 box;
    box.min = Vec3::Constant(std::numeric_limits<double>::infinity());
    box.max = -box.min;
    // Around the face's half-edges directly (no circulator): this runs once per face when the
    // R-tree is rebuilt.
    const auto h0 = m_mesh->halfedge_handle(f);
    auto h = h0;
    do {
        const Vec3 p = position(m_mesh->to_vertex_handle(h));
        box.min = box.min.cwiseMin(p);
        box.max = box.max.cwiseMax(p);
        h = m_mesh->next_halfedge_handle(h);
    } while (h != h0);
    return box;
}

void ShellMesh::rebuildFaceIndex() { buildFaceIndex(); }

// Const: it changes only the mutable index (what a deferred build does to a const mesh).
void ShellMesh::buildFaceIndex() const {
    std::vector<Box3> boxes(m_mesh->n_faces());
    for (auto f : m_mesh->faces()) boxes[std::size_t(f.idx())] = faceBox(f);
    m_faceIndex.build(boxes);
    // Deleted faces (skipped by faces()) are packed with a dummy box, then taken out again.
    for (auto f : m_mesh->all_faces())
        if (m_mesh->status(f).deleted()) m_faceIndex.remove(f.idx(), boxes[std::size_t(f.idx())]);
    m_faceIndexDeferred.store(false, std::memory_order_release);
}

void ShellMesh::buildDeferredFaceIndex() const {
    // One lock for all meshes: taken only by a deferred build, which is rare and long.
    static std::mutex lock;
    const std::lock_guard<std::mutex> guard(lock);
    if (!faceIndexDeferred()) return;  // another thread built it meanwhile
    buildFaceIndex();
}

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                            Vec3* barycentric) {
    Vec3 unused;
    Vec3& bary = barycentric ? *barycentric : unused;
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return bary = Vec3(1, 0, 0), a;
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return bary = Vec3(0, 1, 0), b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        bary = Vec3(1 - v, v, 0);
        return a + v * ab;
    }
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return bary = Vec3(0, 0, 1), c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        bary = Vec3(1 - w, 0, w);
        return a + w * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        bary = Vec3(0, 1 - w, w);
        return b + w * (c - b);
    }
    const double denom = va + vb + vc;
    if (!(std::abs(denom) > 0.0)) {  // no area: its nearest vertex
        const double da = (p - a).squaredNorm(), db = (p - b).squaredNorm(), dc = (p - c).squaredNorm();
        if (da <= db && da <= dc) return bary = Vec3(1, 0, 0), a;
        if (db <= dc) return bary = Vec3(0, 1, 0), b;
        return bary = Vec3(0, 0, 1), c;
    }
    const double v = vb / denom, w = vc / denom;
    bary = Vec3(1 - v - w, v, w);
    return a + v * ab + w * ac;
}

double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    return (p - closestPointOnTriangle(p, a, b, c)).norm();
}

TriMesh::FaceHandle ShellMesh::nearestFace(const Vec3& p, double* distance) const {
    TriMesh::FaceHandle best;
    double bestDistance = std::numeric_limits<double>::infinity();
    // Box distance is a lower bound of the true distance: stop once it exceeds the best found.
    ensureFaceIndex();
    m_faceIndex.visitNearest(p, [&](int face, double boxDistance) {
        if (boxDistance > bestDistance) return false;
        const auto f = m_mesh->face_handle(face);
        if (m_mesh->status(f).deleted()) return true;
        auto fv = m_mesh->cfv_iter(f);
        const Vec3 a = position(*fv), b = position(*++fv), c = position(*++fv);
        const double d = pointTriangleDistance(p, a, b, c);
        if (d < bestDistance) {
            bestDistance = d;
            best = f;
        }
        return true;
    });
    if (distance) *distance = bestDistance;
    return best;
}

std::optional<Vec3> ShellMesh::pointSelectingRegion(int region) const {
    const TriMesh& m = *m_mesh;
    const auto centroid = [&](TriMesh::FaceHandle f) {
        Vec3 sum = Vec3::Zero();
        for (auto v : m.fv_range(f)) sum += position(v);
        return Vec3(sum / 3.0);
    };
    const auto selects = [&](const Vec3& p) {
        const auto f = nearestFace(p);
        return f.is_valid() && faceRegion(f) == region;
    };
    const auto awayFromOtherRegions = [&](TriMesh::FaceHandle f) {
        for (auto v : m.fv_range(f))
            for (auto g : m.vf_range(v))
                if (faceRegion(g) != region) return false;
        return true;
    };
    // First the faces away from the region's border, then the others: on the border a
    // sliver's centroid can be as near a neighbour of another region as its own face.
    for (const bool interior : {true, false}) {
        for (auto f : m.faces()) {
            if (faceRegion(f) != region || awayFromOtherRegions(f) != interior) continue;
            const Vec3 p = centroid(f);
            if (selects(p)) return p;
        }
    }
    return std::nullopt;
}

std::optional<ShellMesh::RayHit> ShellMesh::rayCast(const Vec3& origin, const Vec3& direction,
                                                    double maxT, bool skipRemoved) const {
    if (!(maxT > 0.0) || !origin.allFinite() || !direction.allFinite() || direction.squaredNorm() == 0.0)
        return std::nullopt;
    std::optional<RayHit> best;
    ensureFaceIndex();
    for (const int fi : m_faceIndex.querySegment(origin, origin + maxT * direction)) {
        const auto f = m_mesh->face_handle(fi);
        if (m_mesh->status(f).deleted()) continue;
        if (skipRemoved && m_regions.at(std::size_t(faceRegion(f))).removed) continue;
        auto fv = m_mesh->cfv_iter(f);
        const Vec3 a = position(*fv), b = position(*++fv), c = position(*++fv);
        const Vec3 e1 = b - a, e2 = c - a;
        const Vec3 pvec = direction.cross(e2);
        const double det = e1.dot(pvec);
        // Parallel to the face (relative to the face's and the direction's sizes): no hit.
        if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm() * direction.norm()) continue;
        const Vec3 tvec = origin - a;
        const double u = tvec.dot(pvec) / det;
        if (u < 0.0 || u > 1.0) continue;
        const Vec3 qvec = tvec.cross(e1);
        const double v = direction.dot(qvec) / det;
        if (v < 0.0 || u + v > 1.0) continue;
        const double t = e2.dot(qvec) / det;
        if (!(t > 0.0) || t > maxT || (best && t >= best->t)) continue;
        best = RayHit{f, t, origin + t * direction, Vec3(1.0 - u - v, u, v)};
    }
    return best;
}

double ShellMesh::faceArea(TriMesh::FaceHandle f) const {
    auto fv = m_mesh->cfv_iter(f);
    const Vec3 a = position(*fv), b = position(*++fv), c = position(*++fv);
    return 0.5 * (b - a).cross(c - a).norm();
}

double ShellMesh::faceAlpha(TriMesh::FaceHandle f) const {
    auto fv = m_mesh->cfv_iter(f);
    const Vec3 a = position(*fv), b = position(*++fv), c = position(*++fv);
    return triangleAlpha(a, b, c);
}

}  // namespace shellforge
