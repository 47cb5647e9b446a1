#include "mesh/local_refinement.h"

#include <algorithm>
#include <cmath>

namespace shellforge {

namespace {

using namespace mesh_handles;

// Longest-edge paths and the splits per face are bounded (see the header).
constexpr int kMaxPath = 64;
constexpr int kMaxSplitsPerFace = 64;
// A parameter direction whose derivative is this small against the other's is degenerate at
// that point (a sphere's or cone's pole or apex): its parameter there says nothing.
constexpr double kDegenerate = 1e-9;

bool fixedEdge(const ShellMesh& shell, EH e) {
    return (shell.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming)) != 0;
}

bool touchesFixed(const ShellMesh& shell, VH v) {
    const TriMesh& m = shell.mesh();
    for (auto h : m.voh_range(v))
        if (fixedEdge(shell, m.edge_handle(h)) || m.is_boundary(m.edge_handle(h))) return true;
    return false;
}

// Which parameters are degenerate at v (0: none, 1: u, 2: v).
int degenerateParameters(const ShellMesh& shell, const Surface& s, VH v) {
    const Vec2 uv = shell.uv(v);
    Vec3 su, sv;
    s.derivatives(uv.x(), uv.y(), su, sv);
    const double nu = su.norm(), nv = sv.norm();
    int d = 0;
    if (nu <= kDegenerate * nv) d |= 1;
    if (nv <= kDegenerate * nu) d |= 2;
    return d;
}

// The (u,v) midpoint of v0 v1, continuous across seams and taking a pole's missing parameter
// from the other end.
Vec2 midpointUv(const ShellMesh& shell, const Surface& s, VH v0, VH v1) {
    const Vec2 uv0 = shell.uv(v0), uv1 = shell.uvNear(v1, uv0);
    Vec2 mid = 0.5 * (uv0 + uv1);
    const int d0 = degenerateParameters(shell, s, v0), d1 = degenerateParameters(shell, s, v1);
    for (int k = 0; k < 2; ++k) {
        const int bit = 1 << k;
        if ((d0 & bit) && !(d1 & bit)) mid[k] = uv1[k];
        if ((d1 & bit) && !(d0 & bit)) mid[k] = uv0[k];
    }
    return mid;
}

double edgeLength(const TriMesh& m, EH e) {
    const HH h = m.halfedge_handle(e, 0);
    return (m.point(m.to_vertex_handle(h)) - m.point(m.from_vertex_handle(h))).norm();
}

// The longest edge of f, ties broken by the larger index, as a halfedge of f.
HH longestHalfedge(const TriMesh& m, FH f) {
    HH best;
    double bestLength = -1.0;
    for (auto h : m.fh_range(f)) {
        const double l = edgeLength(m, m.edge_handle(h));
        if (l > bestLength || (l == bestLength && m.edge_handle(h).idx() > m.edge_handle(best).idx())) {
            best = h;
            bestLength = l;
        }
    }
    return best;
}

class Splitter {
public:
    Splitter(ShellMesh& shell, const Surface& surface, MeshCheckpoint& checkpoint,
             std::vector<char>& touched)
        : m_shell(shell), m_mesh(shell.mesh()), m_surface(surface), m_checkpoint(checkpoint),
          m_touched(touched) {}

    bool isTouched(FH f) const {
        return f.is_valid() && std::size_t(f.idx()) < m_touched.size() && m_touched[std::size_t(f.idx())];
    }

    // Bisects edge e and the one or two faces at it.
    void split(EH e) {
        const HH h0 = m_mesh.halfedge_handle(e, 0), h1 = m_mesh.halfedge_handle(e, 1);
        const VH v0 = m_mesh.from_vertex_handle(h0), v1 = m_mesh.to_vertex_handle(h0);
        const std::uint8_t flags = m_shell.edgeFlags(e);
        // The faces at e, with the vertex opposite e in each and its region.
        struct Side {
            FH face;
            VH opposite;
            int region = 0;
        };
        std::vector<Side> sides;
        for (const HH h : {h0, h1}) {
            const FH f = m_mesh.face_handle(h);
            if (!f.is_valid()) continue;
            sides.push_back({f, m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h)),
                             m_shell.faceRegion(f)});
        }
        std::vector<VH> stars = {v0, v1};
        for (const Side& s : sides) stars.push_back(s.opposite);
        m_checkpoint.keepStars(stars);
        const bool indexed = !m_shell.faceIndex().empty();
        if (indexed)
            for (const Side& s : sides) m_shell.faceIndex().remove(s.face.idx(), m_shell.faceBox(s.face));

        const Vec2 uv = midpointUv(m_shell, m_surface, v0, v1);
        const Vec3 p = m_surface.point(uv.x(), uv.y());
        if (fixedEdge(m_shell, e) || m_mesh.is_boundary(e) || touchesFixed(m_shell, v0) ||
            touchesFixed(m_shell, v1)) {
            if (m_result.nearFixed++ == 0) m_result.firstNearFixed = p;
        }
        m_shell.reserveRoom(1, 3, 2);
        const VH v = m_mesh.add_vertex(toOm(p));
        m_shell.setUv(v, m_shell.wrapUv(uv));
        m_mesh.split_edge(e, v);

        for (auto h : m_mesh.voh_range(v)) {
            const VH to = m_mesh.to_vertex_handle(h);
            m_shell.setEdgeFlags(m_mesh.edge_handle(h), (to == v0 || to == v1) ? flags : 0);
        }
        for (auto f : m_mesh.vf_range(v)) {
            int region = sides.empty() ? 0 : sides.front().region;
            for (auto w : m_mesh.fv_range(f))
                for (const Side& s : sides)
                    if (w == s.opposite) region = s.region;
            m_shell.setFaceRegion(f, region);
            m_shell.setStructuredCell(f, 0);
            if (std::size_t(f.idx()) >= m_touched.size()) m_touched.resize(m_mesh.n_faces(), 0);
            m_touched[std::size_t(f.idx())] = 1;
            if (indexed) m_shell.faceIndex().insert(f.idx(), m_shell.faceBox(f));
        }
        ++m_result.edgeSplits;
        m_result.faceSplits += int(sides.size());
    }

    // The terminal edge of f's longest-edge propagation path: the path stops at the surface's
    // boundary, at fixed edges (split, never crossed: the faces beyond belong to another
    // region) and at an edge that is the longest of both its faces.
    EH terminalEdge(FH f) const {
        HH h = longestHalfedge(m_mesh, f);
        for (int step = 0; step < kMaxPath; ++step) {
            const EH e = m_mesh.edge_handle(h);
            const FH g = m_mesh.opposite_face_handle(h);
            if (!g.is_valid() || fixedEdge(m_shell, e)) break;
            const HH next = longestHalfedge(m_mesh, g);
            if (m_mesh.edge_handle(next) == e) break;
            h = next;
        }
        return m_mesh.edge_handle(h);
    }

    // Longest-edge bisection of f (Rivara): split the terminal edge of f's longest-edge
    // propagation path until that edge is f's own longest edge.
    void refine(FH f) {
        for (int round = 0; round < kMaxSplitsPerFace; ++round) {
            const EH own = m_mesh.edge_handle(longestHalfedge(m_mesh, f));
            const EH e = terminalEdge(f);
            split(e);
            if (e == own) return;
        }
    }

    LocalRefinement m_result;

private:
    ShellMesh& m_shell;
    TriMesh& m_mesh;
    const Surface& m_surface;
    MeshCheckpoint& m_checkpoint;
    std::vector<char>& m_touched;
};

}  // namespace

LocalRefinement splitEdges(ShellMesh& mesh, const Surface& surface, const std::vector<int>& edges,
                           MeshCheckpoint& checkpoint, std::vector<char>& touched) {
    Splitter splitter(mesh, surface, checkpoint, touched);
    TriMesh& m = mesh.mesh();
    for (const int ei : edges) {
        if (ei < 0 || std::size_t(ei) >= m.n_edges()) continue;
        const EH e = m.edge_handle(ei);
        if (m.status(e).deleted()) continue;
        if (splitter.isTouched(m.face_handle(m.halfedge_handle(e, 0))) ||
            splitter.isTouched(m.face_handle(m.halfedge_handle(e, 1))))
            continue;
        splitter.split(e);
    }
    return splitter.m_result;
}

LocalRefinement refineFaces(ShellMesh& mesh, const Surface& surface, const std::vector<int>& faces,
                            MeshCheckpoint& checkpoint, std::vector<char>& touched) {
    Splitter splitter(mesh, surface, checkpoint, touched);
    TriMesh& m = mesh.mesh();
    for (const int fi : faces) {
        if (fi < 0 || std::size_t(fi) >= m.n_faces()) continue;
        const FH f = m.face_handle(fi);
        if (m.status(f).deleted() || splitter.isTouched(f)) continue;
        splitter.refine(f);
    }
    return splitter.m_result;
}

}  // namespace shellforge
