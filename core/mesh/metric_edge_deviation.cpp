#include "mesh/metric_edge_deviation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/internal/frontal_surface_geometry.h"

namespace shellforge {

std::vector<float> metricEdgeLengthDeviation(const ShellMesh& shell, const Surface& surface, const SizeField& size) {
    const TriMesh& mesh = shell.mesh();
    const bool curvature = size.spec().chord.has_value();
    std::vector<Metric3> metrics(mesh.n_vertices());
    std::vector<bool> known(mesh.n_vertices(), false);
    const auto metricOf = [&](TriMesh::VertexHandle v) -> const Metric3& {
        const std::size_t i = std::size_t(v.idx());
        if (!known[i]) {
            const Vec2 uv = shell.uv(v);
            const double k = curvature && uv.allFinite() ? frontal_surface::maxCurvature(surface, uv) : 0.0;
            metrics[i] = size.metric(shell.position(v), k);
            known[i] = true;
        }
        return metrics[i];
    };
    // Per edge once, then the worst of each face's three.
    std::vector<float> edgeDeviation(mesh.n_edges(), 0.0f);
    for (auto e : mesh.edges()) {
        if (mesh.status(e).deleted()) continue;
        const auto h = mesh.halfedge_handle(e, 0);
        const auto a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
        const double l = frontal_surface::metricEdgeLength3(metricOf(a), metricOf(b), shell.position(b) - shell.position(a));
        edgeDeviation[std::size_t(e.idx())] =
            l > 0.0 ? float(std::abs(std::log2(l))) : std::numeric_limits<float>::infinity();
    }
    std::vector<float> faceDeviation(mesh.n_faces(), 0.0f);
    for (auto f : mesh.faces()) {
        if (mesh.status(f).deleted()) continue;
        float worst = 0.0f;
        for (auto fe : mesh.fe_range(f)) worst = std::max(worst, edgeDeviation[std::size_t(fe.idx())]);
        faceDeviation[std::size_t(f.idx())] = worst;
    }
    return faceDeviation;
}

}  // namespace shellforge
