// The analysis section resolved on an evaluation: the nodes each support holds, each load's
// pressures, forces and resultant against closed-form figures, and the refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "model/analysis.h"
#include "model/fe_assembly.h"
#include "model/model.h"

using namespace shellforge;

namespace {

// An open cylinder R = 1, 4 long about z from z = 0 (48 x 16), t = 10 mm, with `analysis`.
Model cylinder(const std::string& analysis, const std::string& angles = "") {
    return parseModel(R"({"shellforge": 1,
      "surfaces": {"shell": {"type": "cylinder", "center": [0, 0, 0], "axis": [0, 0, 1], "radius": 1,
                             "height": 4, )" + angles + R"("segments": [48, 16]}},
      "materials": {"S355": {"E": 2.1e11, "nu": 0.3, "rho": 7850}},
      "operations": [{"op": "set_attributes", "surface": "shell", "near": [1, 0, 2],
                      "attributes": {"material": "S355", "thickness": 0.01}}],
      "analysis": )" + analysis + "}", "m.json");
}

FeModel resolved(const Model& model, ElementShape shape = ElementShape::Tri3) {
    const Evaluation ev = evaluateModel(model);
    FeMeshMap map;
    FeModel fe = assembleFeMesh(model, ev, {}, shape, "m.json", &map);
    resolveAnalysis(model, ev, map, fe, "m.json");
    return fe;
}

std::string refusal(const Model& model) {
    try {
        resolved(model);
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(resolved)";
}

}  // namespace

TEST(Analysis, SupportsHoldTheirCurveOrPlane) {
    const FeModel fe = resolved(cylinder(R"({"supports": [
        {"support": "fixed", "surface": "shell", "near": [1, 0, 0]},
        {"support": "pinned", "surface": "shell", "near": [0, 1, 4.2]},
        {"support": "symmetry", "plane": {"point": [0, 0, 0], "normal": [0, 1, 0]}},
        {"support": [3], "plane": {"point": [0, 0, 2], "normal": [0, 0, 1]}}]})"));
    ASSERT_EQ(fe.supports.size(), 4u);
    EXPECT_EQ(fe.supports[0].nodes.size(), 48u);  // the bottom circle, whole
    for (int n : fe.supports[0].nodes) EXPECT_NEAR(fe.nodes[std::size_t(n)].z(), 0.0, 1e-12);
    EXPECT_EQ(fe.supports[1].nodes.size(), 48u);  // the top circle
    for (int n : fe.supports[1].nodes) EXPECT_NEAR(fe.nodes[std::size_t(n)].z(), 4.0, 1e-12);
    EXPECT_EQ(fe.supports[2].nodes.size(), 34u);  // two lines of 17 nodes at y = 0
    EXPECT_EQ(fe.supports[2].dofs, (std::array<bool, 6>{false, true, false, true, false, true}));
    EXPECT_EQ(fe.supports[3].nodes.size(), 48u);  // the ring at z = 2
    EXPECT_EQ(fe.supports[3].dofs, (std::array<bool, 6>{false, false, true, false, false, false}));
    // Second order: the circle's mid-side nodes are held too.
    const FeModel quadratic = resolved(cylinder(R"({"supports": [{"support": "fixed", "surface": "shell", "near": [1, 0, 0]}]})"),
                                       ElementShape::Quad8);
    EXPECT_EQ(quadratic.supports[0].nodes.size(), 96u);
}

TEST(Analysis, PressureActsAlongTheSurfaceNormal) {
    // A half cylinder (x >= 0 side of its angles 0..180 deg: y >= 0): p times the projected area
    // 2 R L along +y, the side S_u x S_v (outwards) points to.
    const FeModel fe = resolved(cylinder(R"({"loads": [{"load": "pressure", "surface": "shell", "value": 1e5}]})",
                                         R"("angles_deg": [0, 180], )"));
    ASSERT_EQ(fe.cases.size(), 1u);
    const FeLoad& load = fe.cases[0].loads[0];
    EXPECT_EQ(load.pressures.size(), fe.elements.size());
    EXPECT_NEAR(load.total.y(), 1e5 * 2 * 4, 1e-6);
    EXPECT_NEAR(load.total.x(), 0.0, 1e-6);
    EXPECT_NEAR(load.total.z(), 0.0, 1e-6);
}

TEST(Analysis, HydrostaticBuoyancyOfAClosedBoxIsItsDisplacedWeight) {
    // A closed box 2 x 2 x 2 (six planes, normals every which way) floating at z0 = 1.3 with
    // its rows of faces cut by the waterline: rho g times the submerged volume upwards, exactly,
    // whatever way each plane's normal points.
    const Model model = parseModel(R"({"shellforge": 1,
      "surfaces": {
        "bottom": {"type": "plane", "origin": [0, 0, 0], "u": [2, 0, 0], "v": [0, 2, 0], "segments": [3, 3]},
        "top": {"type": "plane", "origin": [0, 0, 2], "u": [0, 2, 0], "v": [2, 0, 0], "segments": [3, 3]},
        "front": {"type": "plane", "origin": [0, 0, 0], "u": [2, 0, 0], "v": [0, 0, 2], "segments": [3, 3]},
        "back": {"type": "plane", "origin": [0, 2, 0], "u": [2, 0, 0], "v": [0, 0, 2], "segments": [3, 3]},
        "left": {"type": "plane", "origin": [0, 0, 0], "u": [0, 2, 0], "v": [0, 0, 2], "segments": [3, 3]},
        "right": {"type": "plane", "origin": [2, 0, 0], "u": [0, 0, 2], "v": [0, 2, 0], "segments": [3, 3]}},
      "analysis": {"loads": [{"load": "hydrostatic", "water_level": 1.3}]}})", "box.json");
    const FeModel fe = resolved(model);
    const FeLoad& load = fe.cases[0].loads[0];
    const double weight = 1025 * 9.81 * 2 * 2 * 1.3;
    EXPECT_NEAR(load.total.z(), weight, 1e-9 * weight);
    EXPECT_NEAR(load.total.x(), 0.0, 1e-9 * weight);
    EXPECT_NEAR(load.total.y(), 0.0, 1e-9 * weight);
    for (const FeElementPressure& p : load.pressures) EXPECT_LE(std::abs(p.value), 1025 * 9.81 * 1.3 + 1e-9);
}

TEST(Analysis, WettedAttributeNamesTheSeaSide) {
    // An open vertical plate x = 0 (normal S_u x S_v = -x), the sea on its normal side: the load
    // pushes along +x, rho g h^2 / 2 per unit width, exactly, though the waterline cuts a row.
    const Model model = parseModel(R"({"shellforge": 1,
      "surfaces": {"wall": {"type": "plane", "origin": [0, 0, 0], "u": [0, 0, 3], "v": [0, 1, 0], "segments": [4, 2]}},
      "operations": [{"op": "set_attributes", "surface": "wall", "near": [0, 0.5, 1], "attributes": {"wetted": "normal"}}],
      "analysis": {"loads": [{"load": "hydrostatic", "water_level": 2}]}})", "wall.json");
    const FeModel fe = resolved(model);
    const Vec3 total = fe.cases[0].loads[0].total;
    EXPECT_NEAR(total.x(), 1025 * 9.81 * 2 * 2 / 2.0, 1e-9);
    Model opposite = model;
    std::get<SetAttributesSpec>(opposite.operations[0]).attributes.wetted = WettedSide::Opposite;
    EXPECT_NEAR(resolved(opposite).cases[0].loads[0].total.x(), -total.x(), 1e-9);
}

TEST(Analysis, GravityAndForce) {
    const FeModel fe = resolved(cylinder(R"({"loads": [{"load": "gravity", "acceleration": [0, 0, -9.81]},
                                                     {"load": "force", "point": [1.01, 0, 3.99], "value": [1, 2, 3]}]})"));
    const auto& loads = fe.cases[0].loads;
    // rho t A of the 48-gon prism (its flat facets), downwards.
    const double facetArea = 48 * 4 * 2 * std::sin(M_PI / 48);
    EXPECT_NEAR(loads[0].total.z(), -7850 * 0.01 * facetArea * 9.81, 1e-6);
    ASSERT_EQ(loads[1].forces.size(), 1u);
    EXPECT_LT((fe.nodes[std::size_t(loads[1].forces[0].node)] - Vec3(1, 0, 4)).norm(), 1e-12);
    EXPECT_EQ(loads[1].total, Vec3(1, 2, 3));
}

TEST(Analysis, WhatCannotBeResolvedIsRefusedWithItsPath) {
    EXPECT_EQ(refusal(cylinder(R"({"supports": [{"support": "symmetry", "plane": {"point": [0, 0, 9], "normal": [0, 0, 1]}}]})")),
              "m.json: analysis.supports[0].plane: no node of this export lies on the plane through (0, 0, 9) with normal "
              "(0, 0, 1) (within 6.63e-09)");
    Model noThickness = cylinder(R"({"cases": {"weight": [{"load": "gravity"}]}})");
    std::get<SetAttributesSpec>(noThickness.operations[0]).attributes.thickness.reset();
    EXPECT_EQ(refusal(noThickness),
              "m.json: analysis.cases.weight[0]: gravity needs a material and a thickness on every region; region "
              "\"shell_r0\" has no thickness");
}
