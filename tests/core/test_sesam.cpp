// The Sesam FEM writer (io/fe_writers.h: sesamFemText) read back by the strict reader of
// sesam_reader.h: every node, element, set, support and load, and every number within its
// 16-character field.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include "io/fe_writers.h"
#include "io/internal/number_field.h"
#include "sesam_reader.h"

namespace shellforge {
namespace {

using test::readSesamFem;
using test::SesamError;
using test::SesamFile;

// FeModel's node order from Sesam's (SIF figures 5-21..5-27, independent of the writer's
// table): FTRS, FQUS, SCTS as they are; SCQS goes around the perimeter, corners at 1, 3, 5, 7.
std::vector<int> feOrder(int type, const std::vector<int>& sesam) {
    if (type != 28) return sesam;
    return {sesam[0], sesam[2], sesam[4], sesam[6], sesam[1], sesam[3], sesam[5], sesam[7]};
}

int expectedType(ElementShape shape) {
    switch (shape) {
        case ElementShape::Tri3: return 25;
        case ElementShape::Quad4: return 24;
        case ElementShape::Tri6: return 26;
        case ElementShape::Quad8: return 28;
    }
    return 0;
}

FeElement element(ElementShape shape, std::initializer_list<int> nodes, int group) {
    FeElement e;
    e.shape = shape;
    std::copy(nodes.begin(), nodes.end(), e.nodes.begin());
    e.group = group;
    return e;
}

FeLoad pressureLoad(FeLoadKind kind, std::vector<FeElementPressure> pressures) {
    FeLoad load;
    load.kind = kind;
    load.pressures = std::move(pressures);
    return load;
}

FeLoad forceLoad(int node, Vec3 force) {
    FeLoad load;
    load.kind = FeLoadKind::Force;
    load.forces = {FeNodalForce{node, force}};
    return load;
}

FeLoad gravityLoad(Vec3 acceleration) {
    FeLoad load;
    load.kind = FeLoadKind::Gravity;
    load.acceleration = acceleration;
    return load;
}

// Two quads of a deck and three triangles of a sloping bulkhead with an offset, two materials
// and thicknesses, a clamped edge and a symmetry plane sharing a node, two load cases.
FeModel firstOrderModel() {
    FeModel m;
    m.title = "two regions";
    m.nodes = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {1, 2, 0.5}, {2, 2, 0.5}};
    m.elements = {element(ElementShape::Quad4, {0, 1, 4, 3}, 0), element(ElementShape::Quad4, {1, 2, 5, 4}, 0),
                  element(ElementShape::Tri3, {3, 4, 6}, 1), element(ElementShape::Tri3, {4, 5, 7}, 1),
                  element(ElementShape::Tri3, {4, 7, 6}, 1)};
    m.groups = {FeGroup{"deck_r1", 0, 0.012, 0.0}, FeGroup{"bulkhead_r2", 1, 0.008, 0.004}};
    m.materials = {FeMaterial{"steel", 2.1e11, 0.3, 7850.0, 355e6}, FeMaterial{"aluminium", 7e10, 0.33, {}, {}}};
    m.supports = {FeSupport{"SUPPORT1", {0, 3}, {true, true, true, true, true, true}},
                  FeSupport{"SYMMETRY", {0, 1, 2}, {false, true, false, true, false, true}}};
    m.cases = {FeLoadCase{"LOAD1",
                          {pressureLoad(FeLoadKind::Pressure, {{0, 1000.0}, {2, -500.0}}),
                           forceLoad(7, {10, -20, 30}), gravityLoad({0, 0, -9.81})}},
               FeLoadCase{"storm",
                          {pressureLoad(FeLoadKind::Hydrostatic, {{1, 2500.5}, {3, 12.25}}),
                           gravityLoad({0, 0, -9.81}), gravityLoad({1, 0, 0}), forceLoad(5, {0, 0, -1e6})}}};
    return m;
}

Vec3 point(const SesamFile& f, int node) {
    const auto& p = f.nodes.at(std::size_t(node - 1));
    return {p[0], p[1], p[2]};
}

// The right-hand normal of an element's first three corners in its Sesam order (local z,
// SIF 5-48 and 5-54): corners are every node of FTRS/FQUS, nodes 1-3 of SCTS, 1, 3, 5 of SCQS.
Vec3 sesamNormal(const SesamFile& f, const test::SesamElement& e) {
    const std::vector<int>& n = e.nodes;
    const bool scqs = e.type == 28;
    const Vec3 a = point(f, n[0]), b = point(f, n[scqs ? 2 : 1]), c = point(f, n[scqs ? 4 : 2]);
    return (b - a).cross(c - a).normalized();
}

Vec3 feNormal(const FeModel& m, const FeElement& e) {
    const Vec3& a = m.nodes[std::size_t(e.nodes[0])];
    return (m.nodes[std::size_t(e.nodes[1])] - a).cross(m.nodes[std::size_t(e.nodes[2])] - a).normalized();
}

// Half a unit of the last digit that fits in 15 characters of exponent form: 10 significant
// digits, one fewer for a minus sign, one fewer for a three-digit exponent.
double rounding(double v) {
    const int significant = 10 - (v < 0.0) - (std::abs(v) >= 1e100 || (v != 0.0 && std::abs(v) < 1e-99));
    return 0.5 * std::pow(10.0, 1 - significant) * std::abs(v);
}

// `rounded`: the values may have more digits than fit, so they read back within the rounding;
// else exactly.
void expectNodesAndElements(const FeModel& m, const SesamFile& f, bool rounded = false) {
    ASSERT_EQ(f.nodes.size(), m.nodes.size());
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(f.nodes[i][std::size_t(k)], m.nodes[i][k], rounded ? rounding(m.nodes[i][k]) : 0.0)
                << "node " << i + 1 << " coordinate " << k;
    ASSERT_EQ(f.elements.size(), m.elements.size());
    for (std::size_t i = 0; i < m.elements.size(); ++i) {
        const FeElement& e = m.elements[i];
        const test::SesamElement& s = f.elements[i];
        EXPECT_EQ(s.type, expectedType(e.shape)) << "element " << i + 1;
        std::vector<int> expected;
        for (int k = 0; k < nodeCount(e.shape); ++k) expected.push_back(e.nodes[std::size_t(k)] + 1);
        EXPECT_EQ(feOrder(s.type, s.nodes), expected) << "element " << i + 1;
        const Vec3 n = feNormal(m, e);
        if (n.allFinite()) {
            EXPECT_GT(sesamNormal(f, s).dot(n), 0.999) << "element " << i + 1 << " turned over";
        }
    }
}

TEST(SesamFem, FirstOrderModelReadsBackNodesElementsAndProperties) {
    const FeModel m = firstOrderModel();
    const SesamFile f = readSesamFem(sesamFemText(m));
    EXPECT_EQ(f.ident, (std::array<int, 3>{1, 1, 3}));
    ASSERT_EQ(f.dateLines.size(), 3u);
    EXPECT_EQ(f.dateLines[1], "PROGRAM:  ShellForge");
    EXPECT_EQ(f.dateLines[2], "TITLE:    two regions");
    expectNodesAndElements(m, f);

    ASSERT_EQ(f.materials.size(), 2u);
    const test::SesamMaterial& steel = f.materials.at(1);
    EXPECT_EQ(steel.name, "steel");
    EXPECT_EQ(steel.young, 2.1e11);
    EXPECT_EQ(steel.poisson, 0.3);
    EXPECT_EQ(steel.density, 7850.0);
    EXPECT_EQ(steel.yield, 355e6);
    const test::SesamMaterial& aluminium = f.materials.at(2);
    EXPECT_EQ(aluminium.name, "aluminium");
    EXPECT_EQ(aluminium.density, 0.0);  // unset: 0
    EXPECT_FALSE(aluminium.yield);

    for (std::size_t i = 0; i < m.elements.size(); ++i) {
        const FeGroup& g = m.groups[std::size_t(m.elements[i].group)];
        const test::SesamElement& s = f.elements[i];
        EXPECT_EQ(s.material, *g.material + 1) << "element " << i + 1;
        EXPECT_EQ(f.thicknesses.at(s.geometry), *g.thickness) << "element " << i + 1;
        if (g.offset == 0.0) {
            EXPECT_EQ(s.eccentricity, 0) << "element " << i + 1;
            continue;
        }
        // From the global node (reference surface) to the element node (mid-surface): -offset n.
        const Vec3 expected = -g.offset * feNormal(m, m.elements[i]);
        const auto& v = f.eccentricities.at(s.eccentricity);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(v[std::size_t(k)], expected[k], rounding(expected[k]) + 1e-18) << "element " << i + 1;
    }
    EXPECT_EQ(f.thicknesses.size(), 2u);
}

TEST(SesamFem, SetsAndSupportsReadBack) {
    const FeModel m = firstOrderModel();
    const SesamFile f = readSesamFem(sesamFemText(m));
    ASSERT_EQ(f.sets.size(), 4u);
    EXPECT_EQ(f.sets.at(1).name, "deck_r1");
    EXPECT_EQ(f.sets.at(1).type, 2);
    EXPECT_EQ(f.sets.at(1).members, (std::vector<int>{1, 2}));
    EXPECT_EQ(f.sets.at(2).name, "bulkhead_r2");
    EXPECT_EQ(f.sets.at(2).members, (std::vector<int>{3, 4, 5}));
    EXPECT_EQ(f.sets.at(3).name, "SUPPORT1");
    EXPECT_EQ(f.sets.at(3).type, 1);
    EXPECT_EQ(f.sets.at(3).members, (std::vector<int>{1, 4}));
    EXPECT_EQ(f.sets.at(4).name, "SYMMETRY");
    EXPECT_EQ(f.sets.at(4).members, (std::vector<int>{1, 2, 3}));

    // Node 1 is in both supports: the union of their dofs.
    const std::map<int, std::array<int, 6>> expected = {
        {1, {1, 1, 1, 1, 1, 1}}, {2, {0, 1, 0, 1, 0, 1}}, {3, {0, 1, 0, 1, 0, 1}}, {4, {1, 1, 1, 1, 1, 1}}};
    EXPECT_EQ(f.fixations, expected);
}

TEST(SesamFem, LoadCasesReadBackWithPressuresAlongTheElementNormal) {
    const FeModel m = firstOrderModel();
    const SesamFile f = readSesamFem(sesamFemText(m));
    ASSERT_EQ(f.loadCases.size(), 2u);
    const test::SesamLoadCase& one = f.loadCases.at(1);
    EXPECT_EQ(one.name, "LOAD1");
    ASSERT_TRUE(one.gravity);
    EXPECT_EQ(*one.gravity, (std::array<double, 3>{0, 0, -9.81}));
    ASSERT_EQ(one.surfaceLoads.size(), 2u);
    // FeModel's pressure acts along the element normal, BEUSLO's positive value along local z,
    // which the node order keeps: the same number at every node of the element.
    EXPECT_EQ(one.surfaceLoads[0].element, 1);
    EXPECT_EQ(one.surfaceLoads[0].values, std::vector<double>(4, 1000.0));
    EXPECT_EQ(one.surfaceLoads[0].side, 2);
    EXPECT_EQ(one.surfaceLoads[1].element, 3);
    EXPECT_EQ(one.surfaceLoads[1].values, std::vector<double>(3, -500.0));
    ASSERT_EQ(one.nodalLoads.size(), 1u);
    EXPECT_EQ(one.nodalLoads[0].node, 8);
    EXPECT_EQ(one.nodalLoads[0].values, (std::array<double, 6>{10, -20, 30, 0, 0, 0}));

    const test::SesamLoadCase& storm = f.loadCases.at(2);
    EXPECT_EQ(storm.name, "storm");
    ASSERT_TRUE(storm.gravity);  // two gravity loads, one constant of gravity: their sum
    EXPECT_EQ(*storm.gravity, (std::array<double, 3>{1, 0, -9.81}));
    ASSERT_EQ(storm.surfaceLoads.size(), 2u);
    EXPECT_EQ(storm.surfaceLoads[0].element, 2);
    EXPECT_EQ(storm.surfaceLoads[0].values, std::vector<double>(4, 2500.5));
    EXPECT_EQ(storm.surfaceLoads[1].element, 4);
    EXPECT_EQ(storm.surfaceLoads[1].values, std::vector<double>(3, 12.25));
    ASSERT_EQ(storm.nodalLoads.size(), 1u);
    EXPECT_EQ(storm.nodalLoads[0].node, 6);
    EXPECT_EQ(storm.nodalLoads[0].values[2], -1e6);
}

TEST(SesamFem, RecordsComeInTheirOrder) {
    const SesamFile f = readSesamFem(sesamFemText(firstOrderModel()));
    const auto& order = f.recordOrder;
    ASSERT_GE(order.size(), 3u);
    EXPECT_EQ(order.front(), "IDENT");
    EXPECT_EQ(order[1], "DATE");
    EXPECT_EQ(order.back(), "IEND");
    const auto first = [&](const std::string& name) { return std::find(order.begin(), order.end(), name) - order.begin(); };
    const auto last = [&](const std::string& name) {
        return order.rend() - std::find(order.rbegin(), order.rend(), name) - 1;
    };
    EXPECT_LT(last("GCOORD"), first("GELMNT1"));
    EXPECT_LT(last("GELMNT1"), first("GELREF1"));
    EXPECT_LT(last("GELTH"), first("GELREF1"));
    EXPECT_LT(last("MISOSEL"), first("GELREF1"));
    EXPECT_EQ(std::count(order.begin(), order.end(), "GNODE"), 8);
    EXPECT_EQ(std::count(order.begin(), order.end(), "BNBCD"), 4);
    EXPECT_EQ(std::count(order.begin(), order.end(), "BGRAV"), 2);
}

TEST(SesamFem, SecondOrderShellsTakeSesamNodeOrder) {
    FeModel m;
    // A quad8 on [0,2]^2 and a tri6 beside it sharing the edge x = 2.
    m.nodes = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 0, 0}, {2, 1, 0}, {1, 2, 0}, {0, 1, 0},
               {4, 0, 0}, {3, 0, 0}, {3, 1, 0}};
    m.elements = {element(ElementShape::Quad8, {0, 1, 2, 3, 4, 5, 6, 7}, 0),
                  element(ElementShape::Tri6, {1, 8, 2, 9, 10, 5}, 0)};
    m.groups = {FeGroup{"plate_r1", 0, 0.01, 0.0}};
    m.materials = {FeMaterial{"steel", 2.1e11, 0.3, 7850.0, {}}};
    m.cases = {FeLoadCase{"LOAD1", {pressureLoad(FeLoadKind::Pressure, {{0, 1.5}, {1, -2.5}})}}};
    const SesamFile f = readSesamFem(sesamFemText(m));
    expectNodesAndElements(m, f);

    // SCQS (fig. 5-27): corner, mid-side, corner, ... around the perimeter.
    EXPECT_EQ(f.elements[0].type, 28);
    EXPECT_EQ(f.elements[0].nodes, (std::vector<int>{1, 5, 2, 6, 3, 7, 4, 8}));
    for (std::size_t k = 1; k < 8; k += 2) {
        const Vec3 mid = 0.5 * (point(f, f.elements[0].nodes[k - 1]) + point(f, f.elements[0].nodes[(k + 1) % 8]));
        EXPECT_EQ(point(f, f.elements[0].nodes[k]), mid) << "SCQS node " << k + 1;
    }
    // SCTS (fig. 5-25, line loads 1-4-2, 2-5-3, 1-6-3): corners, then mid-sides.
    EXPECT_EQ(f.elements[1].type, 26);
    EXPECT_EQ(f.elements[1].nodes, (std::vector<int>{2, 9, 3, 10, 11, 6}));
    for (std::size_t k = 0; k < 3; ++k) {
        const Vec3 mid = 0.5 * (point(f, f.elements[1].nodes[k]) + point(f, f.elements[1].nodes[(k + 1) % 3]));
        EXPECT_EQ(point(f, f.elements[1].nodes[3 + k]), mid) << "SCTS node " << k + 4;
    }
    const test::SesamLoadCase& lc = f.loadCases.at(1);
    ASSERT_EQ(lc.surfaceLoads.size(), 2u);
    EXPECT_EQ(lc.surfaceLoads[0].values, std::vector<double>(8, 1.5));
    EXPECT_EQ(lc.surfaceLoads[1].values, std::vector<double>(6, -2.5));
    EXPECT_FALSE(lc.gravity);
}

TEST(SesamFem, ElementWoundClockwiseKeepsItsDownwardNormal) {
    FeModel m;
    m.nodes = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.elements = {element(ElementShape::Quad4, {0, 3, 2, 1}, 0)};  // normal -z
    m.groups = {FeGroup{"plate_r1", 0, 0.01, 0.002}};
    m.materials = {FeMaterial{"steel", 2.1e11, 0.3, {}, {}}};
    const SesamFile f = readSesamFem(sesamFemText(m));
    expectNodesAndElements(m, f);
    EXPECT_LT(sesamNormal(f, f.elements[0]).z(), -0.999);
    // The mid-surface is 0.002 behind the reference surface, i.e. at +z for a -z normal.
    EXPECT_EQ(f.eccentricities.at(f.elements[0].eccentricity), (std::array<double, 3>{0, 0, 0.002}));
}

TEST(SesamFem, MeshOnlyModelHasNoPropertiesSupportsOrLoads) {
    FeModel m;
    m.nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.elements = {element(ElementShape::Tri3, {0, 1, 2}, 0)};
    m.groups = {FeGroup{"hull_r1", {}, {}, 0.0}};
    const SesamFile f = readSesamFem(sesamFemText(m));
    expectNodesAndElements(m, f);
    EXPECT_EQ(f.elements[0].material, 0);
    EXPECT_EQ(f.elements[0].geometry, 0);
    EXPECT_TRUE(f.materials.empty());
    EXPECT_TRUE(f.thicknesses.empty());
    EXPECT_TRUE(f.fixations.empty());
    EXPECT_TRUE(f.loadCases.empty());
    ASSERT_EQ(f.sets.size(), 1u);
    EXPECT_EQ(f.sets.at(1).members, (std::vector<int>{1}));
}

TEST(SesamFem, LargeSetContinuesInFurtherMemberRecords) {
    FeModel m;
    constexpr int kElements = 2100;  // three GSETMEMB records of at most 1019 members
    for (int i = 0; i < kElements + 2; ++i) m.nodes.push_back({0.5 * i, double(i % 2), 0});
    for (int i = 0; i < kElements; ++i)
        m.elements.push_back(i % 2 == 0 ? element(ElementShape::Tri3, {i, i + 1, i + 2}, 0)
                                        : element(ElementShape::Tri3, {i, i + 2, i + 1}, 0));
    m.groups = {FeGroup{"strip_r1", {}, {}, 0.0}};
    const SesamFile f = readSesamFem(sesamFemText(m));
    const test::SesamSet& s = f.sets.at(1);
    EXPECT_EQ(s.records, 3);
    ASSERT_EQ(s.members.size(), std::size_t(kElements));
    for (int i = 0; i < kElements; ++i) ASSERT_EQ(s.members[std::size_t(i)], i + 1);
}

TEST(SesamFem, NamesFitTheirTextRecords) {
    FeModel m = firstOrderModel();
    m.groups[0].name = std::string(80, 'a');
    m.groups[1].name = "  bulk\thead";
    m.supports[0].name = "";
    m.cases[1].name = std::string(70, 'c');
    const SesamFile f = readSesamFem(sesamFemText(m));
    EXPECT_EQ(f.sets.at(1).name, std::string(64, 'a'));
    EXPECT_EQ(f.sets.at(2).name, "bulk_head");
    EXPECT_EQ(f.sets.at(3).name, "SET3");
    EXPECT_EQ(f.loadCases.at(2).name, std::string(64, 'c'));
}

// --- numbers in their fields --------------------------------------------------------------

TEST(SesamFem, ExponentFormKeepsADecimalPointAndRoundsToTheField) {
    using number_field::exponentWithin;
    EXPECT_EQ(exponentWithin(1.0, 15), "1.000000000E+00");
    EXPECT_EQ(exponentWithin(0.0, 15), "0.000000000E+00");
    EXPECT_EQ(exponentWithin(-0.0, 15), "0.000000000E+00");
    EXPECT_EQ(exponentWithin(123456.0, 15), "1.234560000E+05");
    EXPECT_EQ(exponentWithin(1e-300, 15), "1.00000000E-300");
    EXPECT_EQ(exponentWithin(-1e15, 15), "-1.00000000E+15");
    EXPECT_EQ(exponentWithin(12345678.123456789, 15), "1.234567812E+07");
    EXPECT_EQ(exponentWithin(-1.2246467991473532e-16, 15), "-1.22464680E-16");
    EXPECT_EQ(exponentWithin(DBL_MAX, 15), "1.79769313E+308");
    EXPECT_EQ(exponentWithin(-DBL_MIN, 15), "-2.2250739E-308");
    EXPECT_EQ(exponentWithin(9.9999999999e99, 15), "1.00000000E+100");  // rounding adds a digit
}

TEST(SesamFem, EveryNumberFitsItsFieldAndReadsBackWithinTheRounding) {
    std::mt19937_64 random(13);
    std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
    std::uniform_int_distribution<int> exponent(-320, 308);
    char buffer[32];
    for (int i = 0; i < 20000; ++i) {
        const double v = mantissa(random) * std::pow(10.0, exponent(random));
        if (!std::isfinite(v)) continue;
        const std::size_t n = number_field::formatExponentWithin(v, 15, buffer);
        ASSERT_EQ(n, 15u) << v;  // the digits fill the field but its leading blank
        const std::string text(buffer, n);
        ASSERT_NE(text.find('.'), std::string::npos) << text;
        EXPECT_NEAR(std::strtod(text.c_str(), nullptr), v, rounding(v)) << text;
        // With room for 17 significant digits the same double comes back.
        const std::size_t wide = number_field::formatExponentWithin(v, 24, buffer);
        ASSERT_EQ(std::strtod(std::string(buffer, wide).c_str(), nullptr), v) << std::string(buffer, wide);
    }
}

TEST(SesamFem, ExtremeCoordinatesAndLoadsFitTheirFields) {
    FeModel m;
    m.nodes = {{1e-300, -1e15, 12345678.123456789},
               {-1.2246467991473532e-16, DBL_MAX, -DBL_MIN},
               {4.9e-324, -123456789012345.678, 0.1}};
    m.elements = {element(ElementShape::Tri3, {0, 1, 2}, 0)};
    m.groups = {FeGroup{"odd_r1", 0, 1.2246467991473532e-16, 0.0}};
    m.materials = {FeMaterial{"steel", 2.0999999999999998e11, 0.29999999999999999, 7850.123456789, {}}};
    m.supports = {FeSupport{"SUPPORT1", {0}, {true, true, true, false, false, false}}};
    m.cases = {FeLoadCase{"LOAD1",
                          {pressureLoad(FeLoadKind::Pressure, {{0, -1.2246467991473532e-16}}),
                           forceLoad(2, {12345678.123456789, -1e15, 1e-300}), gravityLoad({0, 0, -9.80665})}}};
    const std::string text = sesamFemText(m);
    const SesamFile f = readSesamFem(text);  // 72-character lines, whole 16-character fields

    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) EXPECT_LE(line.size(), 72u) << line;
    ASSERT_FALSE(f.fieldTexts.empty());
    for (const std::string& field : f.fieldTexts) {
        EXPECT_EQ(field.size(), 16u);
        EXPECT_EQ(field[0], ' ') << field;
    }
    expectNodesAndElements(m, f, true);
    EXPECT_NEAR(f.thicknesses.at(1), 1.2246467991473532e-16, rounding(1.2246467991473532e-16));
    EXPECT_NEAR(f.materials.at(1).density, 7850.123456789, rounding(7850.123456789));
    const test::SesamLoadCase& lc = f.loadCases.at(1);
    EXPECT_NEAR(lc.surfaceLoads.at(0).values[0], -1.2246467991473532e-16, rounding(-1.2246467991473532e-16));
    EXPECT_NEAR(lc.nodalLoads.at(0).values[0], 12345678.123456789, rounding(12345678.123456789));
    EXPECT_EQ(lc.nodalLoads.at(0).values[1], -1e15);
    EXPECT_EQ(lc.nodalLoads.at(0).values[2], 1e-300);
}

// --- the reader is strict -----------------------------------------------------------------

// The text with line `number` (1-based) replaced.
std::string withLine(const std::string& text, int number, const std::string& line) {
    std::istringstream in(text);
    std::string out;
    int n = 0;
    for (std::string l; std::getline(in, l);) out += (++n == number ? line : l) + "\n";
    return out;
}

// The 1-based number of the first line beginning with `prefix`.
int lineOf(const std::string& text, const std::string& prefix, int skip = 0) {
    std::istringstream in(text);
    int n = 0;
    for (std::string l; std::getline(in, l);)
        if (++n, l.rfind(prefix, 0) == 0 && skip-- == 0) return n;
    return 0;
}

std::string lineText(const std::string& text, int number) {
    std::istringstream in(text);
    std::string l;
    for (int n = 0; n < number; ++n) std::getline(in, l);
    return l;
}

void expectRejectedAt(const std::string& text, int line, const std::string& what) {
    try {
        readSesamFem(text);
        ADD_FAILURE() << "accepted: " << what;
    } catch (const SesamError& e) {
        EXPECT_NE(std::string(e.what()).find("line " + std::to_string(line) + ":"), std::string::npos)
            << what << ": " << e.what();
    }
}

TEST(SesamReader, RejectsWhatTheLayoutForbids) {
    const std::string good = sesamFemText(firstOrderModel());
    ASSERT_NO_THROW(readSesamFem(good));
    const int coord2 = lineOf(good, "GCOORD", 1);
    const std::string c2 = lineText(good, coord2);

    std::string gap = c2;  // node 2 numbered 3: a gap in the internal numbers
    gap.replace(8, 16, "         3.0E+00");
    expectRejectedAt(withLine(good, coord2, gap), coord2, "a gap in the node numbers");

    std::string shifted = c2;  // the fields one column to the left
    shifted.erase(9, 1);
    expectRejectedAt(withLine(good, coord2, shifted), coord2, "shifted fields");

    std::string noPoint = c2;  // an E16.8 field without a decimal point
    noPoint.replace(8, 16, "           2E+00");
    expectRejectedAt(withLine(good, coord2, noPoint), coord2, "no decimal point");

    std::string unknown = c2;
    unknown.replace(0, 8, "GCORD   ");
    expectRejectedAt(withLine(good, coord2, unknown), coord2, "an unknown record");

    const int lineTooLong = coord2;
    expectRejectedAt(withLine(good, lineTooLong, c2 + "         1.0E+00"), lineTooLong, "a fifth field");

    const int elem = lineOf(good, "GELMNT1");
    std::string dangling = lineText(good, elem + 1);  // first node of element 1 -> node 99
    dangling.replace(8, 16, "        9.90E+01");
    expectRejectedAt(withLine(good, elem + 1, dangling), elem + 1, "a node that is not there");

    const int ref = lineOf(good, "GELREF1");
    std::string noMaterial = lineText(good, ref);
    noMaterial.replace(24, 16, "         7.0E+00");
    expectRejectedAt(withLine(good, ref, noMaterial), ref, "a material that is not there");

    const int member = lineOf(good, "GSETMEMB");
    std::string badIndex = lineText(good, member);
    badIndex.replace(40, 16, "         2.0E+00");
    expectRejectedAt(withLine(good, member, badIndex), member, "a set's first record numbered 2");

    const int fix = lineOf(good, "BNBCD");
    std::string badFix = lineText(good, fix);
    badFix.replace(40, 16, "         4.0E+00");
    expectRejectedAt(withLine(good, fix, badFix), fix, "a fix code other than 0 and 1");
}

}  // namespace
}  // namespace shellforge
