#include "mesh/mesh_centre.h"

#include <limits>
#include <vector>

namespace shellforge {

namespace {

// Live faces of regions not removed: what is drawn and exported.
bool keptFace(const ShellMesh& shell, TriMesh::FaceHandle f) {
    if (shell.mesh().status(f).deleted()) return false;
    const int r = shell.faceRegion(f);
    return !(r >= 0 && r < int(shell.regions().size()) && shell.regions()[std::size_t(r)].removed);
}

}  // namespace

std::optional<Vec3> areaCentroid(const ShellMesh& shell) {
    const TriMesh& mesh = shell.mesh();
    Vec3 weighted = Vec3::Zero(), plain = Vec3::Zero();
    double area = 0.0;
    std::size_t faces = 0;
    for (auto f : mesh.faces()) {
        if (!keptFace(shell, f)) continue;
        Vec3 centroid = Vec3::Zero();
        for (auto v : mesh.fv_range(f)) centroid += shell.position(v) / 3.0;
        const double a = shell.faceArea(f);
        weighted += a * centroid;
        plain += centroid;
        area += a;
        ++faces;
    }
    if (faces == 0) return std::nullopt;
    return area > 0.0 ? Vec3(weighted / area) : Vec3(plain / double(faces));
}

std::optional<Vec3> vertexNearestAreaCentroid(const ShellMesh& shell) {
    const auto centroid = areaCentroid(shell);
    if (!centroid) return std::nullopt;
    const TriMesh& mesh = shell.mesh();
    std::vector<char> used(mesh.n_vertices(), 0);
    for (auto f : mesh.faces())
        if (keptFace(shell, f))
            for (auto v : mesh.fv_range(f)) used[std::size_t(v.idx())] = 1;
    std::optional<Vec3> best;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (auto v : mesh.vertices()) {
        if (!used[std::size_t(v.idx())]) continue;
        const Vec3 p = shell.position(v);
        const double d = (p - *centroid).squaredNorm();
        if (d < bestDistance || !best) {
            bestDistance = d;
            best = p;
        }
    }
    return best;
}

}  // namespace shellforge
