// Issue 10 item 6: random pairs of every surface kind intersected through the model reader.
// Every pair either succeeds with valid meshes or is refused for a documented reason; and the
// pairs behind each internal failure the generator found (item 3), fixed at the cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <numbers>

#include "intersect_pair_generator.h"

using namespace shellforge;
using namespace shellforge::property;

namespace {

// The model file's pair run through runPair.
PairOutcome runModel(const std::string& json) {
    PairCase pair;
    pair.json = json;
    return runPair(pair);
}

// The model succeeds, holding every invariant runPair checks, with at least one curve; its
// outcome, for further checks.
PairOutcome expectTrimmed(const std::string& json) {
    const PairOutcome o = runModel(json);
    EXPECT_EQ(o.status, PairOutcome::Status::Success) << o.family << ": " << o.message;
    EXPECT_GE(o.curves, 1);
    return o;
}

// The same, with the band's min alpha at the issue's floor: a regression test for a band that
// was below it.
PairOutcome expectTrimmedAboveTheFloor(const std::string& json) {
    const PairOutcome o = expectTrimmed(json);
    if (o.status == PairOutcome::Status::Success) {
        EXPECT_GE(o.bandMinAlpha, 0.2);
    }
    return o;
}

}  // namespace

// Known internal failures: none in this test's 280 pairs, nor in the long run
// (bench_intersect_property --pairs 3000, seeds 1000..3999: 3000 of 3000 succeed). Fixed at
// the cause: the 3 walks stopped by their bound next to a pole (seeds 1619, 2577, 3622) and
// the band by a cone's apex that changed faces far from its curve (2218), a pole-fan face
// unwrapped as two copies; 8 re-triangulations (nodes merged across a thin tube's exponential
// chart, segments across inner rim edges, and cylinder x torus 2942: a curve along the
// cylinder's rim closer than the rim edges' sag crossed a rim chord in the wrapping chart,
// now inserted in pieces charted affinely).
// Refusals gone from the long run: 2 curves whose bands wound round both directions of a
// torus (1162, 3222; now inserted in pieces), 62 bands near a pole (now charted
// stereographically when no polar chart or tangent plane holds them) and 12 bands that folded
// over (swaps and smoothing now hold faces against the corners' normals, as the folded-band
// check does). Seeds 4000..6999: 3000 of 3000 (2992 before the 8 regression tests at the
// end of this file: 3 bands folding over, now refined at the fold; 3 curves stopping inside,
// a tight bend in one face pair now followed; 1 edge crossed twice, which needed 9 rounds of
// refinement where 8 were allowed; 1 curve leaving the mesh round a cone's apex).
// 280 pairs (ten of each kind pair, seeds 1000..1279): no internal failure, no broken
// invariant; the success rate and the bands below alpha 0.2 are held at what was measured.
TEST(IntersectProperty, RandomPairsSucceedOrAreRefusedForADocumentedReason) {
    const auto kinds = kindPairs();
    const int pairs = 10 * int(kinds.size());
    int success = 0, noCurve = 0, lowBand = 0;
    std::array<int, 5> bandCauses{};  // by PairOutcome::BandCause
    std::map<std::string, int> refused, internal;
    std::vector<std::string> failures;
    for (int i = 0; i < pairs; ++i) {
        const auto [ka, kb] = kinds[std::size_t(i) % kinds.size()];
        const PairCase pair = makePair(ka, kb, std::uint64_t(1000 + i));
        const PairOutcome o = runPair(pair);
        switch (o.status) {
        case PairOutcome::Status::Success:
            ++success;
            if (o.curves == 0) ++noCurve;
            if (o.bandBelowFloor) ++lowBand;
            ++bandCauses[std::size_t(o.bandCause)];
            break;
        case PairOutcome::Status::Refused: ++refused[o.family]; break;
        case PairOutcome::Status::Internal:
            ++internal[o.family];
            failures.push_back(pair.label() + ": " + o.family + ": " + o.message + "\n" + pair.json);
            break;
        case PairOutcome::Status::Violation:
            failures.push_back(pair.label() + ": " + o.message + "\n" + pair.json);
            break;
        }
    }
    std::printf("%d pairs: %d succeeded (%.1f%%; %d without a curve, %d with a band min alpha "
                "below 0.2)\n",
                pairs, success, 100.0 * success / pairs, noCurve, lowBand);
    using Cause = PairOutcome::BandCause;
    const int noWorse = bandCauses[std::size_t(Cause::NoWorseThanInput)],
              byKept = bandCauses[std::size_t(Cause::CurveByKeptNode)],
              own = bandCauses[std::size_t(Cause::OwnMeshing)],
              wedge = bandCauses[std::size_t(Cause::WedgeBound)];
    std::printf("  bands below 0.2: %d no worse than the faces they took out or moved, %d thin by a curve "
                "node next to a fixed node or edge, %d by their own meshing, %d bound by a wedge "
                "between fixed edges too narrow for any triangle to reach 0.2\n",
                noWorse, byKept, own, wedge);
    for (const auto& [f, n] : refused) std::printf("  refused, %s: %d\n", f.c_str(), n);
    for (const auto& [f, n] : internal) std::printf("  internal failure, %s: %d\n", f.c_str(), n);
    for (const auto& f : failures) std::printf("FAILED %s\n", f.c_str());
    // Transversal: every pair but those refused as tangent or coincident (the only refusals
    // that are about the pair's geometry rather than its meshes).
    const auto count = [&](const char* family) {
        const auto it = refused.find(family);
        return it == refused.end() ? 0 : it->second;
    };
    const int transversal = pairs - count("tangent") - count("coincident");
    std::printf("transversal pairs: %d of %d succeeded (%.1f%%)\n", success, transversal,
                100.0 * success / std::max(1, transversal));
    EXPECT_TRUE(failures.empty());
    // Measured floors (not wishes). Before local refinement (issue 10 item 1) 237 succeeded and
    // 37 were refused with an edge crossed twice; refinement takes all of those. Then 271: the
    // stereographic chart took 7 bands holding both poles and the corner-normal check the band
    // that folded over on a torus of four segments round its tube (torus x torus 1106). Then
    // 280 of 280, every transversal pair: the curve whose band wound round both directions of
    // a torus (torus x torus 1162) is inserted in pieces.
    EXPECT_EQ(success, transversal);
    EXPECT_EQ(success, pairs);
    // Band quality. A band below alpha 0.2 is low unless it is no worse than the faces it took
    // out (cause a). Every band below 0.05 is warned about (runPair's invariants, above). Of the
    // 94 below 0.2 at first, 3 were (a), 86 (b) and 5 (c) (b: the worst face thin by a curve
    // node within 0.2 of its longest edge of a fixed node). A band now moves its rim outward
    // across an edge a curve node passes by (3 of the (b)), moves the free vertices of poor
    // stars towards their faces' equilateral apexes (1 of the (c)), and fans the wedge between
    // two fixed edges of very unequal length (17 bands better, up to 2.3 times; 3 above 0.2).
    // That left 3 (a), 81 (b) and 3 (c). Of the 81 (b), 70 were a curve's end on a boundary
    // edge next to a boundary vertex (0.002 to 0.15 of the edge away), 7 an end inside next to
    // one, 4 a curve passing by one. Such an end is now graded where its band is low (nodes
    // from the end at distances growing by 2, three first sizes tried, the best band kept,
    // never one worse than the curve as found) and the needles on the short fixed piece get
    // off-centre Steiner points: 40 of the 84 bands (b) or (c) reach 0.2, every other one is
    // no worse and most better; some move from (b) to (c) as the graded nodes change which
    // face is worst. Measured, not wished: (b) 34, (c) 10. What remains: the long fixed edge
    // beyond the boundary vertex (or on the other side of the end) takes as the apex of its one
    // triangle whichever small-scale point near the end sees it widest, which the constrained
    // Delaunay triangulation makes thin, and that edge may not be split.
    // Then a curve passing a fixed vertex of either mesh within half a segment is graded about
    // that vertex's foot too (tried after the ends alone, the best band kept): (b) 32, (c) 10.
    // Of the (b) left on 1000 pairs (seed 1000), about half are an end on a boundary edge still
    // thin after grading, a quarter an end inside a mesh next to a fixed edge of it (which
    // only splitting that edge would help), the rest a curve node next to a fixed vertex.
    // Then the Steiner points of the band's refinement are found by walking to them across
    // free edges (not only in the poor triangle and its neighbours: a needle's circumcentre lies
    // far from it), 8 rounds of them (4 before), and a point that would encroach on a piece of
    // the surface's boundary splits that piece at its (u,v) midpoint instead, as Ruppert's
    // refinement does (warned: a surface sharing that boundary no longer conforms there), only
    // where a curve node lies within 0.15 of the piece's length: (a) 2, (b) 9, (c) 4. And a
    // Steiner point may go inside a fixed edge's diametral circle (those edges may not be
    // split: the circles of long rim edges next to fine nodes held most of the band) unless it
    // sees that edge wider than 120 degrees: (a) 3, (b) 9, (c) 0. Then the graded nodes are
    // placed by marching along the curve (a chord's points relaxed too far from it where the
    // curve bends within a segment, and the grading gave up), and the band is refined again
    // after its corners are fanned where a fan went in: (a) 3, (b) 3, (c) 0. A curvature
    // swap no longer makes a triangle below 0.35: (b) 2. A band whose curve meets the
    // boundary (or another curve) at a node under 6.7 degrees is bound by that wedge, which no
    // triangle in it can beat (d): none here, 6 of the 31 below 0.2 on 1000 pairs (seed 1000).
    // Then a closed curve's closing segment is graded where it passes a fixed vertex, and an
    // end inside a mesh next to a fixed edge of it is graded from that distance: (b) 0, so
    // every band below 0.2 here is no worse than the faces it took out. (The faces beyond the
    // band that its smoothing may move count in its input as they do in its result.)
    const int low = byKept + own;
    EXPECT_EQ(noWorse + wedge + low, lowBand);
    EXPECT_EQ(low, 0);
}

// Was a band of min alpha 0.037 (cone x cone 1069): a curve ends on the rim of cone "a" 0.003
// from a rim vertex, 0.02 of the rim edge, and its first segment is the whole edge long, so
// the triangle between the short piece of rim and that segment was a needle whatever the fan.
// The curve is now graded next to that end and the band is above the floor (0.30).
TEST(IntersectProperty, ACurveEndNextToARimVertexIsGradedAboveTheFloor) {
    expectTrimmedAboveTheFloor(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [0.55958570737451119, 0.34820659632682754, -0.58525683228326419], "axis": [-0.45072269906875928, 0.11599086262792638, 0.88509613507855867], "radius": [0.40238751256335814, 0.37982605044808482], "height": 1.5079243846646464, "segments": [19, 12]},
          "b": {"type": "cone", "center": [-1.0405000561578686, 0.47590348651185072, 0.94093062014725404], "axis": [0.84534252594105608, 0.046662859188361765, -0.53218285523677122], "radius": [0.5802294637195311, 0], "height": 2.74229053346534, "segments": [17, 25]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was a band of min alpha 0.045 (cylinder x cone 1036): the curve passes 0.0075 from a rim
// vertex of the cone, whose rim edges are 0.18 long, so the triangle on the rim edge next to
// that vertex took the passing node as its apex. The Steiner points that would encroach on
// the rim split it instead (on the rim: at the edges' (u,v) midpoints), and the outcome says
// where the boundary was split.
TEST(IntersectProperty, ACurvePassingARimVertexSplitsTheRimAboveTheFloor) {
    const char* json = R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [-0.59650513910808822, -0.73645793129143888, 0.37816555031105448], "axis": [0.41315392680954793, 0.8958790810393582, -0.16341513062726382], "radius": 0.63302477633297305, "height": 1.2351423017440075, "angles_deg": [-26.136877413263022, 226.00119335667068], "segments": [20, 9]},
          "b": {"type": "cone", "center": [-0.52033343671289989, -0.44515839469113627, -0.0088219982164260413], "axis": [-0.00732122707827422, 0.38010813012466038, 0.92491308188780785], "radius": [0.61138450382743559, 0.25250412798966893], "height": 1.565757808506969, "segments": [21, 12]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})";
    const PairOutcome o = expectTrimmedAboveTheFloor(json);
    int said = 0;
    for (const auto& w : o.warnings)
        said += w.find("surface \"b\": its boundary was split at") != std::string::npos;
    EXPECT_EQ(said, 1);
}

// Was a band of min alpha 0.190 (cylinder x cone 1148): the curve's last segment inside the
// cylinder is 0.009 long against 0.07 for the others, and the circumcentre of the needle on it
// lay beyond the needle's neighbours, where the refinement did not look for it; it is now
// found by walking there across free edges (0.343).
TEST(IntersectProperty, ASteinerPointFarFromItsNeedleIsFoundByWalking) {
    expectTrimmedAboveTheFloor(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [-0.72996880120193031, -0.35670286669941426, -0.39805729727073025], "axis": [0.84631249127720176, 0.34530017272878927, 0.40561429686543904], "radius": 0.62432387297320413, "height": 1.2651484053148476, "angles_deg": [63.923130031825366, 278.36187212342764], "segments": [37, 20]},
          "b": {"type": "cone", "center": [-1.2470044042850748, 0.28740112759204928, -0.68651541005108419], "axis": [0.9040306493667537, -0.25796730078093788, 0.34085401088049821], "radius": [0.86163024705043312, 0.26248369647607628], "height": 2.1560961006372237, "segments": [39, 24]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// The geometry's own bound on a band: no triangle with an angle theta beats the isosceles one
// (alpha 1 at 60 degrees, 0.2 at 6.7). Cylinder x cone 1960: the curve leaves the cone's rim
// at 4.8 degrees, so its band (0.136) is counted as bound by that wedge (d), not as low.
TEST(IntersectProperty, ABandInAWedgeNarrowerThanTheFloorAllowsIsBoundByIt) {
    EXPECT_DOUBLE_EQ(wedgeBoundAlpha(std::numbers::pi / 3.0), 1.0);
    EXPECT_NEAR(wedgeBoundAlpha(std::numbers::pi / 3.0 - 1e-9), 1.0, 1e-6);
    EXPECT_NEAR(wedgeBoundAlpha(6.7 * std::numbers::pi / 180.0), 0.2, 0.005);
    const PairOutcome o = runModel(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [0.47837099102746622, 1.1796827500182374, -0.69084649699487199], "axis": [-0.2828883627780151, -0.85955185750809804, 0.4256110647752856], "radius": 0.68767577113232736, "height": 1.4257755709005013, "segments": [45, 15]},
          "b": {"type": "cone", "center": [0.0074270251746050217, 0.30440368055352229, -1.210227320459651], "axis": [-0.016479279796846869, -0.14375088586717083, 0.98947668802745459], "radius": [0.74477996572642868, 0.41444169756592664], "height": 1.495966527362188, "segments": [26, 11]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
    ASSERT_EQ(o.status, PairOutcome::Status::Success) << o.message;
    EXPECT_LT(o.wedgeDegrees, 6.7);
    EXPECT_LE(o.bandMinAlpha, wedgeBoundAlpha(o.wedgeDegrees * std::numbers::pi / 180.0) + 1e-9);
    EXPECT_EQ(o.bandCause, PairOutcome::BandCause::WedgeBound);
}

// Was a band of min alpha 0.137 (plane x torus 1116): the curve ends on the plate's edge 0.014
// from an edge vertex, its first segment 0.147 long, and bends within that segment round the
// torus's thin tube, so that the graded nodes, relaxed from the chord, fell a third of a step
// away from it and the grading gave up. They are now placed by marching along the curve (0.42).
TEST(IntersectProperty, AGradedEndOfACurveBendingWithinASegmentFollowsTheCurve) {
    expectTrimmedAboveTheFloor(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "plane", "origin": [-1.5206701209972511, 0.39567399756955512, -0.9526704283320625], "u": [0, -1.4079958334315641, 1.7160182457630302], "v": [2.7725013336238331, 0.21866711681008222, 0.74056855234511254], "segments": [12, 15]},
          "b": {"type": "torus", "center": [0.20320776031643883, 0.15387190157202052, -0.001445245211712215], "axis": [0.64134236540201284, 0.76658579454086651, -0.03203419967315696], "major_radius": 0.87567611927992361, "minor_radius": 0.1545598789961645, "segments": [45, 8]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was a band of min alpha 0.143 (cylinder x torus 1290, every end grading tried): the curve
// passes a fixed vertex closer than its segments are long, so that vertex's one triangle with
// the passing segment was thin. The curve is now graded about that vertex's foot (0.278).
TEST(IntersectProperty, ACurvePassingAFixedVertexIsGradedAboveTheFloor) {
    expectTrimmedAboveTheFloor(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [-1.151794542865713, 0.23571142799209865, -0.80630277423028773], "axis": [0.70041588374145269, 0.26804370959397167, 0.66149086127457768], "radius": 0.40546879836756611, "height": 1.3537170950131536, "segments": [31, 16]},
          "b": {"type": "torus", "center": [-0.96941363192114371, 0.83709936163292908, -0.24167969685292479], "axis": [0.12493255132106103, 0.24832628560531583, 0.96058623428502121], "major_radius": 0.99317347785263177, "minor_radius": 0.15928926267534721, "segments": [55, 9]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was a band of min alpha 0.064 (torus x coons 1051): the closed curve where the torus's tube
// cuts the patch runs 0.003 inside the patch's boundary, and its closing segment (last node to
// first), 0.08 long, was left as found by the grading about fixed vertices, so the strip
// between it and the boundary held a needle whatever the band did. The closing segment is
// graded as the others are (0.236).
TEST(IntersectProperty, AClosedCurvesClosingSegmentIsGradedWhereItPassesTheBoundary) {
    expectTrimmedAboveTheFloor(R"({"shellforge": 1, "curves": {
          "b_c1": {"type": "spline", "points": [[-0.83441289709102384, 0.4935972058523852, 1.1541761679755114], [-0.8484430858543125, 0.26674611576631108, -0.10434475883229027], [-0.92494403507959477, -0.57658141823241738, -1.0285989572084837]], "segments": 36},
          "b_c2": {"type": "spline", "points": [[-0.92494403507959477, -0.57658141823241738, -1.0285989572084837], [-0.14582271883947909, -0.96526704582752021, -0.912242788226588], [0.68615833727019193, -1.1821643352978499, -0.72352268013540855]], "segments": 25},
          "b_c3": {"type": "spline", "points": [[0.68615833727019193, -1.1821643352978499, -0.72352268013540855], [0.63866686486599056, -0.76462648148277423, 0.54872932600326629], [0.70525873903261693, -0.33013259076974855, 1.8022350658897761]], "segments": 36},
          "b_c4": {"type": "spline", "points": [[0.70525873903261693, -0.33013259076974855, 1.8022350658897761], [-0.1321311325970034, -0.15882791233870389, 1.4349914709518483], [-0.83441289709102384, 0.4935972058523852, 1.1541761679755114]], "segments": 25}},
         "surfaces": {
          "a": {"type": "torus", "center": [0.046301960187041913, -0.29315578602936676, 0.67186894961324639], "axis": [0.594977411501322, 0.43618584096900853, -0.67508798829585559], "major_radius": 0.59357943855373541, "minor_radius": 0.14459762816251451, "segments": [34, 8]},
          "b": {"type": "coons", "boundary": ["b_c1", "b_c2", "b_c3", "b_c4"]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was a band of min alpha 0.131 (cone x coons 1184): the curve ends on the patch's boundary
// 2e-4 inside the cone's rim, and its last segment is 0.033 long, a ratio of 140 between the
// rim's pieces there and that segment which no fan bridges. The end is graded in both meshes
// from that distance (the rim split next to it by the band's refinement): 0.246.
TEST(IntersectProperty, ACurveEndInsideAMeshNextToItsRimIsGradedAboveTheFloor) {
    expectTrimmedAboveTheFloor(R"({"shellforge": 1, "curves": {
          "b_c1": {"type": "spline", "points": [[-0.77982103899540922, -1.3889306415692981, -0.38208505948858534], [-0.67758482459379921, 0.016016746635111604, -0.37725726684245786], [-0.58112910626612935, 1.3985579644572079, -0.16770925328439068]], "segments": 20},
          "b_c2": {"type": "spline", "points": [[-0.58112910626612935, 1.3985579644572079, -0.16770925328439068], [0.41545990974040353, 1.2499555850365405, 0.58059276101908497], [1.7366839702162282, 1.2335454005767565, 0.63738174746352727]], "segments": 19},
          "b_c3": {"type": "spline", "points": [[1.7366839702162282, 1.2335454005767565, 0.63738174746352727], [1.7375734258205235, 0.015711866241263216, 0.60225072254523082], [1.6068248684849959, -1.2169214101545875, 0.73815820110903574]], "segments": 20},
          "b_c4": {"type": "spline", "points": [[1.6068248684849959, -1.2169214101545875, 0.73815820110903574], [0.2876923330928417, -1.1927955948113556, 0.43045474283043939], [-0.77982103899540922, -1.3889306415692981, -0.38208505948858534]], "segments": 19}},
         "surfaces": {
          "a": {"type": "cone", "center": [1.0037365533580793, 0.20613581055073132, 0.54221237387230659], "axis": [-0.8245515414770318, -0.37500450050820272, -0.42365832937220071], "radius": [0.84799834533099339, 0.25790998382427766], "height": 2.2411132688410174, "segments": [20, 13]},
          "b": {"type": "coons", "boundary": ["b_c1", "b_c2", "b_c3", "b_c4"]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "curve node is not on the mesh" (torus x sphere): point location in (u,v) put a pole at
// the middle of the opposite edge of each face of its fan, leaving saw-tooth gaps next to the
// pole where a node lay in no face. Then, charted on the pole's tangent plane, the band folded.
TEST(IntersectProperty, ANodeNextToASpherePoleIsOnTheMesh) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "sphere", "center": [0.45928895151967114, 0.0079082492745823352, -0.60297213524545401], "radius": 0.47345752321021761, "axis": [-0.26759891936049046, 0.0055933474617266251, 0.96351415808034191], "segments": [22, 11]},
          "b": {"type": "torus", "center": [0.24738204861164864, 0.015920348180956889, -0.39987076028468715], "axis": [-0.74772885875652595, -0.40216153391718018, -0.52836318420196915], "major_radius": 0.80682545044500331, "minor_radius": 0.18091869809583361, "segments": [45, 10]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "trimming curve leaves the mesh between two nodes" (plane x sphere): the walk along the
// curve fell into the same gaps beside the pole and found no face to go on to.
TEST(IntersectProperty, AWalkPastASpherePoleFindsItsWay) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "plane", "origin": [-0.54141761729118354, 1.501949951947489, 0.13098960446744867], "u": [0, -0.88265000319875153, -1.7856455181108211], "v": [1.5981034102018381, -1.1469953025569732, 0.57339663154749065], "segments": [17, 17]},
          "b": {"type": "sphere", "center": [0.59887496266007356, 0.67214506862604839, -0.32178768164952481], "radius": 0.45000318295840136, "axis": [-0.99979906124744067, -0.018974391831763814, -0.0064660330459311499], "segments": [37, 18]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "cannot re-triangulate ... boundary edge ... passes through point" (cone x Coons): the
// curve's end lies on the cone's rim edge by construction, but whether it split that edge
// was a collinearity test in the chart; the band, going round the cone, overlapped itself in
// one unwrapped copy. Now the end splits its edge by topology, and the band gets a wrapping
// chart with the rim on its inner circle.
TEST(IntersectProperty, ACurveEndOnTheRimOfAConeSplitsIt) {
    expectTrimmed(R"({"shellforge": 1, "curves": {
          "b_c1": {"type": "spline", "points": [[-1.6931248548326494, 0.9397415656099416, -0.44289610423150827], [-1.838430851561091, -0.22491463147946988, -0.61000985539211328], [-1.5620299823142658, -1.3448598414855713, -0.36355620231168295]], "segments": 15},
          "b_c2": {"type": "spline", "points": [[-1.5620299823142658, -1.3448598414855713, -0.36355620231168295], [-0.29403693070179265, -1.1569930578609946, -0.80780046032384378], [1.0120076528297803, -1.4462451157604506, -0.63507357261821329]], "segments": 16},
          "b_c3": {"type": "spline", "points": [[1.0120076528297803, -1.4462451157604506, -0.63507357261821329], [0.79613210503055931, -0.23391062719944331, -0.77818413579081547], [1.1003195020593155, 0.99381829852350156, -0.42958339170788584]], "segments": 15},
          "b_c4": {"type": "spline", "points": [[1.1003195020593155, 0.99381829852350156, -0.42958339170788584], [-0.27561609302528245, 1.0876679719073277, -0.19774473868339626], [-1.6931248548326494, 0.9397415656099416, -0.44289610423150827]], "segments": 16}},
         "surfaces": {
          "a": {"type": "cone", "center": [-0.9031005340325805, -0.31025933056523913, -0.89903304447302612], "axis": [0.72011200677536336, 0.12094330024391403, 0.68323598838473765], "radius": [0.30863079153758938, 0], "height": 1.6149901087272789, "segments": [15, 24]},
          "b": {"type": "coons", "boundary": ["b_c1", "b_c2", "b_c3", "b_c4"]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "cannot re-triangulate ... crosses boundary edge" (torus x Coons): the curve does not
// close round the tube, but its band does; its one unwrapped copy overlapped itself a period
// away. A band that wraps now gets a wrapping chart.
TEST(IntersectProperty, ABandRoundATorusTubeWhoseCurveDoesNotWind) {
    expectTrimmed(R"({"shellforge": 1, "curves": {
          "b_c1": {"type": "spline", "points": [[-0.2442415505740147, -0.51432983419273925, 1.6733582800144726], [-0.19707546038254561, -0.75756254547718838, 0.83499761206881429], [-0.38705125436136945, -1.1911660741384245, 0.095885310670515145]], "segments": 32},
          "b_c2": {"type": "spline", "points": [[-0.38705125436136945, -1.1911660741384245, 0.095885310670515145], [0.6043969826460045, -0.53169783380468971, -0.23691597132421821], [1.4214889969341844, 0.1578126612391538, -0.81976759798715515]], "segments": 40},
          "b_c3": {"type": "spline", "points": [[1.4214889969341844, 0.1578126612391538, -0.81976759798715515], [1.5562815012706839, 0.66764853278539205, 0.02085654876250255], [1.2497702525694578, 1.1390591319432175, 0.86181090588080478]], "segments": 32},
          "b_c4": {"type": "spline", "points": [[1.2497702525694578, 1.1390591319432175, 0.86181090588080478], [0.46679817914968286, 0.39389207165298223, 1.3580984223770114], [-0.2442415505740147, -0.51432983419273925, 1.6733582800144726]], "segments": 40}},
         "surfaces": {
          "a": {"type": "torus", "center": [0.38743528725270171, -0.35876478188078165, -0.00065263051128766625], "axis": [-0.0098942540172575512, -0.41822249121084076, -0.90829073075906719], "major_radius": 0.84141909590264807, "minor_radius": 0.24532132390264411, "segments": [28, 8]},
          "b": {"type": "coons", "boundary": ["b_c1", "b_c2", "b_c3", "b_c4"]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "cannot re-triangulate ... crosses boundary edge" (cone x cone): a wrapping band touching
// the cone's upper rim had that rim on the outer circle of its chart, where the rim's chords
// cut off the curve nodes next to it.
TEST(IntersectProperty, ABandAlongAConeRimInAWrappingChart) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [-0.22723978308079248, 0.34336346677624802, 0.11109451700749634], "axis": [0.26460641926455047, -0.77904491203117032, 0.56839464100424009], "radius": [0.95601329864748297, 0], "height": 1.5422730854389539, "segments": [19, 10]},
          "b": {"type": "cone", "center": [-0.39507293216243233, 0.40868603550124216, -0.13325684323347564], "axis": [0.28523059936321654, -0.45462468552661561, 0.8437771628200933], "radius": [0.49225942866039385, 0.42369445003751793], "height": 1.5015672045396549, "segments": [28, 14]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was a face against the surface normal (plane x torus): a node nearer an inner rim edge than
// the torus's sag over it lay beyond the edge's chord in space; the band now grows across.
TEST(IntersectProperty, ANodeCloserToARimEdgeThanTheSag) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "plane", "origin": [-0.40616374230439256, 0.83114729585159441, -1.4525301039795748], "u": [0, -2.1687864859270856, 1.5294341733603465], "v": [1.7981225294347352, 0.19385687614851396, 0.7201370019518244], "segments": [31, 22]},
          "b": {"type": "torus", "center": [0.27380610122085969, -0.60690169817275053, -0.13821413998436416], "axis": [-0.50653740309113104, 0.71050469358952983, 0.48846999872759983], "major_radius": 0.97372706851298041, "minor_radius": 0.36223077046811175, "segments": [27, 10]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "cannot re-triangulate ... boundary edge ... passes through point" (cone x torus, the
// issue's collinear band vertex): both ends of a short open curve lie on one rim edge of the
// cone; the second end's split overwrote the first's, and the rim passed through that node.
TEST(IntersectProperty, TwoCurveEndsOnOneRimEdge) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [-1.2150718351477352, 0.397653380604229, -0.57051000536858731], "axis": [0.7631098452888404, 0.10303755118100452, 0.63800205882885963], "radius": [0.98311025216091585, 0.4686963615914107], "height": 2.1090581857843174, "segments": [34, 16]},
          "b": {"type": "torus", "center": [-0.48107705686246194, 0.51898116773253555, 0.14718133545620535], "axis": [0.43864999821520417, -0.89482183577968932, 0.082946134796432425], "major_radius": 1.1768884469082082, "minor_radius": 0.2174251227117012, "segments": [38, 7]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "the band around the trimming curve near a pole does not fit in one chart" (plane x
// sphere): the band of a coarse sphere's great circle holds both poles, so no polar chart, and
// it is more than a hemisphere, so no tangent plane. Now charted stereographically from the
// sphere's centre, from a direction the band does not reach.
TEST(IntersectProperty, ABandHoldingBothPolesOfASphereIsChartedStereographically) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "plane", "origin": [-1.2285425665356342, -1.0609567253659442, 0.96593235494244656], "u": [-0, 2.3183721818365783, 0.72184043400016118], "v": [1.8049200973570898, 0.73211271843057324, -1.7753813593881833], "segments": [19, 21]},
          "b": {"type": "sphere", "center": [-0.29439549902181922, 0.1065356541803818, 0.2207936574261129], "radius": 0.81238684290584184, "axis": [-0.76829464293623972, 0.15641652219569305, 0.62069091601189086], "segments": [24, 12]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// The same on a sphere of 9 rings crossed by another sphere (was refused as above); its
// Steiner points next to a pole get their (u,v) by projecting the chart's point back onto the
// sphere, and are left out where that projection does not converge (put at interpolated (u,v)
// they folded the band: sphere x NURBS 1049 of the long run).
TEST(IntersectProperty, ABandHoldingBothPolesOfACoarseSphereCrossedByASphere) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "sphere", "center": [-0.28984176281144103, 0.63806454655604328, -0.21707454283651179], "radius": 0.64133794883734274, "axis": [0.94232661452566657, -0.2607098773182675, 0.20988308989837606], "segments": [17, 9]},
          "b": {"type": "sphere", "center": [-0.62556656540980682, -0.041487121949822348, -0.26738734105597739], "radius": 0.90918707682111499, "axis": [-0.96526899106967057, 0.012585517201461081, 0.26095474633758259], "segments": [31, 15]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "the re-meshed band folds over" (cone x sphere): an edge swap next to the cone's apex was
// checked against the surface normal at the face's (u,v) centroid, which the apex's arbitrary
// u moves; the folded-band check holds a face against its corners' normals. Swaps and
// smoothing now hold faces to that check too.
TEST(IntersectProperty, ASwapNextToAConeApexMakesNoFoldedFace) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [-0.5545144813752424, 0.95369785089797476, 0.73343054836537591], "axis": [0.52254519989912074, -0.81015550123867408, -0.26569640169769054], "radius": [0, 0.7185447621014226], "height": 2.7476061986745055, "segments": [18, 22]},
          "b": {"type": "sphere", "center": [0.32425258042933036, 0.12835504359326755, 0.6876299775421395], "radius": 0.98358697898071767, "axis": [-0.53742686967114128, -0.41394331157413961, -0.73472668017332332], "segments": [36, 18]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "the re-meshed band folds over" (cone x torus, a torus of 4 segments round its tube):
// smoothing held a moved vertex's faces against the normal at that vertex only; on so coarse
// a tube a face could pass it and face against its other corners' normals.
TEST(IntersectProperty, SmoothingOnACoarseTorusTubeMakesNoFoldedFace) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [1.3103780753879319, -0.17201664726917273, -0.5253973815425993], "axis": [-0.77077261589451718, -0.019326829348800714, 0.6368171230851486], "radius": [0.99728614322117903, 0.15272031563403624], "height": 2.5094524111166496, "segments": [31, 22]},
          "b": {"type": "torus", "center": [0.25819057057560268, -0.36097860347924082, 0.69357681561333118], "axis": [0.69483427054668734, -0.45144833528556028, -0.55982116523203129], "major_radius": 0.7367430595043295, "minor_radius": 0.096407434023787542, "segments": [30, 4]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "cannot re-triangulate ... constraint crosses boundary edge" (sphere x torus, points
// 1e-9 from the chart's centre): the band runs far along the torus's thin tube, so its
// wrapping (exponential) chart spans orders of magnitude, and curve nodes merged with band
// points closer than a fixed distance in the chart, whole edges apart in space. The merge
// distance now follows the chart's scale at the node.
TEST(IntersectProperty, NodesFarAlongAThinTubeDoNotMergeWithBandPoints) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "sphere", "center": [-0.21216143605079996, -0.2848649308332441, 0.12585537185192591], "radius": 1.104269651786751, "axis": [0.35520473049243723, -0.72857888280533312, 0.58566407689555955], "segments": [46, 23]},
          "b": {"type": "torus", "center": [-0.14856700421302138, -0.32817409699702127, 0.40729620613799411], "axis": [-0.13223119011683349, 0.81775966519159904, -0.56016429942116952], "major_radius": 1.1606372254618476, "minor_radius": 0.14609673834370374, "segments": [90, 11]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "cannot re-triangulate ... constraint crosses boundary edge" (cone x torus, a torus of 8
// segments round its tube): a curve node lay beyond an inner rim edge's chord in the chart, so
// the curve's segment crossed the band's rim. The band now takes the face beyond that edge and
// is charted again, as for a band that folds in space.
TEST(IntersectProperty, ACurveSegmentAcrossAnInnerRimEdgeGrowsTheBand) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [-0.19737333190972167, -0.81982345809242962, 0.84123766554597601], "axis": [0.12166641428036958, 0.49985144882774735, -0.85752306834332981], "radius": [0.43433260530742124, 0.60132928154809762], "height": 2.2525919618270809, "segments": [27, 19]},
          "b": {"type": "torus", "center": [-0.26423905127396641, 0.052856408457023635, -0.47820379935318802], "axis": [0.4066417717834595, 0.91329370247119079, -0.023175039746949302], "major_radius": 0.84846153645537403, "minor_radius": 0.26393623304396385, "segments": [25, 8]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "the walk along the trimming curve passed N faces ... without reaching its end" (plane x
// sphere): point location unwrapped each corner of a face near the reference on its own, so a
// pole-fan face half a period from the reference came out spanning a whole period; it held
// points on the other side of the pole and the straight (u,v) walk went round in a cycle. A
// face is now unwrapped as one copy.
TEST(IntersectProperty, AWalkNextToASpherePoleDoesNotGoRoundInACycle) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "plane", "origin": [-1.2799413317014801, 0.76880655981976476, 1.1477727505519839], "u": [0, -1.8220134522815425, -1.9127209703153483], "v": [2.2150297006076483, 0.52160870471159049, -1.0426597453206157], "segments": [20, 19]},
          "b": {"type": "sphere", "center": [-0.305052224539198, -0.21964135278817012, -0.47642806409513749], "radius": 0.53508217257241808, "axis": [0.82708870101697562, 0.40525258046196527, -0.38947994387255708], "segments": [26, 13]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "14 faces far from the curve were changed" (cone x sphere, a cone of 9 segments round a
// 3-node closed curve by its apex): the same pole-fan faces spanning a whole period in point
// location put faces on the far side of the apex into the band's core (87 faces; 27 now).
TEST(IntersectProperty, ABandByAConeApexKeepsToTheCurve) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [1.4897756141805663, -0.37720580392865311, 0.23252258954500302], "axis": [-0.92028448936077623, 0.37899905533764433, 0.09713997475369672], "radius": [0, 0.34102268800778768], "height": 2.3438561489329284, "segments": [9, 19]},
          "b": {"type": "sphere", "center": [0.22421880363961527, -0.32214741202985547, 0.55804142041958871], "radius": 1.1916900958943331, "axis": [0.32081408925437127, 0.14627727454022496, -0.93577843482790946], "segments": [39, 19]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "a trimming curve that winds around both closed directions is not supported" (torus x
// torus, a torus of 7 segments round its tube): the curve is contractible but spans 0.99 of a
// turn round the axis and 0.77 round the tube, passing by itself closer than a face across
// both seams, so its band met itself across both and no periodic chart held it. The curve is
// now inserted in two open pieces, whose bands each fit a chart.
TEST(IntersectProperty, ACurvePassingByItselfAcrossBothSeamsOfATorusIsInsertedInPieces) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "torus", "center": [-0.46994590211080628, -0.75058503890090478, 0.090565764686413808], "axis": [-0.63894740342498579, 0.75260924780485927, -0.15913998798250639], "major_radius": 1.0860639700538548, "minor_radius": 0.39437471348220021, "segments": [20, 7]},
          "b": {"type": "torus", "center": [-0.48197902387358005, -0.805425301158882, 0.045968348002266568], "axis": [-0.88060545530435641, 0.37035382779842313, -0.29558767620329335], "major_radius": 1.0461737339657198, "minor_radius": 0.33632646909762859, "segments": [20, 6]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// The same refusal on a torus crossed by a cylinder (cylinder x torus 3222 of the long run).
TEST(IntersectProperty, ACylinderCurveRoundBothSeamsOfATorusIsInsertedInPieces) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [1.0381604544491627, -0.89733082081618543, -0.52660753841164887], "axis": [-0.5006179840122108, 0.6472618746017279, 0.57483362790515902], "radius": 0.59438237176817821, "height": 2.0249584591967786, "segments": [45, 25]},
          "b": {"type": "torus", "center": [0.35250131413967645, -0.22646640194886214, 0.10293572542526491], "axis": [-0.98356181169290469, -0.084873790134553359, 0.15938193852368265], "major_radius": 0.74710373423859977, "minor_radius": 0.28978961470987363, "segments": [18, 7]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "cannot re-triangulate ... constraint crosses boundary edge" (cylinder x torus): an open
// curve going round the cylinder with its end on the cylinder's rim, its next node nearer the
// rim than the rim edges' sag. The band wraps, and in the wrapping (exponential) chart the rim
// edges and the curve's segments, straight in (u,v), bend unlike: the first segment crossed
// the next rim chord, which being the boundary may not go. The curve is now inserted in two
// pieces, each in an affine chart where rim and segments are straight, as the mesh has them.
TEST(IntersectProperty, ACurveAlongACylinderRimCloserThanTheSagIsInsertedInPieces) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [-1.0883214460088761, 0.06563158661824342, -0.052706100287069069], "axis": [0.88882474388490329, -0.34687281031925055, -0.29944920791206225], "radius": 0.65628807557966351, "height": 1.6804237919072016, "segments": [31, 13]},
          "b": {"type": "torus", "center": [-0.13022879775648843, -0.46211177892150562, -0.52166795183086412], "axis": [0.77656576853854764, -0.39553500749984366, -0.49040561270873873], "major_radius": 0.7661499392591905, "minor_radius": 0.33971398262789726, "segments": [33, 15]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Seeds 4000..6999 of the long run (bench_intersect_property --seed 4000): the 8 pairs that
// were refused or failed, each now trimmed with every invariant held.

// Was "the intersection curve stops inside both surfaces" (torus x torus 4946 of the long run,
// tori of 7 and 6 segments round their tubes): the curve turns back by more than half a turn
// inside one face pair, so the middle of the arc between its two points lay farther than half
// the chord from the chord's middle and was taken for another stretch of curve; the two
// points were left unjoined. The arc is now halved at its relaxed middle until each half
// turns less than half a turn.
TEST(IntersectProperty, ATightBendOfACurveInOneFacePairOfCoarseToriIsFollowed) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "torus", "center": [-0.70336622008407601, -0.089462438260764221, -0.39847598008371227], "axis": [-0.40343139172110043, 0.32115538431571677, 0.85679771900898538], "major_radius": 0.65144933763596935, "minor_radius": 0.24942456328498749, "segments": [18, 7]},
          "b": {"type": "torus", "center": [-0.62777167162790271, -0.088197043845878176, -0.13900039883211859], "axis": [-0.73876653324341535, -0.32985969559307199, 0.58772152468899053], "major_radius": 0.85895176214249402, "minor_radius": 0.17994460565030956, "segments": [28, 6]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// The same on a cylinder crossing a torus of 8 segments round its tube (cylinder x torus
// 5242); its band's worst face is thin by a curve node next to a fixed node (warned).
TEST(IntersectProperty, ATightBendOnATorusOfEightSegmentsIsFollowed) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [0.56076420914997516, -0.14379219073813496, -0.53521068261446125], "axis": [-0.93659209538515231, -0.12497895797967716, 0.32737670492013293], "radius": 0.47102837816707777, "height": 1.5654876355981686, "segments": [27, 14]},
          "b": {"type": "torus", "center": [-0.13589326471268817, -0.52261970050741235, -0.28137398396619345], "axis": [0.50319005272512618, -0.26343715076969715, -0.82304352159094751], "major_radius": 0.90689985822770702, "minor_radius": 0.2341443794973338, "segments": [31, 8]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// The same on a torus of 5 segments round its tube (cylinder x torus 5830).
TEST(IntersectProperty, ATightBendOnATorusOfFiveSegmentsIsFollowed) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [-0.15589054493929588, -0.53076869732855669, 1.3215217883552306], "axis": [0.383636683586765, 0.085195779066651614, -0.91954585216604312], "radius": 0.83099338282387691, "height": 1.4862393251221688, "segments": [38, 11]},
          "b": {"type": "torus", "center": [0.021282137410468305, -0.33312086903147331, 0.19505887123859278], "axis": [-0.46097844028607732, -0.080225240260226913, 0.88377756727391776], "major_radius": 0.67286515176909889, "minor_radius": 0.12535171702233983, "segments": [26, 5]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "the re-meshed band folds over" (cylinder x cone 4624): the curve meets the cone's rim
// at a grazing angle, its last node 1.4e-5 of the slant inside the rim, and the face between
// that node and two rim vertices turned over (at any uniform segment count tried, 1 to 4
// times). The fold is now undone, the faces the curve passes through there bisected on the
// exact surface and the operation tried again: it succeeds, the sliver at the rim warned.
TEST(IntersectProperty, ABandFoldingWhereTheCurveGrazesAConeRimIsRefined) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cylinder", "center": [-0.047717479491330123, 0.12635565820836234, 0.86604362109833866], "axis": [0.036846911944063775, -0.0095734559617097741, -0.99927506424464319], "radius": 0.30139876838078167, "height": 1.4886110551670999, "segments": [17, 13]},
          "b": {"type": "cone", "center": [0.82955375095099226, -0.46484847538724761, 0.10579361305387724], "axis": [-0.93220811053304564, 0.3618245989021413, -0.0084260480483688682], "radius": [0.85204646672329698, 0.28625695011526786], "height": 1.2994501633361819, "segments": [60, 22]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "the re-meshed band folds over" (sphere x nurbs 4721): a curve near the sphere's pole,
// on faces spanning a large part of the turn; refined there, it succeeds.
TEST(IntersectProperty, ABandFoldingNextToASpherePoleIsRefined) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "sphere", "center": [-0.24315576074547068, 0.19123380530153167, 0.19822714135055203], "radius": 0.64791598538581074, "axis": [0.19303855810888695, -0.27199101474331394, 0.94273909592322747], "segments": [54, 27]},
          "b": {"type": "nurbs", "degree": [3, 3], "control": [[[-1.0865673444110482, 0.25059184481056102, 1.0311470648292185], [-0.51412597861653264, -0.0020943776274867931, 1.0076338809666867], [0.21309638245719487, -0.11172981654999919, 0.99743198626755492], [0.070381276046533825, -1.0253737586396707, 0.91241477485030098], [0.50724918479440995, -1.4033588862788808, 0.87724216544670641]], [[-0.62260578001536226, 0.73087448433177382, 0.51778425214925539], [-0.48384332202297903, 0.077376085674384268, 0.4569743359882405], [0.10919047562347664, -0.15627832019214974, 0.43523211770494091], [0.48833458412680847, -0.58761259988701497, 0.39509521539652698], [0.78453804483518097, -1.0956017985591875, 0.34782535116209123]], [[-1.0356143081478018, 0.40064896922110643, -0.070998688617086275], [-0.53371319342175805, 0.082768449727890991, -0.10057839038730688], [0.30641310592455556, 0.077480426344011311, -0.10107045625815196], [0.48135478879243371, -0.54258062132536988, -0.1587689301961949], [0.90436594703972339, -0.93337235362888293, -0.19513323120537493]], [[-0.98963874539950836, 0.4946230381951191, -0.62030863113779544], [-0.029095860961709685, 0.60062572472383802, -0.6104447745562076], [-0.20575670692356449, -0.34439134964898493, -0.69838134667544094], [0.078666165500544227, -0.86326833452060581, -0.74666435090735461], [1.1140467985494751, -0.68809954296685394, -0.73036438819850247]], [[-0.76127639970226013, 0.75716154982994199, -1.1539331647164299], [-0.30090333915243112, 0.40090021570850454, -1.1870843122997217], [0.33417929789837308, 0.20610794153882522, -1.2052102968245619], [0.29796064235331454, -0.60911047543733632, -1.2810687284459463], [0.69167494779175576, -1.0269787731892428, -1.319952582185826]]], "weights": [[0.79853273909737332, 1.025060316171813, 1.2941378770451624, 1.0987098382366407, 1.0192423206563164], [1.460759530927481, 0.91318006946905028, 1.0553961938671947, 0.95207438750956519, 1.1666112926633834], [0.82347301080069912, 0.74718972558993624, 0.724756660253011, 1.0249670805929507, 0.89911667715351162], [1.4372296083518246, 1.4871833601169959, 1.2162839481063012, 1.3183936693161769, 0.97043192194853534], [0.93775852478646926, 1.2368841766971423, 0.79633579069447458, 1.2126391345670564, 1.4524161704877978]], "knots_u": [0, 0, 0, 0, 0.48098136007197956, 1, 1, 1, 1], "knots_v": [0, 0, 0, 0, 0.48098136007197956, 1, 1, 1, 1], "segments": [36, 38]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// The same on two spheres (sphere x sphere 6146).
TEST(IntersectProperty, ABandFoldingNearThePoleOfTheOtherSphereIsRefined) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "sphere", "center": [0.50431244313805146, 0.35589991251558628, 0.21794778454077146], "radius": 0.95375909365032796, "axis": [-0.56968116617640685, 0.36990465295432406, 0.73391683222735127], "segments": [35, 17]},
          "b": {"type": "sphere", "center": [0.55488828650201771, 0.1659053821920401, 0.0067681132253524512], "radius": 0.93534790561889614, "axis": [0.90529075596058328, -0.30945465372744346, 0.2910093889529064], "segments": [41, 20]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "one of its edges is crossed twice" (cone x cone 6953): a loop 0.009 across, where a
// narrow cone crosses the other near its apex, in faces of edges up to 0.16: each round
// halves the edges crossed twice, and it needs 9 rounds where 8 were allowed. The bound is
// now derived from the input (log2(extent / tolerance) + 1).
TEST(IntersectProperty, ASmallLoopNearAConeApexIsRefinedAsOftenAsItNeeds) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [-0.44855301542049064, 0.13352342456040467, 0.011987100841296561], "axis": [0.68262696664874201, 0.47508785008549043, -0.55525846153398162], "radius": [0.91605577336549948, 0], "height": 1.8526754898053595, "segments": [20, 13]},
          "b": {"type": "cone", "center": [0.41501024671611941, 0.18452297610729879, -0.66006023356114119], "axis": [-0.39906104399949593, 0.52487031300000564, 0.75183870457253565], "radius": [0, 0.141781613865959], "height": 1.2099929392754909, "segments": [13, 34]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}

// Was "trimming curve leaves the mesh between two nodes" (cone x cone 4293): a closed curve
// of 3 nodes round the apex of a narrow cone, its closing segment 0.48 of a turn long. The
// walk along it unwrapped both ends next to each face, and part way the nearer copy of its
// end changed: the walk turned back and left the mesh. It now keeps the segment's direction
// (the shortest way between its ends) from face to face.
TEST(IntersectProperty, AClosedCurveOfThreeNodesRoundAConeApexIsWalked) {
    expectTrimmed(R"({"shellforge": 1, "surfaces": {
          "a": {"type": "cone", "center": [0.040970850873755515, -0.82350813901560671, 0.94815552955203897], "axis": [-0.45819396553867059, 0.63705810990408074, -0.61985099382786168], "radius": [0.76882690810899423, 0.15832942229451388], "height": 2.4652415554746736, "segments": [22, 19]},
          "b": {"type": "cone", "center": [0.26160597602625413, 1.1423239443493185, 1.0345639686162587], "axis": [-0.30017211842846958, -0.8892813566519272, -0.34507298942321246], "radius": [0.45799994654864556, 0], "height": 2.5570489898474085, "segments": [8, 15]}},
         "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})");
}
