#include "mesh/structured_mesh.h"

#include <array>
#include <cmath>
#include <future>
#include <sstream>

namespace shellforge {

SideParameters SideParameters::uniform(int nu, int nv) {
    SideParameters s;
    for (int i = 0; i <= nu; ++i) s.bottom.push_back(double(i) / nu);
    for (int j = 0; j <= nv; ++j) s.left.push_back(double(j) / nv);
    s.top = s.bottom;
    s.right = s.left;
    return s;
}

namespace {

void checkSide(const std::vector<double>& side, const char* name) {
    if (side.size() < 2) throw MeshingError(std::string(name) + " side needs at least one segment");
    if (side.front() != 0.0 || side.back() != 1.0)
        throw MeshingError(std::string(name) + " side parameters must run from 0 to 1");
    for (std::size_t k = 1; k < side.size(); ++k)
        if (!(side[k] > side[k - 1]))
            throw MeshingError(std::string(name) + " side parameters must increase");
}

}  // namespace

ShellMesh meshStructured(const Surface& surface, const SideParameters& sides, double tolerance) {
    checkSide(sides.bottom, "bottom");
    checkSide(sides.top, "top");
    checkSide(sides.left, "left");
    checkSide(sides.right, "right");
    if (sides.bottom.size() != sides.top.size())
        throw MeshingError("opposite sides v = 0 and v = 1 have different segment counts");
    if (sides.left.size() != sides.right.size())
        throw MeshingError("opposite sides u = 0 and u = 1 have different segment counts");
    const int nu = int(sides.bottom.size()) - 1;
    const int nv = int(sides.left.size()) - 1;
    const bool closedU = surface.periodicU(), closedV = surface.periodicV();
    // Fewer than 3 segments around a closed direction would join two faces along both edges.
    if (closedU && nu < 3) throw MeshingError("a closed direction needs at least 3 segments (u)");
    if (closedV && nv < 3) throw MeshingError("a closed direction needs at least 3 segments (v)");

    const auto index = [&](int i, int j) { return std::size_t(j) * std::size_t(nu + 1) + std::size_t(i); };
    // (u,v) of node (i,j): recomputed when the vertices are added rather than stored, which
    // keeps 16 bytes a node off the memory peak (the R-tree is being built meanwhile).
    const auto nodeUv = [&](int i, int j) {
        // Intersection of u = (1-v) b_i + v t_i with v = (1-u) l_j + u r_j.
        const double b = sides.bottom[std::size_t(i)], du = sides.top[std::size_t(i)] - b;
        const double l = sides.left[std::size_t(j)], dv = sides.right[std::size_t(j)] - l;
        double u = (b + l * du) / (1.0 - du * dv);
        double v = l + u * dv;
        // Boundary nodes exactly on their sides, whatever the rounding.
        if (j == 0) v = 0.0, u = b;
        if (j == nv) v = 1.0, u = sides.top[std::size_t(i)];
        if (i == 0) u = 0.0, v = l;
        if (i == nu) u = 1.0, v = sides.right[std::size_t(j)];
        return Vec2(u, v);
    };
    const std::size_t nodes = (std::size_t(nu) + 1) * (std::size_t(nv) + 1);
    std::vector<Vec3> points(nodes);
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i <= nu; ++i) {
            const Vec2 p = nodeUv(i, j);
            points[index(i, j)] = surface.point(p.x(), p.y());
        }
    }

    const auto collapsed = [&](int i0, int j0, int di, int dj, int count) {
        for (int k = 1; k <= count; ++k)
            if ((points[index(i0 + k * di, j0 + k * dj)] - points[index(i0, j0)]).norm() > tolerance)
                return false;
        return true;
    };
    const bool bottomPoint = collapsed(0, 0, 1, 0, nu), topPoint = collapsed(0, nv, 1, 0, nu);
    const bool leftPoint = collapsed(0, 0, 0, 1, nv), rightPoint = collapsed(nu, 0, 0, 1, nv);
    if (bottomPoint && topPoint && leftPoint && rightPoint)
        throw MeshingError("all four sides of the surface collapse to points: it has no area");

    // Canonical node of each grid node after welding seams and collapsed sides.
    const auto canonical = [&](int i, int j) {
        if (closedU && i == nu) i = 0;
        if (closedV && j == nv) j = 0;
        if ((bottomPoint && j == 0) || (topPoint && j == nv)) i = 0;
        if ((leftPoint && i == 0) || (rightPoint && i == nu)) j = 0;
        return std::pair<int, int>(i, j);
    };

    // Number the mesh vertices: canonical grid nodes in grid order, which is the order the
    // vertices are added below, so vertex k of the mesh is node gridOfVertex[k].
    std::vector<int> vertexOf(nodes);
    std::vector<std::size_t> gridOfVertex;
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i <= nu; ++i) {
            const auto [ci, cj] = canonical(i, j);
            if (ci == i && cj == j) {
                vertexOf[index(i, j)] = int(gridOfVertex.size());
                gridOfVertex.push_back(index(i, j));
            } else {
                const double gap = (points[index(i, j)] - points[index(ci, cj)]).norm();
                if (gap > tolerance) {
                    std::ostringstream message;
                    message << "seam nodes do not coincide: node (" << i << ", " << j << ") is "
                            << gap << " away from node (" << ci << ", " << cj << ")";
                    throw MeshingError(message.str());
                }
                vertexOf[index(i, j)] = vertexOf[index(ci, cj)];
            }
        }
    }

    // The triangles as vertex numbers, before any mesh exists, so the face R-tree can be built
    // from them on a second thread while this one builds the half-edge mesh: the two take
    // about the same time and do not touch each other's data.
    const std::size_t quads = std::size_t(nu) * std::size_t(nv);
    std::vector<std::array<int, 3>> triangles;
    triangles.reserve(2 * quads);
    std::array<int, 4> ring{};
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            // Counter-clockwise in (u,v), so the face normal follows su x sv.
            const std::size_t corner[4] = {index(i, j), index(i + 1, j), index(i + 1, j + 1),
                                           index(i, j + 1)};
            int n = 0;
            for (std::size_t k : corner)
                if (n == 0 || ring[std::size_t(n - 1)] != vertexOf[k]) ring[std::size_t(n++)] = vertexOf[k];
            if (n > 1 && ring[0] == ring[std::size_t(n - 1)]) --n;
            if (n == 3) {
                triangles.push_back({ring[0], ring[1], ring[2]});
            } else if (n == 4) {
                const double ac = (points[corner[0]] - points[corner[2]]).squaredNorm();
                const double bd = (points[corner[1]] - points[corner[3]]).squaredNorm();
                // Ties (a cylinder's quads are rectangles) go to the a-c diagonal every time.
                if (ac <= bd * (1.0 + 1e-12)) {
                    triangles.push_back({ring[0], ring[1], ring[2]});
                    triangles.push_back({ring[0], ring[2], ring[3]});
                } else {
                    triangles.push_back({ring[0], ring[1], ring[3]});
                    triangles.push_back({ring[1], ring[2], ring[3]});
                }
            }
        }
    }

    // Face boxes and the bulk-loaded R-tree, concurrently. The boxes are those faceBox() gives:
    // the same vertex positions, so the same doubles and the same tree as rebuildFaceIndex().
    // Small meshes skip the thread (deferred: run by get() below), its start-up would cost more
    // than it saves.
    const auto policy = triangles.size() >= 20000 ? std::launch::async : std::launch::deferred;
    auto futureIndex = std::async(policy, [&] {
        std::vector<Box3> boxes(triangles.size());
        for (std::size_t t = 0; t < triangles.size(); ++t) {
            const Vec3& a = points[gridOfVertex[std::size_t(triangles[t][0])]];
            const Vec3& b = points[gridOfVertex[std::size_t(triangles[t][1])]];
            const Vec3& c = points[gridOfVertex[std::size_t(triangles[t][2])]];
            boxes[t].min = a.cwiseMin(b).cwiseMin(c);
            boxes[t].max = a.cwiseMax(b).cwiseMax(c);
        }
        FaceIndex faceIndex;
        faceIndex.build(boxes);
        return faceIndex;
    });

    ShellMesh result;
    result.setPeriods(closedU ? 1.0 : 0.0, closedV ? 1.0 : 0.0);
    TriMesh& mesh = result.mesh();
    result.reserveRoom(gridOfVertex.size(), 3 * quads + std::size_t(nu + nv), 2 * quads);
    for (std::size_t k = 0; k < gridOfVertex.size(); ++k) {
        const std::size_t g = gridOfVertex[k];
        const auto vh = mesh.add_vertex(toOm(points[g]));  // vertex handle k
        result.setUv(vh, nodeUv(int(g % std::size_t(nu + 1)), int(g / std::size_t(nu + 1))));
    }
    bool allFacesAdded = true;
    for (const auto& t : triangles)
        allFacesAdded &= mesh.add_face(mesh.vertex_handle(t[0]), mesh.vertex_handle(t[1]),
                                       mesh.vertex_handle(t[2])).is_valid();
    for (auto e : mesh.edges())
        result.setEdgeFlags(e, mesh.is_boundary(e) ? std::uint8_t(EdgeOnBoundary) : std::uint8_t(0));
    result.findRegions();
    FaceIndex faceIndex = futureIndex.get();
    // OpenMesh refuses a face that would make the mesh non-manifold (a surface folded onto
    // itself within tolerance): then face numbers no longer match the triangle list, and the
    // index is rebuilt from the mesh itself.
    if (allFacesAdded)
        result.faceIndex() = std::move(faceIndex);
    else
        result.rebuildFaceIndex();
    return result;
}

}  // namespace shellforge
