#include <gtest/gtest.h>

#include <cmath>

#include "geometry/surface.h"
#include "mesh/metric_edge_deviation.h"
#include "mesh/structured_mesh.h"

using namespace shellforge;

namespace {

SizeField uniformSize(double h) {
    SizeFieldSpec spec;
    spec.defaultSize = h;
    return SizeField(spec, {});
}

}  // namespace

// A 4 x 4 grid on the unit square: every face has two axis edges (0.25) and one diagonal
// (0.25 sqrt 2), so its worst |log2 l| is known exactly for a uniform size.
TEST(MetricEdgeDeviation, EveryFaceOfAGridGetsItsWorstEdge) {
    const double tol = 1e-9;
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), tol);
    const ShellMesh m = meshStructured(*plane, SideParameters::uniform(4, 4), tol);
    const auto atSize = [&](double h) { return metricEdgeLengthDeviation(m, *plane, uniformSize(h)); };

    const auto wanted = atSize(0.25);  // axis edges exact, diagonals sqrt 2 long
    ASSERT_EQ(wanted.size(), m.mesh().n_faces());
    for (float d : wanted) EXPECT_NEAR(d, 0.5, 1e-6);
    const auto coarse = atSize(0.5);  // axis edges half as long as wanted: log2 0.5
    for (float d : coarse) EXPECT_NEAR(d, 1.0, 1e-6);
    const auto fine = atSize(0.25 * std::sqrt(2.0) / 2.0);  // diagonals twice as long
    for (float d : fine) EXPECT_NEAR(d, 1.0, 1e-6);
}
