#include "model/fe_assembly.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "geometry/chart.h"
#include "model/internal/flat_surfaces.h"
#include "ops/surface_newton.h"

// Stages: the kept faces numbered as flattenSurfaces numbers them (detail::flattenKeptFaces);
// the faces paired into quads where asked; elements sorted by group; then the mid-side nodes,
// each computed once per pair of corner nodes.
namespace shellforge {
namespace {
using namespace mesh_handles;

// Whether mesh vertices lie on their exact surface: (u,v) finite (an extrusion gives its
// vertices off the surface NaN) and S(u,v) at the vertex within the tolerance. Evaluated once
// per vertex asked about.
class OnSurface {
public:
    OnSurface(const Evaluation& ev, double tolerance) : m_ev(ev), m_tolerance(tolerance), m_state(ev.surfaces.size()) {}

    std::optional<Vec2> uv(int s, VH v) {
        const EvaluatedSurface& surface = m_ev.surfaces[std::size_t(s)];
        std::vector<signed char>& state = m_state[std::size_t(s)];
        if (state.empty()) state.assign(surface.mesh.mesh().n_vertices(), -1);
        signed char& known = state[std::size_t(v.idx())];
        const Vec2 uv = surface.mesh.uv(v);
        if (known < 0) {
            known = std::isfinite(uv.x()) && std::isfinite(uv.y()) &&
                    (surface.surface->point(uv.x(), uv.y()) - surface.mesh.position(v)).norm() <= m_tolerance;
        }
        if (!known) return std::nullopt;
        return uv;
    }

private:
    const Evaluation& m_ev;
    double m_tolerance;
    std::vector<std::vector<signed char>> m_state;  // per surface, per vertex: -1 unknown, 0 off, 1 on
};

std::uint64_t pairKey(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// The trimming edges of every surface of the evaluation (exported or not, kept or removed:
// the curve lies on both surfaces whichever side is exported), keyed by their ends merged
// across surfaces, so that a trimming edge finds the same edge on the other surface.
class TrimmingEdges {
public:
    TrimmingEdges(const Evaluation& ev, double mergeDistance) : m_pointOf(ev.surfaces.size()) {
        detail::PointBuckets buckets(mergeDistance);
        for (std::size_t s = 0; s < ev.surfaces.size(); ++s) {
            const ShellMesh& mesh = ev.surfaces[s].mesh;
            for (auto e : mesh.mesh().edges()) {
                if (!(mesh.edgeFlags(e) & EdgeOnTrimming)) continue;
                const HH h = mesh.mesh().halfedge_handle(e, 0);
                const int a = point(mesh, int(s), mesh.mesh().from_vertex_handle(h), buckets);
                const int b = point(mesh, int(s), mesh.mesh().to_vertex_handle(h), buckets);
                m_edges[pairKey(a, b)].emplace_back(int(s), e.idx());
            }
        }
    }

    // The same edge on another surface: (surface, edge), nullopt when there is none.
    std::optional<std::pair<int, EH>> other(const ShellMesh& mesh, int s, EH e) const {
        const HH h = mesh.mesh().halfedge_handle(e, 0);
        const auto& points = m_pointOf[std::size_t(s)];
        const auto a = points.find(mesh.mesh().from_vertex_handle(h).idx());
        const auto b = points.find(mesh.mesh().to_vertex_handle(h).idx());
        if (a == points.end() || b == points.end()) return std::nullopt;
        const auto it = m_edges.find(pairKey(a->second, b->second));
        if (it == m_edges.end()) return std::nullopt;
        for (auto [t, edge] : it->second)
            if (t != s) return std::pair<int, EH>(t, EH(edge));
        return std::nullopt;
    }

private:
    int point(const ShellMesh& mesh, int s, VH v, detail::PointBuckets& buckets) {
        auto [it, added] = m_pointOf[std::size_t(s)].emplace(v.idx(), -1);
        if (!added) return it->second;
        const Vec3 p = mesh.position(v);
        int id = buckets.find(p, s, [&](int i) { return m_points[std::size_t(i)]; });
        if (id < 0) {
            id = int(m_points.size());
            m_points.push_back(p);
            buckets.insert(p, id, s);
        }
        return it->second = id;
    }

    std::vector<Vec3> m_points;
    std::vector<std::unordered_map<int, int>> m_pointOf;  // per surface: vertex -> point id
    std::unordered_map<std::uint64_t, std::vector<std::pair<int, int>>> m_edges;  // ends -> (surface, edge)
};

// Mid-side nodes, one per pair of corner nodes: an edge shared by neighbours, on one surface or
// across two, gets one node, computed by the first element that asks.
class MidSideNodes {
public:
    MidSideNodes(const Evaluation& ev, const detail::FlatSurfaces& flat, FeModel& fe,
                 std::vector<std::vector<int>>& edgeNode, double tolerance, double mergeDistance)
        : m_ev(ev), m_flat(flat), m_fe(fe), m_edgeNode(edgeNode), m_onSurface(ev, tolerance),
          m_trimming(ev, mergeDistance), m_tolerance(tolerance) {}

    int node(int s, HH h) {
        const TriMesh& m = m_ev.surfaces[std::size_t(s)].mesh.mesh();
        int& cached = m_edgeNode[std::size_t(s)][std::size_t(m.edge_handle(h).idx())];
        if (cached >= 0) return cached;
        const std::vector<int>& vertexNode = m_flat.vertexNode[std::size_t(s)];
        const auto key = pairKey(vertexNode[std::size_t(m.from_vertex_handle(h).idx())],
                                 vertexNode[std::size_t(m.to_vertex_handle(h).idx())]);
        auto [it, added] = m_byCorners.emplace(key, int(m_fe.nodes.size()));
        if (added) m_fe.nodes.push_back(middle(s, h));
        return cached = it->second;
    }

private:
    Vec3 middle(int s, HH h);
    std::optional<Vec3> onBoth(int s, EH e, const Vec2& uvMiddle, const Vec3& start, const Vec3& chord);

    const Evaluation& m_ev;
    const detail::FlatSurfaces& m_flat;
    FeModel& m_fe;
    std::vector<std::vector<int>>& m_edgeNode;
    OnSurface m_onSurface;
    TrimmingEdges m_trimming;
    double m_tolerance;
    std::unordered_map<std::uint64_t, int> m_byCorners;
};

// S at the middle of the edge's (u,v); on a trimming edge the point on both surfaces; the
// straight middle where an end is off the surface, and where the curved middle is farther from
// the chord's middle than half the chord (more than a half turn of an arc: an edge whose (u,v)
// do not describe it, such as one across an extruded wall between two vertices left on the
// surface).
Vec3 MidSideNodes::middle(int s, HH h) {
    const EvaluatedSurface& surface = m_ev.surfaces[std::size_t(s)];
    const TriMesh& m = surface.mesh.mesh();
    const VH a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const Vec3 pa = surface.mesh.position(a), pb = surface.mesh.position(b);
    const Vec3 straight = 0.5 * (pa + pb);
    const std::optional<Vec2> uvA = m_onSurface.uv(s, a), uvB = m_onSurface.uv(s, b);
    if (!uvA || !uvB) return straight;
    Vec2 ua = *uvA, ub = unwrapNear(*uvB, ua, surface.mesh.periods());
    fixPoles(*surface.surface, ua, ub);
    // Across a seam the unwrapped middle can lie outside the domain, where a closed Coons
    // patch (a pontoon's tube) is clamped, not periodic: evaluate its copy inside.
    const Vec2 uvMiddle = surface.mesh.wrapUv(0.5 * (ua + ub));
    Vec3 q = surface.surface->point(uvMiddle.x(), uvMiddle.y());
    const EH e = m.edge_handle(h);
    if (surface.mesh.edgeFlags(e) & EdgeOnTrimming)
        if (const auto both = onBoth(s, e, uvMiddle, q, pb - pa)) q = *both;
    return (q - straight).norm() <= 0.5 * (pb - pa).norm() ? q : straight;
}

// The point on both surfaces of a trimming edge, by Newton from the S-middle in the plane
// through it across the chord; nullopt when there is no other surface (a trimming edge whose
// partner mesh is off its surface there) or Newton fails (then the S-middle stands).
std::optional<Vec3> MidSideNodes::onBoth(int s, EH e, const Vec2& uvMiddle, const Vec3& start,
                                         const Vec3& chord) {
    const EvaluatedSurface& surface = m_ev.surfaces[std::size_t(s)];
    const auto other = m_trimming.other(surface.mesh, s, e);
    if (!other) return std::nullopt;
    const EvaluatedSurface& second = m_ev.surfaces[std::size_t(other->first)];
    const HH h = second.mesh.mesh().halfedge_handle(other->second, 0);
    const auto a = m_onSurface.uv(other->first, second.mesh.mesh().from_vertex_handle(h));
    const auto b = m_onSurface.uv(other->first, second.mesh.mesh().to_vertex_handle(h));
    if (!a || !b) return std::nullopt;
    Vec2 ua = *a, ub = unwrapNear(*b, ua, second.mesh.periods());
    fixPoles(*second.surface, ua, ub);
    const SurfaceSurfacePoint hit = relaxOntoBoth(*surface.surface, uvMiddle, *second.surface,
                                                  second.mesh.wrapUv(0.5 * (ua + ub)), start, chord, m_tolerance);
    if (hit.status != SolveStatus::Converged) return std::nullopt;
    return hit.point;
}

// An element before its nodes are numbered: the mesh half-edges of its sides in corner order
// (side k runs from corner k to corner k + 1), so corner k is side k's start.
struct ElementDraft {
    int surface = 0;
    int group = 0;
    std::array<int, 2> faces{-1, -1};
    std::array<HH, 4> sides;  // default: invalid handles
    int corners = 3;
};

// The half-edge of f across which f and its neighbour are the two halves of one grid cell (same
// cell, same region, an edge with no flags), else invalid.
HH cellDiagonal(const ShellMesh& mesh, FH f) {
    const int cell = mesh.structuredCell(f);
    if (!cell) return HH();
    const TriMesh& m = mesh.mesh();
    for (HH h : m.fh_range(f)) {
        const FH g = m.opposite_face_handle(h);
        if (g.is_valid() && !m.status(g).deleted() && mesh.structuredCell(g) == cell &&
            mesh.faceRegion(g) == mesh.faceRegion(f) && !mesh.edgeFlags(m.edge_handle(h)))
            return h;
    }
    return HH();
}

// The elements of the flattened faces, one per face or (quads) one per pair, in face order,
// then stably sorted by group. A quad is emitted at the lower-index face of its pair.
std::vector<ElementDraft> draftElements(const Evaluation& ev, const detail::FlatSurfaces& flat, bool quads) {
    std::vector<ElementDraft> drafts;
    drafts.reserve(flat.faces.size());
    for (const detail::FlatFace& face : flat.faces) {
        const ShellMesh& mesh = ev.surfaces[std::size_t(face.surface)].mesh;
        const TriMesh& m = mesh.mesh();
        const FH f = m.face_handle(face.face);
        ElementDraft d;
        d.surface = face.surface;
        d.group = face.group;
        d.faces = {face.face, -1};
        const HH diagonal = quads ? cellDiagonal(mesh, f) : HH();
        if (diagonal.is_valid()) {
            const HH o = m.opposite_halfedge_handle(diagonal);
            const FH g = m.face_handle(o);
            if (g.idx() < f.idx()) continue;  // emitted with g
            // f = (a, b, c) from the diagonal a->b, g = (b, a, d): the quad b, c, a, d keeps
            // the faces' counter-clockwise order.
            d.faces[1] = g.idx();
            d.sides = {m.next_halfedge_handle(diagonal), m.prev_halfedge_handle(diagonal),
                       m.next_halfedge_handle(o), m.prev_halfedge_handle(o)};
            d.corners = 4;
        } else {
            // From the face's half-edge's end: the corners in fv_range order, as flattenSurfaces.
            const HH h = m.halfedge_handle(f);
            d.sides = {m.next_halfedge_handle(h), m.prev_halfedge_handle(h), h, HH()};
        }
        drafts.push_back(d);
    }
    std::stable_sort(drafts.begin(), drafts.end(),
                     [](const ElementDraft& x, const ElementDraft& y) { return x.group < y.group; });
    return drafts;
}

ElementShape shapeOf(int corners, bool midSides) {
    if (corners == 3) return midSides ? ElementShape::Tri6 : ElementShape::Tri3;
    return midSides ? ElementShape::Quad8 : ElementShape::Quad4;
}

// FeModel::materials (all of the model's, in file order) and the groups with their regions'
// attributes. Throws ModelError for a material name the model does not define.
void addGroups(const Model& model, const Evaluation& ev, const detail::FlatSurfaces& flat,
               const std::string& fileName, FeModel& fe) {
    for (const MaterialSpec& m : model.materials)
        fe.materials.push_back({m.name, m.youngsModulus, m.poissonRatio, m.density, m.yieldStress});
    for (const detail::FlatGroup& g : flat.groups) {
        const EvaluatedSurface& s = ev.surfaces[std::size_t(g.surface)];
        const Region& region = s.mesh.regions()[std::size_t(g.region)];
        FeGroup group{g.name, std::nullopt, region.attributes.thickness, region.attributes.offset.value_or(0.0)};
        if (const auto& name = region.attributes.material) {
            const auto it = std::find_if(model.materials.begin(), model.materials.end(),
                                         [&](const MaterialSpec& m) { return m.name == *name; });
            if (it == model.materials.end())
                throw ModelError(fileName + ": surfaces." + s.name + " region " + std::to_string(region.id) +
                                 ": material \"" + *name + "\" is not defined in \"materials\"");
            group.material = int(it - model.materials.begin());
        }
        fe.groups.push_back(group);
    }
}

}  // namespace

FeModel assembleFeMesh(const Model& model, const Evaluation& evaluation,
                       const std::vector<std::string>& surfaces, ElementShape shape,
                       const std::string& fileName, FeMeshMap* map) {
    // The merge distance the exports use (cli_main, the GUI), so a Tri3 deck has their nodes.
    const double mergeDistance = std::max(evaluation.tolerance, 1e-12);
    const detail::FlatSurfaces flat = detail::flattenKeptFaces(evaluation, surfaces, mergeDistance);
    FeModel fe;
    fe.nodes = flat.nodes;
    addGroups(model, evaluation, flat, fileName, fe);

    const bool quads = cornerCount(shape) == 4;
    const bool midSides = nodeCount(shape) > cornerCount(shape);
    std::vector<std::vector<int>> edgeNode(evaluation.surfaces.size());
    for (std::size_t s = 0; s < evaluation.surfaces.size(); ++s)
        edgeNode[s].assign(evaluation.surfaces[s].mesh.mesh().n_edges(), -1);
    std::optional<MidSideNodes> midSide;
    if (midSides) midSide.emplace(evaluation, flat, fe, edgeNode, mergeDistance, mergeDistance);  // the tolerance, never 0

    const std::vector<ElementDraft> drafts = draftElements(evaluation, flat, quads);
    fe.elements.reserve(drafts.size());
    if (map) {
        *map = FeMeshMap{};
        map->elements.reserve(drafts.size());
    }
    for (const ElementDraft& d : drafts) {
        const TriMesh& m = evaluation.surfaces[std::size_t(d.surface)].mesh.mesh();
        const std::vector<int>& vertexNode = flat.vertexNode[std::size_t(d.surface)];
        FeElement element{shapeOf(d.corners, midSides), {}, d.group};
        for (int k = 0; k < d.corners; ++k) {
            const HH side = d.sides[std::size_t(k)];
            element.nodes[std::size_t(k)] = vertexNode[std::size_t(m.from_vertex_handle(side).idx())];
            if (midSide) element.nodes[std::size_t(d.corners + k)] = midSide->node(d.surface, side);
        }
        fe.elements.push_back(element);
        if (map) {
            const int region = evaluation.surfaces[std::size_t(d.surface)].mesh.faceRegion(m.face_handle(d.faces[0]));
            map->elements.push_back({d.surface, region, d.faces});
        }
    }
    if (map) {
        map->vertexNode = flat.vertexNode;
        for (std::size_t s = 0; s < evaluation.surfaces.size(); ++s)
            if (map->vertexNode[s].empty()) map->vertexNode[s].assign(evaluation.surfaces[s].mesh.mesh().n_vertices(), -1);
        map->edgeNode = std::move(edgeNode);
    }
    return fe;
}

}  // namespace shellforge
