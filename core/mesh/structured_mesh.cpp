#include "mesh/structured_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <sstream>
#include <utility>

#include "geometry/format.h"

namespace shellforge {

SideParameters SideParameters::uniform(int nu, int nv) {
    SideParameters s;
    for (int i = 0; i <= nu; ++i) s.bottom.push_back(double(i) / nu);
    for (int j = 0; j <= nv; ++j) s.left.push_back(double(j) / nv);
    s.top = s.bottom;
    s.right = s.left;
    return s;
}

// The stages of meshStructured, in order: check the sides, place the grid's nodes on the
// surface, find the welds (seams, collapsed sides), number the vertices, split the quads into
// triangles, then build the face R-tree (on a second thread for large meshes) while the
// half-edge mesh is assembled.
namespace {

void checkSide(const std::vector<double>& side, const char* name) {
    if (side.size() < 2) throw MeshingError(std::string(name) + " side needs at least one segment");
    if (side.front() != 0.0 || side.back() != 1.0)
        throw MeshingError(std::string(name) + " side parameters must run from 0 to 1");
    for (std::size_t k = 1; k < side.size(); ++k)
        if (!(side[k] > side[k - 1]))
            throw MeshingError(std::string(name) + " side parameters must increase");
}

// The (nu + 1) x (nv + 1) grid of nodes (i, j) and where each lies in (u,v). The (u,v) is
// recomputed when needed rather than stored, which keeps 16 bytes a node off the memory peak
// (the R-tree is being built meanwhile).
struct NodeGrid {
    const SideParameters& sides;
    int nu = 0, nv = 0;

    std::size_t index(int i, int j) const {
        return std::size_t(j) * std::size_t(nu + 1) + std::size_t(i);
    }
    std::size_t size() const { return (std::size_t(nu) + 1) * (std::size_t(nv) + 1); }
    int column(std::size_t node) const { return int(node % std::size_t(nu + 1)); }
    int row(std::size_t node) const { return int(node / std::size_t(nu + 1)); }

    Vec2 uv(int i, int j) const {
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
    }
};

// The grid of `sides` after checking them against each other and against the surface's
// closed directions. Throws MeshingError.
NodeGrid checkedGrid(const Surface& surface, const SideParameters& sides) {
    checkSide(sides.bottom, "bottom");
    checkSide(sides.top, "top");
    checkSide(sides.left, "left");
    checkSide(sides.right, "right");
    if (sides.bottom.size() != sides.top.size())
        throw MeshingError("opposite sides v = 0 and v = 1 have different segment counts");
    if (sides.left.size() != sides.right.size())
        throw MeshingError("opposite sides u = 0 and u = 1 have different segment counts");
    const NodeGrid grid{sides, int(sides.bottom.size()) - 1, int(sides.left.size()) - 1};
    // Fewer than 3 segments around a closed direction would join two faces along both edges.
    if (surface.periodicU() && grid.nu < 3)
        throw MeshingError("a closed direction needs at least 3 segments (u)");
    if (surface.periodicV() && grid.nv < 3)
        throw MeshingError("a closed direction needs at least 3 segments (v)");
    return grid;
}

// Every node's point on the surface, by grid index.
std::vector<Vec3> nodePoints(const Surface& surface, const NodeGrid& grid) {
    std::vector<Vec3> points(grid.size());
    for (int j = 0; j <= grid.nv; ++j) {
        for (int i = 0; i <= grid.nu; ++i) {
            const Vec2 p = grid.uv(i, j);
            points[grid.index(i, j)] = surface.point(p.x(), p.y());
        }
    }
    return points;
}

// Which grid nodes are one mesh vertex: the closed directions' seams and the sides that
// collapse to a point (a pole, an apex).
struct GridWelds {
    bool closedU = false, closedV = false;
    bool bottomPoint = false, topPoint = false, leftPoint = false, rightPoint = false;

    // The node that stands for node (i, j) after welding.
    std::pair<int, int> canonical(const NodeGrid& grid, int i, int j) const {
        if (closedU && i == grid.nu) i = 0;
        if (closedV && j == grid.nv) j = 0;
        if ((bottomPoint && j == 0) || (topPoint && j == grid.nv)) i = 0;
        if ((leftPoint && i == 0) || (rightPoint && i == grid.nu)) j = 0;
        return {i, j};
    }
};

// A side collapses when all its nodes are within `tolerance` of its first. Throws
// MeshingError when all four do (no area).
GridWelds findWelds(const Surface& surface, const NodeGrid& grid, const std::vector<Vec3>& points,
                    double tolerance) {
    const auto collapsed = [&](int i0, int j0, int di, int dj, int count) {
        for (int k = 1; k <= count; ++k)
            if ((points[grid.index(i0 + k * di, j0 + k * dj)] - points[grid.index(i0, j0)]).norm() >
                tolerance)
                return false;
        return true;
    };
    GridWelds welds;
    welds.closedU = surface.periodicU();
    welds.closedV = surface.periodicV();
    welds.bottomPoint = collapsed(0, 0, 1, 0, grid.nu);
    welds.topPoint = collapsed(0, grid.nv, 1, 0, grid.nu);
    welds.leftPoint = collapsed(0, 0, 0, 1, grid.nv);
    welds.rightPoint = collapsed(grid.nu, 0, 0, 1, grid.nv);
    if (welds.bottomPoint && welds.topPoint && welds.leftPoint && welds.rightPoint)
        throw MeshingError("all four sides of the surface collapse to points: it has no area");
    return welds;
}

// Mesh vertices are the canonical grid nodes in grid order, which is the order they are added
// to the mesh, so vertex k of the mesh is node gridOfVertex[k].
struct VertexNumbering {
    std::vector<int> vertexOf;              // per grid node: its mesh vertex
    std::vector<std::size_t> gridOfVertex;  // per mesh vertex: its canonical grid node
};

// Throws MeshingError when a welded node is farther than `tolerance` from its canonical node
// (a seam that does not close).
VertexNumbering numberVertices(const NodeGrid& grid, const GridWelds& welds,
                               const std::vector<Vec3>& points, double tolerance) {
    VertexNumbering numbering;
    numbering.vertexOf.resize(grid.size());
    for (int j = 0; j <= grid.nv; ++j) {
        for (int i = 0; i <= grid.nu; ++i) {
            const auto [ci, cj] = welds.canonical(grid, i, j);
            if (ci == i && cj == j) {
                numbering.vertexOf[grid.index(i, j)] = int(numbering.gridOfVertex.size());
                numbering.gridOfVertex.push_back(grid.index(i, j));
                continue;
            }
            const double gap = (points[grid.index(i, j)] - points[grid.index(ci, cj)]).norm();
            if (gap > tolerance) {
                std::ostringstream message;
                message << "seam nodes do not coincide: node (" << i << ", " << j << ") is " << gap
                        << " away from node (" << ci << ", " << cj << ")";
                throw MeshingError(message.str());
            }
            numbering.vertexOf[grid.index(i, j)] = numbering.vertexOf[grid.index(ci, cj)];
        }
    }
    return numbering;
}

// The triangles as vertex numbers, counter-clockwise in (u,v) so the face normal follows
// su x sv: each quad split by its shorter 3D diagonal, a quad with a welded edge (at a pole)
// one triangle, a quad welded to a segment none.
// `cells` gets, per triangle, its cell's index + 1 when the cell is split in two (the pair the
// FE export merges back into a quad), else 0.
std::vector<std::array<int, 3>> gridTriangles(const NodeGrid& grid, const std::vector<Vec3>& points,
                                              const std::vector<int>& vertexOf,
                                              std::vector<int>& cells) {
    std::vector<std::array<int, 3>> triangles;
    triangles.reserve(2 * std::size_t(grid.nu) * std::size_t(grid.nv));
    cells.reserve(triangles.capacity());
    std::array<int, 4> ring{};
    for (int j = 0; j < grid.nv; ++j) {
        for (int i = 0; i < grid.nu; ++i) {
            const std::size_t corner[4] = {grid.index(i, j), grid.index(i + 1, j),
                                           grid.index(i + 1, j + 1), grid.index(i, j + 1)};
            int n = 0;
            for (std::size_t k : corner)
                if (n == 0 || ring[std::size_t(n - 1)] != vertexOf[k])
                    ring[std::size_t(n++)] = vertexOf[k];
            if (n > 1 && ring[0] == ring[std::size_t(n - 1)]) --n;
            if (n == 3) {
                triangles.push_back({ring[0], ring[1], ring[2]});
                cells.push_back(0);
            } else if (n == 4) {
                const int cell = j * grid.nu + i + 1;
                cells.insert(cells.end(), {cell, cell});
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
    return triangles;
}

// The bulk-loaded R-tree of the triangles' boxes. The boxes are those ShellMesh::faceBox()
// gives (the same vertex positions, so the same doubles and the same tree as
// rebuildFaceIndex()), computed before any mesh exists so this can run on another thread.
FaceIndex indexTriangles(const std::vector<std::array<int, 3>>& triangles,
                         const std::vector<Vec3>& points,
                         const std::vector<std::size_t>& gridOfVertex) {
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
}

// Adds the vertices (with their (u,v)) and the triangles to the empty mesh `result` and flags
// the open boundary's edges. False when OpenMesh refused a face (it would have made the mesh
// non-manifold: a surface folded onto itself within tolerance).
bool addVerticesAndFaces(ShellMesh& result, const NodeGrid& grid, const std::vector<Vec3>& points,
                         const VertexNumbering& numbering,
                         const std::vector<std::array<int, 3>>& triangles,
                         const std::vector<int>& cells) {
    TriMesh& mesh = result.mesh();
    const std::size_t quads = std::size_t(grid.nu) * std::size_t(grid.nv);
    result.reserveRoom(numbering.gridOfVertex.size(), 3 * quads + std::size_t(grid.nu + grid.nv),
                       2 * quads);
    for (const std::size_t g : numbering.gridOfVertex) {
        const auto vh = mesh.add_vertex(toOm(points[g]));  // vertex handle k for gridOfVertex[k]
        result.setUv(vh, grid.uv(grid.column(g), grid.row(g)));
    }
    bool allFacesAdded = true;
    for (std::size_t k = 0; k < triangles.size(); ++k) {
        const auto& t = triangles[k];
        const auto f = mesh.add_face(mesh.vertex_handle(t[0]), mesh.vertex_handle(t[1]),
                                     mesh.vertex_handle(t[2]));
        // Set on the face added, not by index: a refused face shifts the face numbers.
        if (f.is_valid())
            result.setStructuredCell(f, cells[k]);
        else
            allFacesAdded = false;
    }
    for (auto e : mesh.edges())
        result.setEdgeFlags(e,
                            mesh.is_boundary(e) ? std::uint8_t(EdgeOnBoundary) : std::uint8_t(0));
    return allFacesAdded;
}

}  // namespace

ShellMesh meshStructured(const Surface& surface, const SideParameters& sides, double tolerance) {
    const NodeGrid grid = checkedGrid(surface, sides);
    const std::vector<Vec3> points = nodePoints(surface, grid);
    const GridWelds welds = findWelds(surface, grid, points, tolerance);
    const VertexNumbering numbering = numberVertices(grid, welds, points, tolerance);
    std::vector<int> cells;
    const std::vector<std::array<int, 3>> triangles =
        gridTriangles(grid, points, numbering.vertexOf, cells);

    // The R-tree on a second thread while this one builds the half-edge mesh: the two take
    // about the same time and do not touch each other's data. Small meshes skip the thread
    // (deferred: run by get() below), its start-up would cost more than it saves.
    const auto policy = triangles.size() >= 20000 ? std::launch::async : std::launch::deferred;
    auto futureIndex = std::async(
        policy, [&] { return indexTriangles(triangles, points, numbering.gridOfVertex); });

    ShellMesh result;
    result.setPeriods(welds.closedU ? 1.0 : 0.0, welds.closedV ? 1.0 : 0.0);
    const bool allFacesAdded =
        addVerticesAndFaces(result, grid, points, numbering, triangles, cells);
    result.findRegions();
    FaceIndex faceIndex = futureIndex.get();
    // A refused face leaves the face numbers out of step with the triangle list: the index is
    // then rebuilt from the mesh itself.
    if (allFacesAdded)
        result.faceIndex() = std::move(faceIndex);
    else
        result.rebuildFaceIndex();
    return result;
}

std::array<int, 2> structuredSegmentsForSize(const Surface& surface, double size) {
    if (!(size > 0.0) || !std::isfinite(size))
        throw MeshingError("element size must be a finite number > 0, got " + formatNumber(size));
    constexpr int kPieces = 256;
    const auto isoLength = [&](bool alongU) {
        double length = 0.0;
        Vec3 a = alongU ? surface.point(0.0, 0.5) : surface.point(0.5, 0.0);
        for (int i = 1; i <= kPieces; ++i) {
            const double t = double(i) / kPieces;
            const Vec3 b = alongU ? surface.point(t, 0.5) : surface.point(0.5, t);
            length += (b - a).norm();
            a = b;
        }
        return length;
    };
    const auto count = [&](double length, bool periodic) {
        const double n = std::round(length / size);
        const int least = periodic ? 3 : 1;
        if (!(n >= least)) return least;  // also NaN
        return int(std::min(n, 1e6));
    };
    return {count(isoLength(true), surface.periodicU()), count(isoLength(false), surface.periodicV())};
}

}  // namespace shellforge
