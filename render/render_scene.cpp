#include "render_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <thread>

#include "mesh/metric_edge_deviation.h"
#include "mesh/quality.h"
#include "mesh/shell_mesh.h"
#include "model/document.h"

namespace shellforge {

namespace {

// Runs body(begin, end) over [0, count) split into contiguous chunks, one per hardware thread
// (at most 8), on the calling thread alone when the work is small: exact surface normals cost
// a few hundred nanoseconds per vertex and dominate building a large scene.
template <class Body>
void parallelFor(std::size_t count, std::size_t minPerThread, const Body& body) {
    const std::size_t hardware = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t threads = std::clamp<std::size_t>(
        count / std::max<std::size_t>(minPerThread, 1), 1, std::min<std::size_t>(hardware, 8));
    if (threads <= 1) {
        body(std::size_t(0), count);
        return;
    }
    std::vector<std::thread> workers;
    workers.reserve(threads - 1);
    const std::size_t chunk = (count + threads - 1) / threads;
    for (std::size_t t = 1; t < threads; ++t) {
        const std::size_t begin = std::min(count, t * chunk);
        const std::size_t end = std::min(count, begin + chunk);
        workers.emplace_back([&body, begin, end] { body(begin, end); });
    }
    body(std::size_t(0), std::min(count, chunk));
    for (std::thread& worker : workers) {
        worker.join();
    }
}

void growBox(glm::dvec3& lo, glm::dvec3& hi, const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

struct FlaggedEdge {
    std::uint32_t a = 0, b = 0;
};

// Chains edges into polylines: open chains run between vertices where the edges do not simply
// continue (ends, T- and X-junctions of curves, degree != 2); what is left are closed loops.
void chainEdges(const ShellMesh& mesh, const std::vector<FlaggedEdge>& edges, LineSet& out) {
    out = LineSet{};
    if (edges.empty()) {
        return;
    }
    // Vertex -> incident edges, as a sorted list of (vertex, edge) pairs: the flagged edges are
    // O(sqrt(faces)), so nothing proportional to the mesh is allocated.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> incidence;
    incidence.reserve(edges.size() * 2);
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
        incidence.emplace_back(edges[e].a, e);
        incidence.emplace_back(edges[e].b, e);
    }
    std::sort(incidence.begin(), incidence.end());
    auto range = [&incidence](std::uint32_t v) {
        auto lo = std::lower_bound(incidence.begin(), incidence.end(),
                                   std::pair<std::uint32_t, std::uint32_t>(v, 0));
        auto hi = lo;
        while (hi != incidence.end() && hi->first == v) ++hi;
        return std::pair(lo, hi);
    };
    auto degree = [&range](std::uint32_t v) {
        auto [lo, hi] = range(v);
        return hi - lo;
    };

    std::vector<bool> used(edges.size(), false);
    const TriMesh& m = mesh.mesh();
    auto emit = [&](std::uint32_t v, Vec2& previousUv, bool first) {
        const auto vh = m.vertex_handle(int(v));
        const auto& p = m.point(vh);
        out.positions.insert(out.positions.end(), {float(p[0]), float(p[1]), float(p[2])});
        // Along a polyline (u, v) is made continuous across a periodic seam, so a circle
        // round a cylinder is one stroke from u = 0 to u = 1 in the parameter view.
        const Vec2 uv = first ? mesh.uv(vh) : mesh.uvNear(vh, previousUv);
        out.uvs.insert(out.uvs.end(), {float(uv.x()), float(uv.y())});
        out.vertexIds.push_back(v);
        previousUv = uv;
    };
    auto walk = [&](std::uint32_t start, std::uint32_t firstEdge) {
        Vec2 uv;
        emit(start, uv, true);
        std::uint32_t v = start, e = firstEdge;
        while (true) {
            used[e] = true;
            v = edges[e].a == v ? edges[e].b : edges[e].a;
            emit(v, uv, false);
            if (v == start || degree(v) != 2) {
                break;
            }
            auto [lo, hi] = range(v);
            const std::uint32_t next = lo->second == e ? (lo + 1)->second : lo->second;
            if (used[next]) {
                break;
            }
            e = next;
        }
        out.starts.push_back(std::uint32_t(out.vertexIds.size()));
    };
    for (std::size_t i = 0; i < incidence.size(); ++i) {
        const auto [v, e] = incidence[i];
        if (!used[e] && degree(v) != 2) {
            walk(v, e);
        }
    }
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
        if (!used[e]) {
            walk(edges[e].a, e);
        }
    }
}

// Unit normal of a live face and its corners' halfedges (each pointing to its corner vertex),
// in the order buildRenderSurface lists the triangle's vertices.
std::array<TriMesh::HalfedgeHandle, 3> cornerHalfedges(const TriMesh& m, TriMesh::FaceHandle f) {
    auto h = m.halfedge_handle(f);
    std::array<TriMesh::HalfedgeHandle, 3> corners;
    for (auto& c : corners) {
        c = h;
        h = m.next_halfedge_handle(h);
    }
    return corners;
}

glm::dvec3 faceCross(const TriMesh& m, TriMesh::FaceHandle f) {
    const auto c = cornerHalfedges(m, f);
    const auto a = m.point(m.to_vertex_handle(c[0])), b = m.point(m.to_vertex_handle(c[1])),
               d = m.point(m.to_vertex_handle(c[2]));
    const glm::dvec3 pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]), pd(d[0], d[1], d[2]);
    return glm::cross(pb - pa, pd - pa);  // length: twice the area
}

// A faceted surface: sharp edges (dihedral angle over kSharpEdgeAngleDeg, or one face only)
// split each vertex's faces into fans; every fan after the first gets a copy of the vertex, and
// each fan the area-weighted normal of its faces. The kept triangles are re-indexed to their
// fans' vertices and the sharp edges (not boundary or trimming) chained into out.sharp.
void splitAtSharpEdges(const ShellMesh& mesh, const std::vector<bool>& faceKept, RenderSurface& out) {
    const TriMesh& m = mesh.mesh();
    const double cosSharp = std::cos(kSharpEdgeAngleDeg * 3.14159265358979323846 / 180.0);
    std::vector<glm::dvec3> cross(m.n_faces(), glm::dvec3(0.0));
    for (auto f : m.faces()) cross[std::size_t(f.idx())] = faceCross(m, f);
    auto live = [&](TriMesh::FaceHandle f) { return f.is_valid() && !m.status(f).deleted(); };
    std::vector<bool> sharp(m.n_edges(), false);
    std::vector<FlaggedEdge> sharpLines;
    for (auto e : m.edges()) {
        const auto f0 = m.face_handle(m.halfedge_handle(e, 0)), f1 = m.face_handle(m.halfedge_handle(e, 1));
        if (!live(f0) || !live(f1)) {
            sharp[std::size_t(e.idx())] = true;  // an open border: nothing to smooth across
            continue;
        }
        const glm::dvec3 n0 = cross[std::size_t(f0.idx())], n1 = cross[std::size_t(f1.idx())];
        const double l0 = glm::length(n0), l1 = glm::length(n1);
        if (!(l0 > 0.0 && l1 > 0.0) || glm::dot(n0, n1) >= cosSharp * l0 * l1) continue;
        sharp[std::size_t(e.idx())] = true;
        const bool drawn = faceKept[std::size_t(f0.idx())] || faceKept[std::size_t(f1.idx())];
        if (drawn && !(mesh.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming)))
            sharpLines.push_back({std::uint32_t(m.from_vertex_handle(m.halfedge_handle(e, 0)).idx()),
                                  std::uint32_t(m.to_vertex_handle(m.halfedge_handle(e, 0)).idx())});
    }
    // Per corner (the halfedge pointing to the corner's vertex): the vertex it is drawn with.
    std::vector<std::uint32_t> cornerVertex(m.n_halfedges(), 0);
    // Per vertex, reused: its corners, their fans (union-find), each fan's vertex and normal.
    std::vector<TriMesh::HalfedgeHandle> corners;
    std::vector<int> fan;
    std::vector<std::pair<int, std::uint32_t>> fanVertex;
    std::vector<glm::dvec3> fanNormal;
    for (auto v : m.vertices()) {
        corners.clear();
        for (auto h : m.vih_range(v))
            if (live(m.face_handle(h))) corners.push_back(h);
        // Fans: corners joined across the non-sharp edges at v (small union-find, valence-sized).
        fan.assign(corners.size(), 0);
        for (std::size_t i = 0; i < fan.size(); ++i) fan[i] = int(i);
        auto root = [&](int i) {
            while (fan[std::size_t(i)] != i) i = fan[std::size_t(i)];
            return i;
        };
        for (std::size_t i = 0; i < corners.size(); ++i) {
            if (sharp[std::size_t(m.edge_handle(corners[i]).idx())]) continue;
            // Across the edge into v: the neighbour's corner at v is the halfedge before the
            // opposite one.
            const auto other = m.prev_halfedge_handle(m.opposite_halfedge_handle(corners[i]));
            const auto it = std::find(corners.begin(), corners.end(), other);
            if (it != corners.end()) fan[std::size_t(root(int(i)))] = root(int(it - corners.begin()));
        }
        fanVertex.clear();
        fanNormal.clear();
        for (std::size_t i = 0; i < corners.size(); ++i) {
            const int r = root(int(i));
            auto found = std::find_if(fanVertex.begin(), fanVertex.end(), [r](const auto& p) { return p.first == r; });
            if (found == fanVertex.end()) {
                const bool first = fanVertex.empty();
                const std::uint32_t index = first ? std::uint32_t(v.idx()) : std::uint32_t(out.positions.size() / 3);
                if (!first) {
                    for (int k = 0; k < 3; ++k) out.positions.push_back(out.positions[3 * std::size_t(v.idx()) + std::size_t(k)]);
                    for (int k = 0; k < 2; ++k) out.uvs.push_back(out.uvs[2 * std::size_t(v.idx()) + std::size_t(k)]);
                    for (int k = 0; k < 3; ++k) out.normals.push_back(0.0f);
                }
                fanVertex.emplace_back(r, index);
                fanNormal.emplace_back(0.0);
                found = fanVertex.end() - 1;
            }
            const auto k = std::size_t(found - fanVertex.begin());
            fanNormal[k] += cross[std::size_t(m.face_handle(corners[i]).idx())];
            cornerVertex[std::size_t(corners[i].idx())] = found->second;
        }
        for (std::size_t k = 0; k < fanVertex.size(); ++k) {
            const double length = glm::length(fanNormal[k]);
            if (!(length > 0.0)) continue;  // keeps the accumulated normal
            for (int c = 0; c < 3; ++c) out.normals[3 * fanVertex[k].second + std::uint32_t(c)] = float(fanNormal[k][c] / length);
        }
    }
    for (std::size_t t = 0; t < out.faceIds.size(); ++t) {
        const auto c = cornerHalfedges(m, m.face_handle(int(out.faceIds[t])));
        for (std::size_t k = 0; k < 3; ++k) out.indices[3 * t + k] = cornerVertex[std::size_t(c[k].idx())];
    }
    chainEdges(mesh, sharpLines, out.sharp);
}

}  // namespace

std::size_t RenderScene::triangleCount() const {
    std::size_t count = 0;
    for (const RenderSurface& surface : surfaces) count += surface.triangleCount();
    return count;
}

RenderSurface buildRenderSurface(const EvaluatedSurface& evaluated) {
    RenderSurface out;
    out.name = evaluated.name;
    const ShellMesh& mesh = evaluated.mesh;
    const TriMesh& m = mesh.mesh();
    const std::size_t vertexCount = m.n_vertices();
    const std::size_t faceCount = m.n_faces();
    out.regionCount = int(mesh.regions().size());

    // Region ids index this table; ids the table does not know count as kept.
    std::vector<bool> removedRegion;
    for (const Region& region : mesh.regions()) {
        if (region.id >= 0) {
            if (std::size_t(region.id) >= removedRegion.size()) {
                removedRegion.resize(std::size_t(region.id) + 1, false);
            }
            removedRegion[std::size_t(region.id)] = region.removed;
        }
    }
    auto faceKept = [&](TriMesh::FaceHandle f) {
        if (!f.is_valid() || m.status(f).deleted()) return false;
        const int region = mesh.faceRegion(f);
        return !(region >= 0 && std::size_t(region) < removedRegion.size() &&
                 removedRegion[std::size_t(region)]);
    };

    out.positions.resize(vertexCount * 3);
    out.uvs.resize(vertexCount * 2);
    const OpenMesh::Vec3d* points = vertexCount ? m.points() : nullptr;
    for (std::size_t v = 0; v < vertexCount; ++v) {
        for (int k = 0; k < 3; ++k) out.positions[3 * v + k] = float(points[v][k]);
        const Vec2 uv = mesh.uv(m.vertex_handle(int(v)));
        out.uvs[2 * v] = float(uv.x());
        out.uvs[2 * v + 1] = float(uv.y());
    }

    // Faces: the kept ones become triangles; every live face (also removed ones) adds its
    // area-weighted normal to its vertices, so shading does not change where a neighbouring
    // region was removed.
    std::vector<glm::dvec3> accumulated(vertexCount, glm::dvec3(0.0));
    out.indices.reserve(faceCount * 3);
    out.faceIds.reserve(faceCount);
    out.faceRegions.reserve(faceCount);
    out.faceAlphas.reserve(faceCount);
    std::vector<bool> vertexUsed(vertexCount, false);
    for (std::size_t fi = 0; fi < faceCount; ++fi) {
        const auto f = m.face_handle(int(fi));
        if (m.status(f).deleted()) continue;
        auto h = m.halfedge_handle(f);
        std::array<std::uint32_t, 3> v{};
        for (int k = 0; k < 3; ++k) {
            v[k] = std::uint32_t(m.to_vertex_handle(h).idx());
            h = m.next_halfedge_handle(h);
        }
        const Vec3 a = toVec3(points[v[0]]), b = toVec3(points[v[1]]), c = toVec3(points[v[2]]);
        const Vec3 n = (b - a).cross(c - a);
        for (std::uint32_t vi : v) accumulated[vi] += glm::dvec3(n.x(), n.y(), n.z());
        if (!faceKept(f)) continue;
        out.indices.insert(out.indices.end(), v.begin(), v.end());
        out.faceIds.push_back(std::uint32_t(fi));
        out.faceRegions.push_back(mesh.faceRegion(f));
        out.faceAlphas.push_back(float(triangleAlpha(a, b, c)));
        for (std::uint32_t vi : v) vertexUsed[vi] = true;
    }
    if (evaluated.sizeField && evaluated.surface) {
        const std::vector<float> deviation = metricEdgeLengthDeviation(mesh, *evaluated.surface, *evaluated.sizeField);
        out.faceMetricDeviations.reserve(out.faceIds.size());
        for (std::uint32_t f : out.faceIds) out.faceMetricDeviations.push_back(deviation[f]);
    }

    // Normals: the exact one of the surface at the vertex's (u,v) where there is a surface,
    // turned to the side the faces' winding gives (the mesh's orientation is what front and
    // back mean on screen), and the accumulated face normal otherwise (no surface, or a vertex
    // off it).
    out.normals.resize(vertexCount * 3);
    const Surface* surface = evaluated.surface.get();
    parallelFor(vertexCount, 20000, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            glm::dvec3 n = accumulated[v];
            const double length = glm::length(n);
            n = length > 0.0 ? n / length : glm::dvec3(0.0, 0.0, 1.0);
            const Vec2 uv = mesh.uv(m.vertex_handle(int(v)));
            // A vertex off the surface (NaN uv: an extruded wall) has only the faces' normal;
            // a plane would answer any uv with its normal.
            if (surface && uv.allFinite()) {
                const Vec3 exact = surface->normal(uv.x(), uv.y());
                glm::dvec3 e(exact.x(), exact.y(), exact.z());
                const double el = glm::length(e);
                if (std::isfinite(el) && el > 0.0) {
                    e /= el;
                    n = (length > 0.0 && glm::dot(e, n) < 0.0) ? -e : e;
                }
            }
            for (int k = 0; k < 3; ++k) out.normals[3 * v + k] = float(n[k]);
        }
    });

    if (!surface) {
        std::vector<bool> kept(faceCount, false);
        for (std::uint32_t fi : out.faceIds) kept[fi] = true;
        splitAtSharpEdges(mesh, kept, out);
    }

    bool anyUsed = false;
    for (std::size_t v = 0; v < vertexCount; ++v) {
        if (!vertexUsed[v]) continue;
        const glm::dvec3 p(points[v][0], points[v][1], points[v][2]);
        if (!anyUsed) {
            out.boxMin = out.boxMax = p;
            anyUsed = true;
        }
        growBox(out.boxMin, out.boxMax, p);
    }

    // The (u,v) mesh. On a periodic surface a face across the seam has vertices near u = 0
    // and near u = 1; it is drawn where its centroid lies, in [0, period), with private copies
    // of the vertices that had to be shifted.
    out.uvPoints = out.uvs;
    out.uvIndices = out.indices;
    const double periodU = mesh.periodU(), periodV = mesh.periodV();
    if (periodU > 0.0 || periodV > 0.0) {
        // Only faces whose stored (u,v) spread over half a period straddle the seam; the
        // check on the arrays above skips the circulator for all the others.
        auto spansSeam = [&](std::size_t t, int axis, double period) {
            if (!(period > 0.0)) return false;
            float lo = out.uvs[2 * out.indices[3 * t] + std::size_t(axis)], hi = lo;
            for (std::size_t k = 1; k < 3; ++k) {
                const float c = out.uvs[2 * out.indices[3 * t + k] + std::size_t(axis)];
                lo = std::min(lo, c);
                hi = std::max(hi, c);
            }
            return double(hi - lo) > 0.5 * period;
        };
        for (std::size_t t = 0; t < out.faceIds.size(); ++t) {
            if (!spansSeam(t, 0, periodU) && !spansSeam(t, 1, periodV)) continue;
            const auto f = m.face_handle(int(out.faceIds[t]));
            std::array<Vec2, 3> uv = mesh.faceUv(f);
            const Vec2 centroid = (uv[0] + uv[1] + uv[2]) / 3.0;
            Vec2 shift(0.0, 0.0);
            if (periodU > 0.0) shift.x() = -periodU * std::floor(centroid.x() / periodU);
            if (periodV > 0.0) shift.y() = -periodV * std::floor(centroid.y() / periodV);
            // faceUv starts at the face's first vertex in circulator order; match it to ours.
            auto fv = m.cfv_iter(f);
            for (int k = 0; k < 3; ++k, ++fv) {
                const std::uint32_t vi = std::uint32_t(fv->idx());
                const Vec2 p = uv[std::size_t(k)] + shift;
                const float pu = float(p.x()), pv = float(p.y());
                if (pu == out.uvs[2 * vi] && pv == out.uvs[2 * vi + 1]) continue;
                for (int j = 0; j < 3; ++j) {
                    if (out.uvIndices[3 * t + std::size_t(j)] == vi) {
                        out.uvIndices[3 * t + std::size_t(j)] =
                            std::uint32_t(out.uvPoints.size() / 2);
                    }
                }
                out.uvPoints.push_back(pu);
                out.uvPoints.push_back(pv);
            }
        }
    }
    bool anyUv = false;
    for (std::uint32_t index : out.uvIndices) {
        const glm::dvec2 p(out.uvPoints[2 * index], out.uvPoints[2 * index + 1]);
        if (!anyUv) {
            out.uvMin = out.uvMax = p;
            anyUv = true;
        }
        out.uvMin = glm::min(out.uvMin, p);
        out.uvMax = glm::max(out.uvMax, p);
    }

    // Curves: flagged edges next to at least one kept face (a removed region's outer
    // boundary disappears with it; the trimming curve it was cut along stays).
    std::vector<FlaggedEdge> boundary, trimming;
    for (auto e : m.edges()) {
        const std::uint8_t flags = mesh.edgeFlags(e);
        if (!(flags & (EdgeOnBoundary | EdgeOnTrimming))) continue;
        const auto h0 = m.halfedge_handle(e, 0), h1 = m.halfedge_handle(e, 1);
        if (!faceKept(m.face_handle(h0)) && !faceKept(m.face_handle(h1))) continue;
        const FlaggedEdge edge{std::uint32_t(m.from_vertex_handle(h0).idx()),
                               std::uint32_t(m.to_vertex_handle(h0).idx())};
        ((flags & EdgeOnTrimming) ? trimming : boundary).push_back(edge);
    }
    chainEdges(mesh, boundary, out.boundary);
    chainEdges(mesh, trimming, out.trimming);
    return out;
}

void updateSceneBounds(RenderScene& scene) {
    scene.boxMin = glm::dvec3(1.0);
    scene.boxMax = glm::dvec3(-1.0);
    for (const RenderSurface& surface : scene.surfaces) {
        if (!(surface.boxMin.x <= surface.boxMax.x)) continue;
        if (scene.empty()) {
            scene.boxMin = surface.boxMin;
            scene.boxMax = surface.boxMax;
        } else {
            scene.boxMin = glm::min(scene.boxMin, surface.boxMin);
            scene.boxMax = glm::max(scene.boxMax, surface.boxMax);
        }
    }
}

RenderScene buildRenderScene(const Evaluation& evaluation) {
    RenderScene scene;
    scene.surfaces.reserve(evaluation.surfaces.size());
    for (const EvaluatedSurface& surface : evaluation.surfaces) {
        scene.surfaces.push_back(buildRenderSurface(surface));
    }
    updateSceneBounds(scene);
    return scene;
}

std::optional<LineHit> nearestLine(const Camera& camera, const glm::dvec2& pixel,
                                   const RenderScene& scene, double radiusPx,
                                   const std::vector<int>& skipSurfaces) {
    std::optional<LineHit> best;
    for (std::size_t s = 0; s < scene.surfaces.size(); ++s) {
        if (std::find(skipSurfaces.begin(), skipSurfaces.end(), int(s)) != skipSurfaces.end()) continue;
        const RenderSurface& surface = scene.surfaces[s];
        for (const LineKind kind : {LineKind::Boundary, LineKind::Trimming}) {
            const LineSet& lines = kind == LineKind::Boundary ? surface.boundary : surface.trimming;
            for (std::size_t k = 0; k < lines.polylineCount(); ++k) {
                for (std::uint32_t i = lines.starts[k]; i + 1 < lines.starts[k + 1]; ++i) {
                    const float* pa = &lines.positions[3 * std::size_t(i)];
                    const glm::dvec3 a(pa[0], pa[1], pa[2]), b(pa[3], pa[4], pa[5]);
                    const ScreenPoint sa = camera.project(a), sb = camera.project(b);
                    if (!sa.inFront || !sb.inFront) continue;
                    const glm::dvec2 d = sb.pixel - sa.pixel;
                    const double length2 = glm::dot(d, d);
                    const double t =
                        length2 > 0.0
                            ? std::clamp(glm::dot(pixel - sa.pixel, d) / length2, 0.0, 1.0)
                            : 0.0;
                    const double distance = glm::length(sa.pixel + d * t - pixel);
                    if (distance > radiusPx || (best && distance >= best->distancePx)) continue;
                    // The screen parameter t is not the world one under perspective; the
                    // world point is where the cursor's ray passes the segment closest.
                    LineHit hit;
                    hit.surface = int(s);
                    hit.kind = kind;
                    hit.polyline = int(k);
                    hit.segment = int(i - lines.starts[k]);
                    hit.distancePx = distance;
                    const Ray ray = camera.rayThrough(pixel);
                    const glm::dvec3 ab = b - a;
                    const glm::dvec3 w = a - ray.origin;
                    const double A = glm::dot(ab, ab), B = glm::dot(ab, ray.direction);
                    const double D = glm::dot(ab, w), E = glm::dot(ray.direction, w);
                    const double denominator = A - B * B;
                    double s01 = denominator > 1e-12 * A ? (B * E - D) / denominator : t;
                    s01 = std::clamp(s01, 0.0, 1.0);
                    hit.world = a + ab * s01;
                    best = hit;
                }
            }
        }
    }
    return best;
}

}  // namespace shellforge
