// The solver decks of the examples run by a real solver (CalculiX 2.20, the Debian calculix-ccx
// package that scripts/setup installs), unchanged, and its answers compared with the analytic
// ones: the membrane solution of a pressurised open cylinder, beam theory for a cantilevered
// plate, and equilibrium of the platform under hydrostatic pressure and gravity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/fe_nodal_loads.h"
#include "model/analysis.h"
#include "model/fe_assembly.h"
#include "model/model.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

Model example(const std::string& name) {
    return readModelFile((fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples" / (name + ".json")).string());
}

// A fresh folder per run, so a result file of an earlier run is never read.
fs::path freshFolder(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("shellforge_solver_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Writes the model's deck with `shape` elements to DIR/job.inp and runs CalculiX on it; the
// assembled FE model (the numbering the deck has) is returned.
FeModel runCalculix(const Model& model, const Evaluation& ev, ElementShape shape, const fs::path& dir,
                    DeckLoads loads = DeckLoads::Element) {
    ExportSpec spec;
    spec.path = (dir / "job.inp").string();
    spec.elements = shape;
    spec.loads = loads;
    writeExport(model, ev, spec, spec.path, model.name);
    if (std::system("command -v ccx > /dev/null 2>&1") != 0)
        ADD_FAILURE() << "CalculiX (ccx) is not installed: run scripts/setup (it installs calculix-ccx)";
    const std::string command = "cd '" + dir.string() + "' && ccx -i job > ccx.log 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << "ccx failed, see " << (dir / "ccx.log");
    std::ifstream log(dir / "ccx.log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("*ERROR"), std::string::npos) << text.substr(text.find("*ERROR") == std::string::npos ? 0 : text.find("*ERROR"), 400);
    FeMeshMap map;
    FeModel fe = assembleFeMesh(model, ev, {}, shape, model.name, &map);
    resolveAnalysis(model, ev, map, fe, model.name);
    if (loads == DeckLoads::Nodal) lumpLoadsToNodes(fe);
    return fe;
}

// One result block of a .frd file ("DISP", "STRESS"): node -> values, in step order.
struct FrdBlock {
    std::string name;
    std::map<int, std::vector<double>> values;
};

// The nodal result blocks of an ASCII .frd file: a block starts with " -4  NAME", its
// records are " -1" + node (10 columns) + values (12 columns each), " -3" ends it.
std::vector<FrdBlock> readFrd(const fs::path& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << "no result file " << path;
    std::vector<FrdBlock> blocks;
    bool inBlock = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind(" -4", 0) == 0) {
            std::istringstream words(line.substr(3));
            blocks.push_back({});
            words >> blocks.back().name;
            inBlock = true;
        } else if (line.rfind(" -3", 0) == 0) {
            inBlock = false;
        } else if (inBlock && line.rfind(" -1", 0) == 0 && line.size() >= 25) {
            std::vector<double> values;
            for (std::size_t at = 13; at + 12 <= line.size(); at += 12) values.push_back(std::stod(line.substr(at, 12)));
            blocks.back().values[std::stoi(line.substr(3, 10))] = values;
        }
    }
    return blocks;
}

const FrdBlock& block(const std::vector<FrdBlock>& blocks, const std::string& name, int occurrence = 0) {
    for (const FrdBlock& b : blocks)
        if (b.name == name && occurrence-- == 0) return b;
    static const FrdBlock none;
    ADD_FAILURE() << "no " << name << " block in the results";
    return none;
}

std::vector<char> usedNodes(const FeModel& fe) {
    std::vector<char> used(fe.nodes.size(), 0);
    for (const FeElement& e : fe.elements)
        for (int k = 0; k < nodeCount(e.shape); ++k) used[std::size_t(e.nodes[std::size_t(k)])] = 1;
    return used;
}

const char* shapeName(ElementShape s) { return std::string_view(kindName(s)).data(); }

// ---------------------------------------------------------------------------------------------

struct CylinderErrors {
    double radial = 0.0, hoop = 0.0;  // worst relative errors over the nodes checked
    std::size_t nodes = 0;
};

// Radial displacement and hoop stress at every node 1 m or more from the clamped end (the
// bending boundary layer decays as exp(-z / 0.078 m) for R = 1 m, t = 10 mm), against the
// membrane solution of an open cylinder: w = p R^2 / (E t), hoop stress p R / t.
CylinderErrors cylinderErrors(ElementShape shape, DeckLoads loads = DeckLoads::Element) {
    const Model model = example("pressurised_cylinder");
    const Evaluation ev = evaluateModel(model);
    const std::string loadsName(kindName(loads));
    const fs::path dir = freshFolder(std::string("cylinder_") + shapeName(shape) + "_" + loadsName);
    const FeModel fe = runCalculix(model, ev, shape, dir, loads);
    const auto results = readFrd(dir / "job.frd");
    const FrdBlock& disp = block(results, "DISP");
    const FrdBlock& stress = block(results, "STRESS");
    const double E = 2.1e11, t = 0.01, p = 1e5, R = 1.0;
    const double w0 = p * R * R / (E * t), hoop0 = p * R / t;
    CylinderErrors errors;
    const std::vector<char> used = usedNodes(fe);
    for (std::size_t n = 0; n < fe.nodes.size(); ++n) {
        const Vec3& x = fe.nodes[n];
        if (!used[n] || x.z() < 1.0) continue;
        const auto u = disp.values.find(int(n) + 1);
        const auto s = stress.values.find(int(n) + 1);
        if (u == disp.values.end() || s == stress.values.end() || u->second.size() < 3 || s->second.size() < 4) {
            ADD_FAILURE() << "node " << n + 1 << " has no result";
            return errors;
        }
        const double r = std::hypot(x.x(), x.y()), c = x.x() / r, sn = x.y() / r;
        const double w = (u->second[0] * x.x() + u->second[1] * x.y()) / r;
        const auto& sv = s->second;  // sxx, syy, szz, sxy, syz, szx
        const double hoop = sv[0] * sn * sn + sv[1] * c * c - 2.0 * sv[3] * sn * c;
        errors.radial = std::max(errors.radial, std::abs(w / w0 - 1.0));
        errors.hoop = std::max(errors.hoop, std::abs(hoop / hoop0 - 1.0));
        ++errors.nodes;
    }
    std::cout << "pressurised cylinder, " << shapeName(shape) << ", " << loadsName << " loads: " << errors.nodes
              << " nodes checked, worst radial displacement error " << 100 * errors.radial
              << " %, worst hoop stress error " << 100 * errors.hoop << " %\n";
    return errors;
}

TEST(SolverRuns, PressurisedCylinderMatchesTheMembraneSolution) {
    for (ElementShape shape : {ElementShape::Tri6, ElementShape::Quad8}) {
        const CylinderErrors e = cylinderErrors(shape);
        EXPECT_GT(e.nodes, 1000u) << shapeName(shape);
        EXPECT_LT(e.radial, 0.02) << shapeName(shape);
        EXPECT_LT(e.hoop, 0.02) << shapeName(shape);
    }
    // First-order elements are reported, not held to the bound.
    for (ElementShape shape : {ElementShape::Tri3, ElementShape::Quad4}) cylinderErrors(shape);
}

// The same pressure as the nodal forces it is equivalent to (a quad8's corners pull back with
// -1/12 of the element's load): the same answer, within the same bound.
TEST(SolverRuns, PressurisedCylinderWithNodalLoadsMatchesTheMembraneSolution) {
    for (ElementShape shape : {ElementShape::Tri6, ElementShape::Quad8}) {
        const CylinderErrors e = cylinderErrors(shape, DeckLoads::Nodal);
        EXPECT_GT(e.nodes, 1000u) << shapeName(shape);
        EXPECT_LT(e.radial, 0.02) << shapeName(shape);
        EXPECT_LT(e.hoop, 0.02) << shapeName(shape);
    }
}

// Tip deflection of the cantilevered plate (L = 1 m, b = 0.1 m, t = 10 mm, clamped at x = 0, a
// 100 N end load at the tip's middle node) over beam theory P L^3 / (3 E I), at the loaded node.
double cantileverRatio(ElementShape shape) {
    const Model model = example("cantilever_plate");
    const Evaluation ev = evaluateModel(model);
    const fs::path dir = freshFolder(std::string("cantilever_") + shapeName(shape));
    const FeModel fe = runCalculix(model, ev, shape, dir);
    // The blocks are kept: block() returns a reference into them (ASan found the temporary).
    const std::vector<FrdBlock> blocks = readFrd(dir / "job.frd");
    const FrdBlock& disp = block(blocks, "DISP");
    const double E = 2.1e11, b = 0.1, t = 0.01, L = 1.0, P = 100.0;
    const double beam = P * L * L * L / (3.0 * E * b * t * t * t / 12.0);
    EXPECT_EQ(fe.cases.size(), 1u);
    const int loaded = fe.cases.at(0).loads.at(0).forces.at(0).node;
    EXPECT_NEAR(fe.nodes[std::size_t(loaded)].x(), 1.0, 1e-12);
    const auto u = disp.values.find(loaded + 1);
    if (u == disp.values.end()) {
        ADD_FAILURE() << "no displacement at the loaded node";
        return 0.0;
    }
    const double ratio = -u->second.at(2) / beam;
    std::cout << "cantilevered plate, " << shapeName(shape) << ": tip deflection / beam theory = " << ratio << "\n";
    return ratio;
}

TEST(SolverRuns, CantileveredPlateMatchesBeamTheory) {
    for (ElementShape shape : {ElementShape::Tri6, ElementShape::Quad8}) EXPECT_NEAR(cantileverRatio(shape), 1.0, 0.03) << shapeName(shape);
    cantileverRatio(ElementShape::Tri3);  // reported: 3-node shells lock in bending
}

// The total force CalculiX prints for the supported nodes, one per step.
std::vector<Vec3> printedReactions(const fs::path& dat) {
    std::ifstream in(dat);
    std::vector<Vec3> totals;
    for (std::string line; std::getline(in, line);) {
        if (line.find("total force") == std::string::npos) continue;
        std::string values;
        while (std::getline(in, values) && values.find_first_not_of(' ') == std::string::npos) {}
        std::istringstream words(values);
        Vec3 f;
        words >> f.x() >> f.y() >> f.z();
        totals.push_back(f);
    }
    return totals;
}

Vec3 areaVector(const FeModel& fe, const FeElement& e) {
    const auto& x = fe.nodes;
    const auto& n = e.nodes;
    return 0.5 * (x[std::size_t(n[1])] - x[std::size_t(n[0])]).cross(x[std::size_t(n[2])] - x[std::size_t(n[0])]);
}

// The loads of a case that land on supported nodes (3-node elements: a third of an element's
// pressure or weight on each corner). CalculiX prints at a held node the force the elements
// exert there, which leaves these out; the reaction is that force minus them (exact where the
// node is not a knot: checked on a flat plate, 77.0085 N of weight to the last digit printed).
Vec3 loadsOnSupportedNodes(const FeModel& fe, const FeLoadCase& c) {
    std::set<int> held;
    for (const FeSupport& s : fe.supports) held.insert(s.nodes.begin(), s.nodes.end());
    Vec3 sum = Vec3::Zero();
    auto onCorners = [&](const FeElement& e, const Vec3& force) {
        for (int k = 0; k < 3; ++k)
            if (held.count(e.nodes[std::size_t(k)])) sum += force / 3.0;
    };
    for (const FeLoad& load : c.loads) {
        for (const FeElementPressure& p : load.pressures) onCorners(fe.elements[std::size_t(p.element)], p.value * areaVector(fe, fe.elements[std::size_t(p.element)]));
        for (const FeNodalForce& f : load.forces)
            if (held.count(f.node)) sum += f.force;
        if (load.kind != FeLoadKind::Gravity) continue;
        for (const FeElement& e : fe.elements) {
            const FeGroup& g = fe.groups[std::size_t(e.group)];
            const double mass = *fe.materials[std::size_t(*g.material)].density * *g.thickness * areaVector(fe, e).norm();
            onCorners(e, mass * load.acceleration);
        }
    }
    return sum;
}

// The platform's deck run by CalculiX: per load case, |reactions + report's loads| / |loads|.
std::vector<double> platformResiduals(DeckLoads loads) {
    const Model model = example("platform");
    const Evaluation ev = evaluateModel(model);
    const std::string loadsName(kindName(loads));
    const fs::path dir = freshFolder("platform_" + loadsName);
    const FeModel fe = runCalculix(model, ev, ElementShape::Tri3, dir, loads);
    const std::vector<Vec3> printed = printedReactions(dir / "job.dat");
    EXPECT_EQ(printed.size(), fe.cases.size());
    EXPECT_EQ(fe.cases.size(), 2u);
    std::vector<double> residuals;
    for (std::size_t c = 0; c < std::min(printed.size(), fe.cases.size()); ++c) {
        Vec3 applied = Vec3::Zero();
        for (const FeLoad& load : fe.cases[c].loads) applied += load.total;
        const Vec3 reaction = printed[c] - loadsOnSupportedNodes(fe, fe.cases[c]);
        const double residual = (reaction + applied).norm() / applied.norm();
        std::cout << "platform, " << loadsName << " loads, case " << fe.cases[c].name << ": applied "
                  << applied.transpose() << " N, reactions " << reaction.transpose() << " N, residual " << residual
                  << "\n";
        EXPECT_GT(applied.norm(), 1e7);  // buoyancy and weight, not nothing
        residuals.push_back(residual);
    }
    return residuals;
}

// The deck with its loads as nodal forces: CalculiX applies them as given, so the reactions
// balance the report's loads to the solver's precision and the 7 digits it prints (measured:
// 9.2e-8 operating, 2.6e-7 transit).
TEST(SolverRuns, PlatformWithNodalLoadsIsInEquilibrium) {
    const std::vector<double> residuals = platformResiduals(DeckLoads::Nodal);
    ASSERT_EQ(residuals.size(), 2u);
    for (double r : residuals) EXPECT_LT(r, 1e-6);
}

// The deck with element loads (*DLOAD P, GRAV): not 1e-6. CalculiX expands the shells into
// solids before it solves, along normals it averages at the nodes; on the columns' 80 flat
// facets those lean 2.25 degrees off each facet's own, so its solid is cos(2.25 deg) thinner:
// its own mass (*EL PRINT EMAS) of each column is 7.66e-4 below rho t A (1 - cos = 7.7e-4), the
// flat deck's agrees to 1e-8, and over the model it is 3,547,632 kg against 3,548,513 kg (2.5e-4
// less); the buoyancy it applies differs by 2.7e-6 (measured with one load per case). The
// supports are rings round the columns, where the shell is smooth: where plates meet, CalculiX
// ties the expanded nodes into a rigid "knot" and the loads there no longer add up in the
// printed reaction. Measured: 3.4e-5 operating, 4.6e-5 transit; a deck with a wrong sign, a lost
// load or a wrong area is off by 1e-2 or more. (Quad8 decks, whose elements follow the curved
// surface, came out no closer: 3.3e-5, in 8 minutes and 6 GB instead of 26 s.) Hence "loads":
// "nodal" above, for an analyst who checks equilibrium against the report.
TEST(SolverRuns, PlatformWithElementLoadsIsInEquilibriumToTheSolversMass) {
    const std::vector<double> residuals = platformResiduals(DeckLoads::Element);
    ASSERT_EQ(residuals.size(), 2u);
    for (double r : residuals) EXPECT_LT(r, 1e-4);
}

// Another reader of the Nastran deck: Debian's meshio (for /usr/bin/python3) reads the
// platform's quad-dominant second-order BDF with every node, every element of each type and
// every region as its property id (the groups survive the export).
TEST(SolverRuns, MeshioReadsThePlatformBdfWithItsGroups) {
    const Model model = example("platform");
    const Evaluation ev = evaluateModel(model);
    const fs::path dir = freshFolder("platform_bdf");
    ExportSpec spec;
    spec.path = (dir / "platform.bdf").string();
    spec.elements = ElementShape::Quad8;
    writeExport(model, ev, spec, spec.path, model.name);
    std::ofstream(dir / "count.py") << "import sys, collections, meshio\n"
                                       "m = meshio.read(sys.argv[1], file_format='nastran')\n"
                                       "print('points', len(m.points))\n"
                                       "for block, refs in zip(m.cells, m.cell_data['nastran:ref']):\n"
                                       "    for ref, n in sorted(collections.Counter(int(r) for r in refs).items()):\n"
                                       "        print(block.type, ref, n)\n";
    const std::string command = "/usr/bin/python3 '" + (dir / "count.py").string() + "' '" + spec.path + "' > '" +
                                (dir / "meshio.txt").string() + "' 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << "meshio failed (scripts/setup installs python3-meshio), see "
                                               << dir / "meshio.txt";
    const FeModel fe = assembleFeMesh(model, ev, {}, ElementShape::Quad8, model.name);
    std::map<std::pair<std::string, int>, int> expected, read;  // (meshio type, property id) -> elements
    for (const FeElement& e : fe.elements)
        ++expected[{e.shape == ElementShape::Quad8 ? "quad8" : "triangle6", e.group + 1}];
    std::ifstream in(dir / "meshio.txt");
    std::size_t points = 0;
    for (std::string type; in >> type;) {
        if (type == "points") {
            in >> points;
            continue;
        }
        int ref = 0, count = 0;
        in >> ref >> count;
        read[{type, ref}] += count;
    }
    EXPECT_EQ(points, fe.nodes.size());
    EXPECT_EQ(read, expected);
    EXPECT_EQ(expected.size() > fe.groups.size(), true);  // quads and triangles in several groups
}

// The trimmed, extruded and Coons examples' second-order decks as CalculiX reads them: every
// element gets a shell normal and an expansion (the pontoon seam's mid-side nodes once made it
// refuse a deck: "size of estimated shell normal ... is smaller than 1.e-10"). Each region gets
// one material and thickness, a support and a small load, so the deck is complete.
// A pontoon: a Coons tube swept from a closed rectangular section along a seam line, whose
// (u,v) is periodic across the section's closing point.
const char* kPontoon = R"({"shellforge": 1, "name": "pontoon",
  "curves": {
    "aft": {"type": "polyline", "points": [[0, 8, 0], [0, 8, 4], [0, 0, 4], [0, 0, 0], [0, 8, 0]], "segments": 24},
    "fwd": {"type": "polyline", "points": [[20, 8, 0], [20, 8, 4], [20, 0, 4], [20, 0, 0], [20, 8, 0]], "segments": 24},
    "seam": {"type": "line", "points": [[0, 8, 0], [20, 8, 0]], "segments": 10}},
  "surfaces": {"tube": {"type": "coons", "boundary": ["aft", "seam", "fwd", "seam"]}}})";

TEST(SolverRuns, SecondOrderDecksOfTheExamplesAreAccepted) {
    for (const char* name : {"pontoon", "tjoint_coarse", "vessel_nozzle", "deck_boss"}) {
        Model model = std::string(name) == "pontoon" ? parseModel(kPontoon, "pontoon.json") : example(name);
        Evaluation ev = evaluateModel(model);
        model.materials.push_back({"CHECK", 2.1e11, 0.3, 7850.0, std::nullopt});
        for (auto& surface : ev.surfaces)
            for (auto& region : surface.mesh.regions()) {
                region.attributes.material = "CHECK";
                region.attributes.thickness = 0.01;
            }
        const EvaluatedSurface& first = ev.surfaces.front();
        const Vec3 corner = first.mesh.position(*first.mesh.mesh().vertices().begin());
        AnalysisSpec analysis;
        SupportSpec support;
        support.kind = SupportKind::Fixed;
        support.dofs = {true, true, true, true, true, true};
        support.surface = first.name;
        support.near = corner;
        analysis.supports.push_back(support);
        LoadSpec load;
        load.kind = LoadKind::Gravity;
        analysis.cases.push_back({"LOAD1", {load}});
        model.analysis = analysis;
        for (ElementShape shape : {ElementShape::Tri6, ElementShape::Quad8}) {
            SCOPED_TRACE(std::string(name) + " " + shapeName(shape));
            runCalculix(model, ev, shape, freshFolder(std::string("accepted_") + name + "_" + shapeName(shape)));
        }
    }
}

}  // namespace
