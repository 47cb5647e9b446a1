#pragma once
// Writes a FacetMesh as an ASCII OFF file, for tests and benchmarks that need faceted files on
// disk (models with "type": "mesh" surfaces). Full precision (17 digits), so the file reads
// back to the same points.
#include <fstream>
#include <iomanip>
#include <string>

#include "mesh/facet_mesh.h"

namespace shellforge::testing {

inline void writeOff(const std::string& path, const FacetMesh& m) {
    std::ofstream out(path);
    out << std::setprecision(17) << "OFF\n"
        << m.points.size() << ' ' << m.triangles.size() << " 0\n";
    for (const Vec3& p : m.points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (const auto& t : m.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

}  // namespace shellforge::testing
