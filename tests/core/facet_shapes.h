#pragma once
// Closed triangle meshes made in code for the faceted Boolean tests and benchmark: boxes (12
// triangles), icospheres, UV spheres, tori, cylinders (polygonal prisms with fan caps), all
// counter-clockwise seen from outside, and rigid motions of them.
#include <cmath>
#include <map>
#include <utility>

#include "mesh/facet_mesh.h"

namespace shellforge::testing {

inline FacetMesh box(const Vec3& lo, const Vec3& hi) {
    FacetMesh m;
    for (int i = 0; i < 8; ++i)
        m.points.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                              i & 4 ? hi.z() : lo.z());
    // Faces as quads (outward), two triangles each.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        m.triangles.push_back({q[0], q[1], q[2]});
        m.triangles.push_back({q[0], q[2], q[3]});
    }
    return m;
}

inline FacetMesh icosphere(const Vec3& centre, double radius, int subdivisions) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& q : p) q.normalize();
    std::vector<std::array<int, 3>> f = {
        {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<int, int>, int> mid;
        auto middle = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back((p[std::size_t(a)] + p[std::size_t(b)]).normalized());
            return mid[key] = int(p.size()) - 1;
        };
        std::vector<std::array<int, 3>> g;
        for (const auto& tri : f) {
            const int a = middle(tri[0], tri[1]), b = middle(tri[1], tri[2]),
                      c = middle(tri[2], tri[0]);
            g.push_back({tri[0], a, c});
            g.push_back({tri[1], b, a});
            g.push_back({tri[2], c, b});
            g.push_back({a, b, c});
        }
        f.swap(g);
    }
    FacetMesh m;
    for (const auto& q : p) m.points.push_back(centre + radius * q);
    m.triangles = std::move(f);
    return m;
}

// segments around, rings from pole to pole (rings >= 2): 2 * segments * (rings - 1) triangles.
inline FacetMesh uvSphere(const Vec3& centre, double radius, int segments, int rings) {
    FacetMesh m;
    m.points.push_back(centre + Vec3(0, 0, radius));
    for (int r = 1; r < rings; ++r) {
        const double theta = M_PI * r / rings;
        for (int s = 0; s < segments; ++s) {
            const double phi = 2.0 * M_PI * s / segments;
            m.points.push_back(centre + radius * Vec3(std::sin(theta) * std::cos(phi),
                                                      std::sin(theta) * std::sin(phi),
                                                      std::cos(theta)));
        }
    }
    m.points.push_back(centre - Vec3(0, 0, radius));
    const int south = int(m.points.size()) - 1;
    auto at = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
    for (int s = 0; s < segments; ++s) m.triangles.push_back({0, at(1, s), at(1, s + 1)});
    for (int r = 1; r + 1 < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            m.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
            m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
        }
    for (int s = 0; s < segments; ++s)
        m.triangles.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
    return m;
}

inline FacetMesh torus(const Vec3& centre, double major, double minor, int nu, int nv) {
    FacetMesh m;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2.0 * M_PI * i / nu, v = 2.0 * M_PI * j / nv;
            m.points.push_back(centre + Vec3((major + minor * std::cos(v)) * std::cos(u),
                                             (major + minor * std::cos(v)) * std::sin(u),
                                             minor * std::sin(v)));
        }
    auto at = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

// A regular `segments`-gon prism of circumradius `radius` along z from base.z() to
// base.z() + height, caps as fans around their centres. Volume: segments/2 r^2 sin(2 pi /
// segments) height.
inline FacetMesh cylinder(const Vec3& base, double radius, double height, int segments,
                          double phase = 0.0) {
    FacetMesh m;
    for (int k = 0; k < 2; ++k)
        for (int s = 0; s < segments; ++s) {
            const double phi = phase + 2.0 * M_PI * s / segments;
            m.points.push_back(base +
                               Vec3(radius * std::cos(phi), radius * std::sin(phi), k * height));
        }
    const int bottom = int(m.points.size());
    m.points.push_back(base);
    m.points.push_back(base + Vec3(0, 0, height));
    const int top = bottom + 1;
    for (int s = 0; s < segments; ++s) {
        const int s1 = (s + 1) % segments;
        m.triangles.push_back({s, s1, segments + s1});
        m.triangles.push_back({s, segments + s1, segments + s});
        m.triangles.push_back({bottom, s1, s});
        m.triangles.push_back({top, segments + s, segments + s1});
    }
    return m;
}

inline FacetMesh transformed(FacetMesh m, const Eigen::Matrix3d& rotation, const Vec3& about,
                             const Vec3& shift) {
    for (Vec3& p : m.points) p = rotation * (p - about) + about + shift;
    return m;
}

}  // namespace shellforge::testing
