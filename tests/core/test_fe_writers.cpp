// Solver decks (issue 13, exports): INP and BDF texts read back field by field, every number
// within its field, meshio reading the BDF, and CalculiX running the INP: a cantilever against
// beam theory, the pressure sign, equilibrium of reactions and loads, independent load cases.
// The programs these tests run (ccx, /usr/bin/python3 with meshio) are installed by
// scripts/setup; a missing one fails the test that needs it, saying which.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/fe_nodal_loads.h"
#include "io/fe_writers.h"

namespace shellforge {

namespace {

namespace fs = std::filesystem;

class FeWritersTest : public ::testing::Test {
protected:
    void SetUp() override {
        static std::atomic<int> counter{0};
        dir_ = fs::temp_directory_path() / ("shellforge_test_fe_" + std::to_string(::getpid()) +
                                            "_" + std::to_string(counter++));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        if (!HasFailure() && !std::getenv("SHELLFORGE_KEEP_DECKS"))
            fs::remove_all(dir_, ec);  // kept on failure, for a look
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    fs::path dir_;
};

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> result;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) result.push_back(line);
    return result;
}

std::string trim(std::string s) {
    while (!s.empty() && s.front() == ' ') s.erase(0, 1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
    return s;
}

// Exact decimal-to-double, also for denormals and Nastran's "1.E-300"; NaN for no number.
double number(std::string s) {
    s = trim(s);
    double value = std::numeric_limits<double>::quiet_NaN();
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || ptr != s.data() + s.size())
        return std::numeric_limits<double>::quiet_NaN();
    return value;
}

int integer(const std::string& s) {
    const double v = number(s);
    EXPECT_TRUE(std::isfinite(v) && v == std::floor(v)) << "not an integer: \"" << s << "\"";
    return static_cast<int>(v);
}

std::vector<std::string> splitCommas(const std::string& line) {
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(trim(field));
    return fields;
}

bool commandExists(const std::string& command) {
    return std::system(("command -v " + command + " >/dev/null 2>&1").c_str()) == 0;
}

// ---------------------------------------------------------------------------------------------
// Models built by hand

// A flat rectangular plate [0, length] x [0, width] in the xy plane, normal +z (corners
// counter-clockwise seen from +z), nx x ny cells, each a Quad4 or Quad8 or split along its
// diagonal into two Tri3 or Tri6. One group, steel-like material.
struct Plate {
    FeModel model;
    double length = 1.0, width = 0.1, thickness = 0.01;
    double youngsModulus = 2.1e11;
    std::vector<int> rootNodes, tipNodes;         // x = 0, x = length
    std::map<std::pair<int, int>, int> gridNode;  // (i, j) on the fine grid -> node
};

bool quadratic(ElementShape s) { return s == ElementShape::Tri6 || s == ElementShape::Quad8; }

Plate makePlate(ElementShape shape, int nx, int ny, bool flipNormals = false) {
    Plate plate;
    FeModel& m = plate.model;
    m.title = "plate";
    const int step = quadratic(shape) ? 2 : 1;
    const int gx = nx * step, gy = ny * step;
    // Nodes of the fine grid that some element uses (Quad8 leaves the cell centres out).
    auto node = [&](int i, int j) {
        auto [it, inserted] = plate.gridNode.try_emplace({i, j}, static_cast<int>(m.nodes.size()));
        if (inserted) m.nodes.push_back(Vec3(plate.length * i / gx, plate.width * j / gy, 0.0));
        return it->second;
    };
    for (int cx = 0; cx < nx; ++cx) {
        for (int cy = 0; cy < ny; ++cy) {
            const int i = cx * step, j = cy * step, s = step, h = step / 2;
            auto add = [&](ElementShape sh, std::vector<int> nodes) {
                FeElement e;
                e.shape = sh;
                if (flipNormals) {  // reverse the corner order, keep each mid-side on its edge
                    const int c = cornerCount(sh);
                    std::reverse(nodes.begin(), nodes.begin() + c);
                    if (quadratic(sh)) std::reverse(nodes.begin() + c, nodes.end() - 1);
                }
                std::copy(nodes.begin(), nodes.end(), e.nodes.begin());
                m.elements.push_back(e);
            };
            switch (shape) {
                case ElementShape::Quad4:
                    add(shape, {node(i, j), node(i + s, j), node(i + s, j + s), node(i, j + s)});
                    break;
                case ElementShape::Quad8:
                    add(shape,
                        {node(i, j), node(i + s, j), node(i + s, j + s), node(i, j + s),
                         node(i + h, j), node(i + s, j + h), node(i + h, j + s), node(i, j + h)});
                    break;
                case ElementShape::Tri3:
                    add(shape, {node(i, j), node(i + s, j), node(i + s, j + s)});
                    add(shape, {node(i, j), node(i + s, j + s), node(i, j + s)});
                    break;
                case ElementShape::Tri6:
                    add(shape, {node(i, j), node(i + s, j), node(i + s, j + s), node(i + h, j),
                                node(i + s, j + h), node(i + h, j + h)});
                    add(shape, {node(i, j), node(i + s, j + s), node(i, j + s), node(i + h, j + h),
                                node(i + h, j + s), node(i, j + h)});
                    break;
            }
        }
    }
    m.groups = {FeGroup{"plate", 0, plate.thickness, 0.0}};
    m.materials = {FeMaterial{"steel", plate.youngsModulus, 0.0, 7850.0, 235e6}};
    for (int j = 0; j <= gy; ++j) {
        if (plate.gridNode.count({0, j})) plate.rootNodes.push_back(plate.gridNode.at({0, j}));
        if (plate.gridNode.count({gx, j})) plate.tipNodes.push_back(plate.gridNode.at({gx, j}));
    }
    std::sort(plate.rootNodes.begin(), plate.rootNodes.end());
    return plate;
}

void clampRoot(Plate& plate) {
    FeSupport clamp{"CLAMP", plate.rootNodes, {}};
    clamp.dofs.fill(true);
    plate.model.supports.push_back(clamp);
}

// Total `force` spread over the tip edge as consistent nodal loads: 1/2, 1/2 per linear edge,
// 1/6, 2/3, 1/6 per quadratic one (tipNodes run along the edge, corners at even positions on
// a quadratic edge).
FeLoad tipForce(const Plate& plate, ElementShape shape, const Vec3& force) {
    FeLoad load;
    load.kind = FeLoadKind::Force;
    const size_t edges =
        quadratic(shape) ? (plate.tipNodes.size() - 1) / 2 : plate.tipNodes.size() - 1;
    std::vector<double> share(plate.tipNodes.size(), 0.0);
    for (size_t e = 0; e < edges; ++e) {
        if (quadratic(shape)) {
            share[2 * e] += 1.0 / 6.0;
            share[2 * e + 1] += 2.0 / 3.0;
            share[2 * e + 2] += 1.0 / 6.0;
        } else {
            share[e] += 0.5;
            share[e + 1] += 0.5;
        }
    }
    for (size_t k = 0; k < plate.tipNodes.size(); ++k)
        load.forces.push_back(FeNodalForce{plate.tipNodes[k], Vec3(force * (share[k] / edges))});
    load.total = force;
    return load;
}

FeLoad uniformPressure(const FeModel& model, double value) {
    FeLoad load;
    load.kind = FeLoadKind::Pressure;
    for (size_t e = 0; e < model.elements.size(); ++e)
        load.pressures.push_back(FeElementPressure{static_cast<int>(e), value});
    return load;
}

// A model of every shape: four plates side by side (Quad8, Tri6, Quad4, Tri3), one group each,
// two materials, an offset, three supports and two load cases of every kind.
FeModel mixedModel(bool withOffset = true) {
    FeModel m;
    m.title = "mixed shapes";
    m.materials = {FeMaterial{"steel S235", 2.1e11, 0.3, 7850.0, 235e6},
                   FeMaterial{"aluminium", 7.0e10, 0.33, 2700.0, std::nullopt}};
    const ElementShape shapes[] = {ElementShape::Quad8, ElementShape::Tri6, ElementShape::Quad4,
                                   ElementShape::Tri3};
    std::vector<std::vector<int>> roots, tips;
    for (int k = 0; k < 4; ++k) {
        Plate p = makePlate(shapes[k], 3, 2);
        const int base = static_cast<int>(m.nodes.size());
        for (const Vec3& x : p.model.nodes) m.nodes.push_back(x + Vec3(0, 0.25 * k, 0.01 * k));
        for (FeElement e : p.model.elements) {
            for (int n = 0; n < nodeCount(e.shape); ++n) e.nodes[static_cast<size_t>(n)] += base;
            e.group = k;
            m.elements.push_back(e);
        }
        roots.emplace_back();
        for (int n : p.rootNodes) roots.back().push_back(n + base);
        tips.emplace_back();
        for (int n : p.tipNodes) tips.back().push_back(n + base);
        std::sort(tips.back().begin(), tips.back().end());
        m.groups.push_back(FeGroup{"panel " + std::to_string(k) + (k == 1 ? " (web)" : ""), k % 2,
                                   0.004 + 0.001 * k, withOffset && k == 2 ? 0.0025 : 0.0});
    }
    m.supports.push_back(FeSupport{"CLAMP", roots[0], {true, true, true, true, true, true}});
    std::vector<int> pinned;
    for (int k = 1; k < 4; ++k)
        pinned.insert(pinned.end(), roots[static_cast<size_t>(k)].begin(),
                      roots[static_cast<size_t>(k)].end());
    m.supports.push_back(FeSupport{"PIN", pinned, {true, true, true, false, false, false}});
    m.supports.push_back(FeSupport{"roll-3", tips[3], {false, false, true, false, true, false}});

    FeLoad pressure{FeLoadKind::Pressure, {}, {}, Vec3::Zero(), Vec3::Zero()};
    FeLoad hydrostatic{FeLoadKind::Hydrostatic, {}, {}, Vec3::Zero(), Vec3::Zero()};
    for (size_t e = 0; e < m.elements.size(); ++e) {
        const int g = m.elements[e].group;
        if (g == 0) pressure.pressures.push_back(FeElementPressure{static_cast<int>(e), 1500.0});
        if (g == 1 || g == 0)
            hydrostatic.pressures.push_back(
                FeElementPressure{static_cast<int>(e), 100.0 * static_cast<double>(e) - 250.0});
    }
    FeLoad force{FeLoadKind::Force, {}, {}, Vec3::Zero(), Vec3::Zero()};
    force.forces = {FeNodalForce{tips[0][0], Vec3(1, -2, 3)},
                    FeNodalForce{tips[2][1], Vec3(0, 0, -40.5)},
                    FeNodalForce{tips[0][0], Vec3(0.5, 0, 0)}};  // two on one node: they add
    FeLoad weight{FeLoadKind::Gravity, {}, {}, Vec3(0, 0, -9.81), Vec3::Zero()};
    m.cases.push_back(FeLoadCase{"CASE A", {pressure, force, weight}});
    m.cases.push_back(FeLoadCase{"sea state", {hydrostatic, pressure}});
    return m;
}

// A case summed per element, node and acceleration: what any deck must reproduce.
struct Summed {
    std::map<int, double> pressure;  // 1-based element -> value along the normal
    std::map<int, Vec3> force;       // 1-based node
    Vec3 gravity = Vec3::Zero();
};

Summed sum(const FeLoadCase& c) {
    Summed out;
    for (const FeLoad& load : c.loads) {
        for (const FeElementPressure& p : load.pressures) out.pressure[p.element + 1] += p.value;
        for (const FeNodalForce& f : load.forces) {
            auto [it, inserted] = out.force.try_emplace(f.node + 1, Vec3::Zero());
            it->second += f.force;
        }
        if (load.kind == FeLoadKind::Gravity) out.gravity += load.acceleration;
    }
    return out;
}

void expectSameSums(const Summed& expected, const Summed& read, const std::string& where) {
    ASSERT_EQ(expected.pressure.size(), read.pressure.size()) << where;
    for (const auto& [e, p] : expected.pressure)
        EXPECT_NEAR(read.pressure.at(e), p, 1e-12 * std::abs(p)) << where << " element " << e;
    ASSERT_EQ(expected.force.size(), read.force.size()) << where;
    for (const auto& [n, f] : expected.force)
        EXPECT_LE((read.force.at(n) - f).norm(), 1e-12 * f.norm()) << where << " node " << n;
    EXPECT_LE((read.gravity - expected.gravity).norm(), 1e-12 * expected.gravity.norm()) << where;
}

// ---------------------------------------------------------------------------------------------
// INP read back

struct InpDeck {
    struct Element {
        std::string type, elset;
        std::vector<int> nodes;
    };
    struct Section {
        std::string material;
        double offset = 0.0, thickness = 0.0;
    };
    struct Material {
        double e = 0.0, nu = 0.0;
        std::optional<double> rho;
        bool placeholder = false;
    };
    struct Step {
        std::map<int, double> pressure;
        std::map<std::string, Vec3> gravity;  // elset -> acceleration
        std::map<int, Vec3> force;
        std::vector<std::string> output;  // keyword lines and their variables
        bool newDload = false, newCload = false;
    };
    std::map<int, Vec3> nodes;
    std::map<int, Element> elements;
    std::map<std::string, std::vector<int>> nsets;
    std::map<std::string, Section> sections;
    std::map<std::string, Material> materials;
    std::map<std::string, std::array<bool, 6>> boundary;  // nset -> held dofs
    std::vector<Step> steps;
    std::vector<std::string> problems;  // fields over 20 characters, unknown lines
};

// "*KEY, A=B, C" -> KEY and {A: B, C: ""}.
std::string keyword(const std::string& line, std::map<std::string, std::string>& params) {
    std::vector<std::string> parts = splitCommas(line.substr(1));
    for (size_t k = 1; k < parts.size(); ++k) {
        const size_t eq = parts[k].find('=');
        params[parts[k].substr(0, eq)] = eq == std::string::npos ? "" : parts[k].substr(eq + 1);
    }
    return parts.empty() ? "" : parts[0];
}

void inpDataLine(InpDeck& deck, const std::string& key,
                 const std::map<std::string, std::string>& params,
                 const std::vector<std::string>& f, std::string& material) {
    auto param = [&](const std::string& name) {
        return params.count(name) ? params.at(name) : std::string();
    };
    InpDeck::Step* step = deck.steps.empty() ? nullptr : &deck.steps.back();
    if (key == "NODE" && f.size() == 4) {
        deck.nodes[integer(f[0])] = Vec3(number(f[1]), number(f[2]), number(f[3]));
    } else if (key == "ELEMENT") {
        InpDeck::Element e{param("TYPE"), param("ELSET"), {}};
        for (size_t k = 1; k < f.size(); ++k) e.nodes.push_back(integer(f[k]));
        deck.elements[integer(f[0])] = e;
    } else if (key == "NSET" && params.count("GENERATE")) {
        for (int n = integer(f[0]); n <= integer(f[1]); n += integer(f[2]))
            deck.nsets[param("NSET")].push_back(n);
    } else if (key == "NSET") {
        for (const std::string& n : f) deck.nsets[param("NSET")].push_back(integer(n));
    } else if (key == "SHELL SECTION") {
        deck.sections[param("ELSET")] =
            InpDeck::Section{param("MATERIAL"),
                             params.count("OFFSET") ? number(param("OFFSET")) : 0.0, number(f[0])};
    } else if (key == "ELASTIC") {
        deck.materials[material].e = number(f[0]);
        deck.materials[material].nu = number(f[1]);
    } else if (key == "DENSITY") {
        deck.materials[material].rho = number(f[0]);
    } else if (key == "BOUNDARY") {
        for (int d = integer(f[1]); d <= integer(f[2]); ++d)
            deck.boundary[f[0]][static_cast<size_t>(d - 1)] = true;
    } else if (key == "DLOAD" && step && f.size() == 3 && f[1] == "P") {
        step->pressure[integer(f[0])] += number(f[2]);
    } else if (key == "DLOAD" && step && f.size() == 6 && f[1] == "GRAV") {
        step->gravity[f[0]] = number(f[2]) * Vec3(number(f[3]), number(f[4]), number(f[5]));
    } else if (key == "CLOAD" && step && f.size() == 3) {
        auto [it, inserted] = step->force.try_emplace(integer(f[0]), Vec3::Zero());
        it->second[integer(f[1]) - 1] += number(f[2]);
    } else if ((key == "NODE PRINT" || key == "NODE FILE" || key == "EL FILE") && step) {
        step->output.back() += " " + f[0];
    } else {
        deck.problems.push_back("unexpected data line under *" + key);
    }
}

InpDeck readInp(const std::string& text) {
    InpDeck deck;
    std::string key, material;
    std::map<std::string, std::string> params;
    for (const std::string& l : lines(text)) {
        if (l.rfind("**", 0) == 0) {
            if (l == "** material properties to be defined by the analyst")
                deck.materials[material].placeholder = true;
            continue;
        }
        if (l.rfind("*", 0) == 0) {
            params.clear();
            key = keyword(l, params);
            if (key == "MATERIAL") deck.materials[material = params["NAME"]];
            if (key == "STEP") deck.steps.emplace_back();
            if (key == "DLOAD" && !deck.steps.empty())
                deck.steps.back().newDload = params["OP"] == "NEW";
            if (key == "CLOAD" && !deck.steps.empty())
                deck.steps.back().newCload = params["OP"] == "NEW";
            if ((key == "NODE PRINT" || key == "NODE FILE" || key == "EL FILE") &&
                !deck.steps.empty())
                deck.steps.back().output.push_back(l);
            continue;
        }
        if (key == "HEADING") continue;  // the title: text, not fields
        const std::vector<std::string> f = splitCommas(l);
        for (const std::string& field : f) {
            if (field.size() > 20)
                deck.problems.push_back("field over 20 characters: \"" + field + "\" in " + l);
        }
        inpDataLine(deck, key, params, f, material);
    }
    return deck;
}

// ---------------------------------------------------------------------------------------------
// BDF read back: fixed columns, field 1 the name (a trailing * for large field), then 8 fields
// of 8 or 4 of 16 characters, a continuation marker in columns 73-80 that the next line repeats.

struct BdfCard {
    std::string name;                 // without the *
    std::vector<std::string> fields;  // trimmed, blanks kept
    bool large = false;
};

struct BdfDeck {
    std::vector<std::string> caseControl;
    std::vector<BdfCard> cards;
    std::vector<std::string> problems;
};

void bdfFields(const std::string& l, size_t width, BdfCard& card,
               std::vector<std::string>& problems) {
    for (size_t at = 8; at < 72 && at < l.size(); at += width) {
        const std::string field = trim(l.substr(at, width));
        if (field.find(' ') != std::string::npos)
            problems.push_back("misaligned field \"" + field + "\" in " + l);
        card.fields.push_back(field);
    }
    while (card.fields.size() % (64 / width) != 0) card.fields.push_back("");  // short line: blanks
}

BdfDeck readBdf(const std::string& text) {
    BdfDeck deck;
    bool bulk = false;
    std::string pendingMarker;
    for (const std::string& l : lines(text)) {
        if (l.rfind("$", 0) == 0) continue;
        if (l.size() > 80) deck.problems.push_back("line over 80 characters: " + l);
        if (!bulk) {
            if (l == "BEGIN BULK")
                bulk = true;
            else
                deck.caseControl.push_back(trim(l));
            continue;
        }
        if (l == "ENDDATA") break;
        const std::string head = trim(l.substr(0, std::min<size_t>(8, l.size())));
        const bool continuation = !l.empty() && (l[0] == '+' || l[0] == '*');
        if (continuation) {
            if (deck.cards.empty() || head != pendingMarker)
                deck.problems.push_back("stray continuation: " + l);
            if (deck.cards.empty()) continue;
        } else {
            if (!pendingMarker.empty())
                deck.problems.push_back("continuation " + pendingMarker + " missing");
            BdfCard card;
            card.large = !head.empty() && head.back() == '*';
            card.name = card.large ? head.substr(0, head.size() - 1) : head;
            deck.cards.push_back(card);
        }
        BdfCard& card = deck.cards.back();
        bdfFields(l, card.large ? 16 : 8, card, deck.problems);
        pendingMarker = l.size() > 72 ? trim(l.substr(72)) : "";
    }
    for (BdfCard& card : deck.cards) {
        while (!card.fields.empty() && card.fields.back().empty()) card.fields.pop_back();
    }
    return deck;
}

// A Nastran real: has a decimal point (an integer in a real field is an error to Nastran).
double real(const std::string& field) {
    EXPECT_NE(field.find('.'), std::string::npos) << "real without a decimal point: " << field;
    return number(field);
}

std::string joined(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items) out += s + "\n";
    return out;
}

const char* inpType(ElementShape s) {
    switch (s) {
        case ElementShape::Tri3:
            return "S3";
        case ElementShape::Tri6:
            return "S6";
        case ElementShape::Quad4:
            return "S4";
        case ElementShape::Quad8:
            return "S8R";
    }
    return "?";
}

const char* bdfType(ElementShape s) {
    switch (s) {
        case ElementShape::Tri3:
            return "CTRIA3";
        case ElementShape::Tri6:
            return "CTRIA6";
        case ElementShape::Quad4:
            return "CQUAD4";
        case ElementShape::Quad8:
            return "CQUAD8";
    }
    return "?";
}

std::vector<int> oneBased(std::vector<int> nodes) {
    for (int& n : nodes) ++n;
    return nodes;
}

std::vector<int> elementNodes(const FeElement& e) {
    return oneBased(std::vector<int>(e.nodes.begin(), e.nodes.begin() + nodeCount(e.shape)));
}

TEST_F(FeWritersTest, InpReadsBackNodesElementsSetsSupportsAndLoads) {
    const FeModel m = mixedModel();
    writeFeModel(path("m.inp"), m);
    const InpDeck d = readInp(readText(path("m.inp")));
    EXPECT_TRUE(d.problems.empty()) << joined(d.problems);

    ASSERT_EQ(d.nodes.size(), m.nodes.size());
    for (size_t i = 0; i < m.nodes.size(); ++i)
        EXPECT_EQ(d.nodes.at(static_cast<int>(i + 1)), m.nodes[i]) << i;

    ASSERT_EQ(d.elements.size(), m.elements.size());
    std::map<int, std::string> elsetOf;
    for (size_t e = 0; e < m.elements.size(); ++e) {
        const InpDeck::Element& read = d.elements.at(static_cast<int>(e + 1));
        EXPECT_EQ(read.type, inpType(m.elements[e].shape)) << e;
        EXPECT_EQ(read.nodes, elementNodes(m.elements[e])) << e;
        auto [it, inserted] = elsetOf.try_emplace(m.elements[e].group, read.elset);
        EXPECT_EQ(it->second, read.elset) << "element " << e << " is not in its group's set";
    }
    ASSERT_EQ(elsetOf.size(), m.groups.size());
    EXPECT_EQ(elsetOf.at(1), "panel_1__web_");  // a valid Abaqus label made of the name
    for (size_t g = 0; g < m.groups.size(); ++g) {
        const FeGroup& group = m.groups[g];
        const InpDeck::Section& section = d.sections.at(elsetOf.at(static_cast<int>(g)));
        EXPECT_EQ(section.thickness, *group.thickness);
        EXPECT_NEAR(section.offset * *group.thickness, group.offset, 1e-15);
        const InpDeck::Material& material = d.materials.at(section.material);
        const FeMaterial& expected = m.materials[static_cast<size_t>(*group.material)];
        EXPECT_EQ(material.e, expected.youngsModulus);
        EXPECT_EQ(material.nu, expected.poissonRatio);
        EXPECT_EQ(material.rho, expected.density);
        EXPECT_FALSE(material.placeholder);
    }

    const std::vector<std::string> labels{"CLAMP", "PIN", "roll_3"};
    EXPECT_EQ(d.boundary.size(), m.supports.size());
    std::set<int> supported;
    for (size_t s = 0; s < m.supports.size(); ++s) {
        EXPECT_EQ(d.nsets.at(labels[s]), oneBased(m.supports[s].nodes)) << labels[s];
        EXPECT_EQ(d.boundary.at(labels[s]), m.supports[s].dofs) << labels[s];
        for (int n : m.supports[s].nodes) supported.insert(n + 1);
    }
    EXPECT_EQ(d.nsets.at("SF_SUPPORTED"), std::vector<int>(supported.begin(), supported.end()));

    ASSERT_EQ(d.steps.size(), m.cases.size());
    for (size_t k = 0; k < m.cases.size(); ++k) {
        const InpDeck::Step& step = d.steps[k];
        EXPECT_TRUE(step.newDload && step.newCload) << "step " << k << " would inherit loads";
        Summed read{step.pressure, step.force, Vec3::Zero()};
        const Summed expected = sum(m.cases[k]);
        if (expected.gravity.norm() > 0) {
            ASSERT_EQ(step.gravity.size(), m.groups.size());  // every group has a density
            for (const auto& [elset, a] : step.gravity)
                EXPECT_LE((a - expected.gravity).norm(), 1e-12) << elset;
            read.gravity = step.gravity.begin()->second;
        } else {
            EXPECT_TRUE(step.gravity.empty());
        }
        expectSameSums(expected, read, "step " + std::to_string(k + 1));
        EXPECT_EQ(step.output, (std::vector<std::string>{
                                   "*NODE PRINT, NSET=SF_SUPPORTED, TOTALS=YES RF",
                                   "*NODE PRINT, NSET=SF_ALL U", "*NODE FILE, OUTPUT=2D U", "*EL FILE, OUTPUT=2D S"}));
    }
}

// Without an analysis: the mesh, its sets and sections, no *STEP, no *BOUNDARY; element
// numbers are the triangle numbers even when groups interleave.
TEST_F(FeWritersTest, InpWithoutAnalysisIsTheMesh) {
    IndexedMesh mesh;
    mesh.nodes = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 2, 3}, {0, 1, 3}};
    mesh.triangleGroup = {1, 0, 1, 0};
    mesh.groups = {MeshGroup{"a", std::string("steel"), 0.01},
                   MeshGroup{"b", std::nullopt, std::nullopt}};
    const FeModel m = feModelFromMesh(mesh, "mesh only");
    ASSERT_FALSE(m.hasAnalysis());
    const std::string text = inpDeckText(m);
    const InpDeck d = readInp(text);
    EXPECT_TRUE(d.problems.empty()) << joined(d.problems);
    EXPECT_TRUE(d.steps.empty());
    EXPECT_TRUE(d.boundary.empty());
    for (int t = 0; t < 4; ++t) {
        EXPECT_EQ(d.elements.at(t + 1).elset, t % 2 ? "a" : "b");
        EXPECT_EQ(d.elements.at(t + 1).nodes,
                  oneBased({mesh.triangles[static_cast<size_t>(t)].begin(),
                            mesh.triangles[static_cast<size_t>(t)].end()}));
    }
    ASSERT_EQ(d.sections.size(), 1u);  // only "a" has a thickness
    EXPECT_EQ(d.sections.at("a").material, "steel");
    EXPECT_TRUE(d.materials.at("steel").placeholder);
    EXPECT_NE(text.find("*ELEMENT, TYPE=S3, ELSET=a\n2, 1, 3, 4\n4, 1, 2, 4\n"), std::string::npos)
        << text;
}

// Subcase -> LOAD set id, from the case control.
std::map<int, int> subcaseLoads(const BdfDeck& d) {
    std::map<int, int> loads;
    int subcase = 0;
    for (const std::string& l : d.caseControl) {
        if (l.rfind("SUBCASE ", 0) == 0) subcase = integer(l.substr(8));
        if (l.rfind("LOAD = ", 0) == 0) loads[subcase] = integer(l.substr(7));
    }
    return loads;
}

// The loads of LOAD set `id`, summed by element, node and acceleration.
Summed bdfCaseLoads(const BdfDeck& d, int id) {
    std::map<int, double> scale;  // load set -> scale
    for (const BdfCard& c : d.cards) {
        if (c.name != "LOAD" || integer(c.fields[0]) != id) continue;
        for (size_t k = 2; k + 1 < c.fields.size(); k += 2)
            scale[integer(c.fields[k + 1])] += real(c.fields[1]) * real(c.fields[k]);
    }
    Summed out;
    for (const BdfCard& c : d.cards) {
        if (c.name != "PLOAD4" && c.name != "FORCE" && c.name != "GRAV") continue;
        const auto it = scale.find(integer(c.fields[0]));
        if (it == scale.end()) continue;
        if (c.name == "PLOAD4")
            out.pressure[integer(c.fields[1])] += it->second * real(c.fields[2]);
        if (c.name == "FORCE") {
            auto [f, inserted] = out.force.try_emplace(integer(c.fields[1]), Vec3::Zero());
            EXPECT_EQ(c.fields[2], "");  // global axes
            f->second += it->second * real(c.fields[3]) *
                         Vec3(real(c.fields[4]), real(c.fields[5]), real(c.fields[6]));
        }
        if (c.name == "GRAV")
            out.gravity += it->second * real(c.fields[2]) *
                           Vec3(real(c.fields[3]), real(c.fields[4]), real(c.fields[5]));
    }
    return out;
}

TEST_F(FeWritersTest, BdfReadsBackNodesElementsPropertiesSupportsAndLoads) {
    const FeModel m = mixedModel();
    writeFeModel(path("m.bdf"), m);
    const BdfDeck d = readBdf(readText(path("m.bdf")));
    EXPECT_TRUE(d.problems.empty()) << joined(d.problems);
    for (const char* line :
         {"SOL 101", "CEND", "SPC = 1", "DISPLACEMENT = ALL", "STRESS = ALL", "SPCFORCES = ALL"})
        EXPECT_NE(std::find(d.caseControl.begin(), d.caseControl.end(), line), d.caseControl.end())
            << line;

    std::map<int, Vec3> grids;
    std::map<int, const BdfCard*> elements, pshells, mat1s;
    std::vector<const BdfCard*> spc1s;
    for (const BdfCard& c : d.cards) {
        if (c.name == "GRID")
            grids[integer(c.fields[0])] =
                Vec3(real(c.fields[2]), real(c.fields[3]), real(c.fields[4]));
        if (c.name.rfind("CTRIA", 0) == 0 || c.name.rfind("CQUAD", 0) == 0)
            elements[integer(c.fields[0])] = &c;
        if (c.name == "PSHELL") pshells[integer(c.fields[0])] = &c;
        if (c.name == "MAT1") mat1s[integer(c.fields[0])] = &c;
        if (c.name == "SPC1") spc1s.push_back(&c);
    }
    ASSERT_EQ(grids.size(), m.nodes.size());
    for (size_t i = 0; i < m.nodes.size(); ++i)
        EXPECT_LE((grids.at(static_cast<int>(i + 1)) - m.nodes[i]).norm(), 1e-14) << i;
    ASSERT_EQ(elements.size(), m.elements.size());
    for (size_t e = 0; e < m.elements.size(); ++e) {
        const FeElement& element = m.elements[e];
        const BdfCard& c = *elements.at(static_cast<int>(e + 1));
        EXPECT_EQ(c.name, bdfType(element.shape));
        EXPECT_EQ(integer(c.fields[1]), element.group + 1);  // the group survives as property id
        std::vector<int> nodes;
        for (int n = 0; n < nodeCount(element.shape); ++n)
            nodes.push_back(integer(c.fields[static_cast<size_t>(2 + n)]));
        EXPECT_EQ(nodes, elementNodes(element)) << e;
        // ZOFFS: after THETA (and T1..T4 on CQUAD8); from the grid points to the mid-surface.
        const size_t zoffs = 2 + static_cast<size_t>(nodeCount(element.shape)) +
                             (element.shape == ElementShape::Quad8 ? 5 : 1);
        const double offset = m.groups[static_cast<size_t>(element.group)].offset;
        if (offset != 0.0) {
            ASSERT_GT(c.fields.size(), zoffs);
            EXPECT_EQ(real(c.fields[zoffs]), -offset);
        } else {
            EXPECT_LE(c.fields.size(), zoffs) << "no ZOFFS without an offset";
        }
    }
    ASSERT_EQ(pshells.size(), m.groups.size());
    for (size_t g = 0; g < m.groups.size(); ++g) {
        const BdfCard& c = *pshells.at(static_cast<int>(g + 1));
        const std::string mid = std::to_string(*m.groups[g].material + 1);
        EXPECT_EQ(c.fields[1], mid);
        EXPECT_EQ(real(c.fields[2]), *m.groups[g].thickness);
        EXPECT_EQ(c.fields[3], mid);  // bending
        EXPECT_EQ(c.fields[5], mid);  // transverse shear
    }
    ASSERT_EQ(mat1s.size(), m.materials.size());
    for (size_t i = 0; i < m.materials.size(); ++i) {
        const BdfCard& c = *mat1s.at(static_cast<int>(i + 1));
        EXPECT_EQ(real(c.fields[1]), m.materials[i].youngsModulus);
        EXPECT_EQ(c.fields[2], "");  // G from E and NU
        EXPECT_EQ(real(c.fields[3]), m.materials[i].poissonRatio);
        EXPECT_EQ(real(c.fields[4]), *m.materials[i].density);
    }
    ASSERT_EQ(spc1s.size(), m.supports.size());
    for (size_t s = 0; s < m.supports.size(); ++s) {
        const BdfCard& c = *spc1s[s];
        EXPECT_EQ(c.fields[0], "1");
        std::string dofs;
        for (int k = 0; k < 6; ++k) {
            if (m.supports[s].dofs[static_cast<size_t>(k)]) dofs += static_cast<char>('1' + k);
        }
        EXPECT_EQ(c.fields[1], dofs);
        std::vector<int> nodes;
        for (size_t k = 2; k < c.fields.size(); ++k) nodes.push_back(integer(c.fields[k]));
        EXPECT_EQ(nodes, oneBased(m.supports[s].nodes));
    }
    const std::map<int, int> loads = subcaseLoads(d);
    ASSERT_EQ(loads.size(), m.cases.size());
    for (size_t k = 0; k < m.cases.size(); ++k)
        expectSameSums(sum(m.cases[k]), bdfCaseLoads(d, loads.at(static_cast<int>(k + 1))),
                       "subcase " + std::to_string(k + 1));
}

// The numbers that broke decks before: each fits its field and reads back within rounding.
FeModel extremeModel() {
    FeModel m;
    m.title = "extreme numbers";
    m.nodes = {
        Vec3(1e-300, -1e15, 12345678.123456789), Vec3(-1.2246467991473532e-16, 1.0 / 3.0, 1e-300),
        Vec3(12345678.123456789, -1.2246467991473532e-16, -1e15), Vec3(-1.0 / 7.0, 2.0, 0.0)};
    FeElement quad;
    quad.shape = ElementShape::Quad4;
    quad.nodes = {0, 1, 2, 3};
    m.elements = {quad};
    m.materials = {FeMaterial{"m", 2.0999999999999998e11, 1.0 / 3.0, 7850.123456789012, 2.35e8}};
    m.groups = {FeGroup{"g", 0, 0.0123456789012345678, -0.0123456789012345678 / 3.0}};
    m.supports = {FeSupport{"S", {0, 3}, {true, true, true, true, true, true}}};
    FeLoad force{FeLoadKind::Force, {}, {}, Vec3::Zero(), Vec3::Zero()};
    force.forces = {FeNodalForce{2, Vec3(12345678.123456789, -1e15, -1.2246467991473532e-16)}};
    FeLoad pressure{FeLoadKind::Pressure,
                    {FeElementPressure{0, -1.2246467991473532e-16}},
                    {},
                    Vec3::Zero(),
                    Vec3::Zero()};
    FeLoad weight{FeLoadKind::Gravity, {}, {}, Vec3(1e-300, -1.0 / 7.0, -9.80665), Vec3::Zero()};
    m.cases = {FeLoadCase{"C", {force, pressure, weight}}};
    return m;
}

void expectClose(double read, double written, double relative, const std::string& what) {
    EXPECT_LE(std::abs(read - written), relative * std::abs(written))
        << what << ": wrote " << written << ", read " << read;
}

TEST_F(FeWritersTest, InpNumbersFitTwentyCharactersAndReadBack) {
    const FeModel m = extremeModel();
    writeFeModel(path("m.inp"), m);
    const InpDeck d = readInp(readText(path("m.inp")));
    EXPECT_TRUE(d.problems.empty()) << joined(d.problems);  // every field <= 20 characters
    ASSERT_EQ(d.nodes.size(), m.nodes.size());
    for (size_t i = 0; i < m.nodes.size(); ++i) {
        for (int k = 0; k < 3; ++k)
            expectClose(d.nodes.at(static_cast<int>(i + 1))[k], m.nodes[i][k], 1e-13,
                        "node coordinate");
    }
    const InpDeck::Section& section = d.sections.at("g");
    expectClose(section.thickness, *m.groups[0].thickness, 1e-15, "thickness");
    expectClose(section.offset * section.thickness, m.groups[0].offset, 1e-14, "offset");
    expectClose(d.materials.at("m").e, m.materials[0].youngsModulus, 1e-15, "E");
    expectClose(*d.materials.at("m").rho, *m.materials[0].density, 1e-15, "density");
    ASSERT_EQ(d.steps.size(), 1u);
    expectClose(d.steps[0].pressure.at(1), m.cases[0].loads[1].pressures[0].value, 1e-13,
                "pressure");
    const Vec3 f = m.cases[0].loads[0].forces[0].force;
    for (int k = 0; k < 3; ++k) expectClose(d.steps[0].force.at(3)[k], f[k], 1e-13, "force");
    const Vec3 g = d.steps[0].gravity.at("g");
    for (int k = 1; k < 3; ++k)
        expectClose(g[k], m.cases[0].loads[2].acceleration[k], 1e-13, "gravity");
}

TEST_F(FeWritersTest, BdfNumbersFitTheirFieldsAndReadBack) {
    const FeModel m = extremeModel();
    writeFeModel(path("m.bdf"), m);
    const std::string text = readText(path("m.bdf"));
    const BdfDeck d = readBdf(text);
    EXPECT_TRUE(d.problems.empty()) << joined(d.problems);  // fixed columns, lines <= 80
    std::map<int, Vec3> grids;
    for (const BdfCard& c : d.cards) {
        EXPECT_TRUE(c.large || c.name == "CQUAD4" || c.name == "SPC1")
            << c.name << " should be large field";
        if (c.name == "GRID")
            grids[integer(c.fields[0])] =
                Vec3(real(c.fields[2]), real(c.fields[3]), real(c.fields[4]));
        if (c.name == "CQUAD4")
            expectClose(real(c.fields[7]), -m.groups[0].offset, 1e-4, "ZOFFS (8 characters)");
        if (c.name == "PSHELL") expectClose(real(c.fields[2]), *m.groups[0].thickness, 1e-12, "T");
        if (c.name == "MAT1") {
            expectClose(real(c.fields[1]), m.materials[0].youngsModulus, 1e-15, "E");
            expectClose(real(c.fields[3]), m.materials[0].poissonRatio, 1e-14, "NU");
            expectClose(real(c.fields[4]), *m.materials[0].density, 1e-14, "RHO");
        }
    }
    ASSERT_EQ(grids.size(), m.nodes.size());
    // 16 characters hold 10 to 16 significant digits, fewer the longer the exponent.
    for (size_t i = 0; i < m.nodes.size(); ++i) {
        for (int k = 0; k < 3; ++k)
            expectClose(grids.at(static_cast<int>(i + 1))[k], m.nodes[i][k], 1e-9,
                        "GRID coordinate");
    }
    const Summed read = bdfCaseLoads(d, subcaseLoads(d).at(1));
    const Summed expected = sum(m.cases[0]);
    expectClose(read.pressure.at(1), expected.pressure.at(1), 1e-9, "PLOAD4");
    for (int k = 0; k < 3; ++k)
        expectClose(read.force.at(3)[k], expected.force.at(3)[k], 1e-9, "FORCE");
    for (int k = 1; k < 3; ++k) expectClose(read.gravity[k], expected.gravity[k], 1e-9, "GRAV");
    EXPECT_NE(text.find("1.E-300"),
              std::string::npos);  // a decimal point even where the shortest form has none
    EXPECT_NE(text.find("-1.E+15"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// meshio

// Runs Debian's meshio (for /usr/bin/python3) on `bdf` and returns what it read, one line per
// point ("point x y z") and cell ("cell TYPE PID n1 n2 ...", nodes 0-based).
std::vector<std::string> meshioRead(const fs::path& folder, const std::string& bdf) {
    if (std::system("/usr/bin/python3 -c 'import meshio' >/dev/null 2>&1") != 0) {
        ADD_FAILURE() << "meshio is not installed for /usr/bin/python3: run scripts/setup (Debian "
                         "package python3-meshio)";
        return {};
    }
    const fs::path script = folder / "read.py";
    std::ofstream(script.string())
        << "import sys, meshio\n"
           "m = meshio.read(sys.argv[1], file_format='nastran')\n"
           "for p in m.points: print('point', *(repr(float(x)) for x in p))\n"
           "for block, refs in zip(m.cells, m.cell_data['nastran:ref']):\n"
           "    for cell, ref in zip(block.data, refs): print('cell', block.type, int(ref), "
           "*cell)\n";
    const std::string out = (folder / "meshio.txt").string();
    const int status = std::system(
        ("/usr/bin/python3 '" + script.string() + "' '" + bdf + "' > '" + out + "' 2>&1").c_str());
    const std::vector<std::string> result = lines(readText(out));
    if (status != 0) ADD_FAILURE() << "meshio could not read " << bdf << ":\n" << joined(result);
    return result;
}

TEST_F(FeWritersTest, MeshioReadsTheBdf) {
    const FeModel m = mixedModel(false);  // meshio takes every field after PID for a node: no ZOFFS
    writeFeModel(path("m.bdf"), m);
    const std::vector<std::string> read = meshioRead(dir_, path("m.bdf"));
    const std::map<ElementShape, std::string> meshioType{{ElementShape::Tri3, "triangle"},
                                                         {ElementShape::Tri6, "triangle6"},
                                                         {ElementShape::Quad4, "quad"},
                                                         {ElementShape::Quad8, "quad8"}};
    size_t points = 0;
    std::vector<std::string> cells;
    for (const std::string& l : read) {
        if (l.rfind("point ", 0) == 0) {
            std::istringstream row(l.substr(6));
            std::string x, y, z;
            row >> x >> y >> z;
            ASSERT_LT(points, m.nodes.size());
            // 16 characters: 15 significant digits for these coordinates.
            EXPECT_LE((Vec3(number(x), number(y), number(z)) - m.nodes[points]).norm(), 1e-14) << l;
            ++points;
        } else if (l.rfind("cell ", 0) == 0) {
            cells.push_back(l);
        }
    }
    EXPECT_EQ(points, m.nodes.size());
    std::vector<std::string> expectedCells;
    for (const FeElement& e : m.elements) {
        // Appended piecewise: " " + std::to_string() trips a GCC 12 -Wrestrict false alarm.
        std::string row = "cell " + meshioType.at(e.shape);
        (row += ' ') += std::to_string(e.group + 1);
        for (int n = 0; n < nodeCount(e.shape); ++n)
            (row += ' ') += std::to_string(e.nodes[static_cast<size_t>(n)]);
        expectedCells.push_back(row);
    }
    EXPECT_EQ(cells, expectedCells);  // types, groups (property ids) and nodes, in element order
}

// ---------------------------------------------------------------------------------------------
// Refusals: each names the file and what was expected, and leaves nothing on disk.

void expectRefused(const std::string& target, const FeModel& m,
                   const std::vector<std::string>& words) {
    try {
        writeFeModel(target, m);
        ADD_FAILURE() << "no error writing " << target;
    } catch (const MeshIoError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("cannot write " + target), std::string::npos) << message;
        for (const std::string& w : words)
            EXPECT_NE(message.find(w), std::string::npos) << message << " lacks " << w;
    }
    EXPECT_FALSE(fs::exists(target));
}

TEST_F(FeWritersTest, DefectsAreRefusedNamingWhatIsWrong) {
    const FeModel good = mixedModel();
    FeModel m = good;
    m.groups[1].material.reset();
    expectRefused(path("a.inp"), m, {"panel 1 (web)", "no material"});
    m = good;
    m.groups[2].thickness.reset();
    expectRefused(path("a.bdf"), m, {"panel 2", "no thickness"});
    m = good;
    m.materials[1].youngsModulus = 0.0;
    expectRefused(path("a.inp"), m, {"aluminium", "Young's modulus"});
    m = good;
    m.groups[0].thickness = -0.01;
    expectRefused(path("a.inp"), m, {"panel 0", "positive"});
    m = good;
    m.elements[5].nodes[1] = 9999;
    expectRefused(path("a.inp"), m, {"element 5", "node 9999"});
    m = good;
    m.elements[5].group = 7;
    expectRefused(path("a.inp"), m, {"element 5", "group 7"});
    m = good;
    m.supports[1].nodes.push_back(-1);
    expectRefused(path("a.inp"), m, {"support \"PIN\"", "node -1"});
    m = good;
    m.cases[1].loads[0].pressures[0].element = 100000;
    expectRefused(path("a.bdf"), m, {"load case \"sea state\"", "element 100000"});
    m = good;
    m.nodes[3].z() = std::numeric_limits<double>::infinity();
    expectRefused(path("a.bdf"), m, {"node 3", "non-finite"});
    m = good;
    for (FeMaterial& material : m.materials) material.density.reset();
    expectRefused(path("a.inp"), m, {"CASE A", "gravity", "density"});
    expectRefused(path("a.xyz"), good, {"\".xyz\"", ".inp .bdf .fem"});
    // Without an analysis the same groups are fine: the mesh is written for the analyst.
    m = good;
    m.supports.clear();
    m.cases.clear();
    m.groups[1].material.reset();
    m.materials[0].youngsModulus = 0.0;
    EXPECT_NO_THROW(writeFeModel(path("mesh.inp"), m));
    EXPECT_NO_THROW(writeFeModel(path("mesh.bdf"), m));
}

// Nastran refuses a LOAD or SPC selection with nothing behind it: loads without cards and
// supports holding nothing are left out, with their selection in the case control.
TEST_F(FeWritersTest, BdfLeavesOutEmptyLoadsAndSupports) {
    FeModel m = mixedModel();
    for (FeSupport& s : m.supports) s.dofs.fill(false);
    m.cases = {FeLoadCase{"EMPTY",
                          {FeLoad{FeLoadKind::Force, {}, {}, Vec3::Zero(), Vec3::Zero()},
                           FeLoad{FeLoadKind::Gravity, {}, {}, Vec3::Zero(), Vec3::Zero()}}}};
    const BdfDeck d = readBdf(bdfText(m));
    EXPECT_TRUE(d.problems.empty()) << joined(d.problems);
    EXPECT_TRUE(subcaseLoads(d).empty());
    EXPECT_EQ(std::find(d.caseControl.begin(), d.caseControl.end(), "SPC = 1"),
              d.caseControl.end());
    for (const BdfCard& c : d.cards) {
        EXPECT_TRUE(c.name != "LOAD" && c.name != "SPC1" && c.name != "FORCE" && c.name != "GRAV")
            << c.name;
    }
    EXPECT_NE(std::find(d.caseControl.begin(), d.caseControl.end(), "SUBCASE 1"),
              d.caseControl.end());
}

TEST_F(FeWritersTest, FormatFollowsTheExtension) {
    EXPECT_EQ(deckFormatFromPath("a/b.INP"), DeckFormat::Inp);
    EXPECT_EQ(deckFormatFromPath("job.bdf"), DeckFormat::Bdf);
    EXPECT_EQ(deckFormatFromPath("model.Fem"), DeckFormat::Fem);
    EXPECT_EQ(deckFormatFromPath("model.nas"), std::nullopt);
    EXPECT_EQ(deckFormatFromPath("dir.inp/model"), std::nullopt);
}

// ---------------------------------------------------------------------------------------------
// CalculiX

// One step's printed results: per node, and the totals of each printed set.
struct StepResults {
    std::map<int, Vec3> displacement, reaction;
    std::map<std::string, Vec3> reactionTotal;
};

// Parses the *NODE PRINT blocks of job.dat: a title line ("displacements (vx,vy,vz) for set S
// and time T", "forces (fx,fy,fz) ...", "total force ..."), a blank line, then rows.
std::vector<StepResults> parseDat(const std::string& text) {
    std::vector<StepResults> steps;
    std::map<std::string, size_t> stepOfTime;
    enum class Block { None, U, RF, Total } block = Block::None;
    std::string set;
    StepResults* current = nullptr;
    for (const std::string& raw : lines(text)) {
        const std::string l = trim(raw);
        if (l.empty()) continue;
        const size_t forSet = l.find(" for set "), andTime = l.find(" and time ");
        if (forSet != std::string::npos && andTime != std::string::npos) {
            set = l.substr(forSet + 9, andTime - forSet - 9);
            const std::string time = trim(l.substr(andTime + 10));
            auto [it, inserted] = stepOfTime.try_emplace(time, steps.size());
            if (inserted) steps.emplace_back();
            current = &steps[it->second];
            block = l.rfind("displacements", 0) == 0 ? Block::U
                    : l.rfind("forces", 0) == 0      ? Block::RF
                    : l.rfind("total force", 0) == 0 ? Block::Total
                                                     : Block::None;
            continue;
        }
        if (!current || block == Block::None) continue;
        std::istringstream row(l);
        std::vector<std::string> f{std::istream_iterator<std::string>(row), {}};
        if (block == Block::Total && f.size() == 3) {
            current->reactionTotal[set] = Vec3(number(f[0]), number(f[1]), number(f[2]));
        } else if (f.size() == 4) {
            Vec3 v(number(f[1]), number(f[2]), number(f[3]));
            (block == Block::U ? current->displacement : current->reaction)[integer(f[0])] = v;
        }
    }
    return steps;
}

// Writes `model` to job.inp in a folder of its own, runs CalculiX there and returns the parsed
// job.dat; fails the test (and returns nothing) when ccx is missing or fails.
std::vector<StepResults> runCalculixDeck(const fs::path& folder, const std::string& deck) {
    if (!commandExists("ccx")) {
        ADD_FAILURE()
            << "CalculiX (ccx) is not installed: run scripts/setup (Debian package calculix-ccx)";
        return {};
    }
    fs::create_directories(folder);
    std::ofstream((folder / "job.inp").string(), std::ios::binary) << deck;
    // One thread: the machine is shared, and the models are tiny.
    const std::string command =
        "cd '" + folder.string() + "' && OMP_NUM_THREADS=1 ccx -i job > ccx.log 2>&1";
    const int status = std::system(command.c_str());
    const std::string log = readText((folder / "ccx.log").string());
    if (status != 0 || log.find("*ERROR") != std::string::npos) {
        ADD_FAILURE() << "ccx failed on " << (folder / "job.inp").string() << ":\n"
                      << log.substr(0, 4000);
        return {};
    }
    EXPECT_EQ(log.find("*WARNING"), std::string::npos) << "ccx warned:\n" << log.substr(0, 4000);
    return parseDat(readText((folder / "job.dat").string()));
}

std::vector<StepResults> runCalculix(const fs::path& folder, const FeModel& model) {
    validateFeModel((folder / "job.inp").string(), model);
    return runCalculixDeck(folder, inpDeckText(model));
}

// ---------------------------------------------------------------------------------------------
// CalculiX runs

const char* shapeName(ElementShape s) {
    switch (s) {
        case ElementShape::Tri3:
            return "Tri3";
        case ElementShape::Tri6:
            return "Tri6";
        case ElementShape::Quad4:
            return "Quad4";
        case ElementShape::Quad8:
            return "Quad8";
    }
    return "?";
}

double meanTipZ(const Plate& plate, const StepResults& step);
double bendingStiffness(const Plate& plate);

// Tip deflection of the clamped plate under a tip force P, over beam theory P L^3 / (3 E I)
// (nu = 0, so the plate bends as a beam).
double cantileverRatio(const fs::path& folder, ElementShape shape, int nx, int ny) {
    Plate plate = makePlate(shape, nx, ny);
    clampRoot(plate);
    const double force = -100.0;  // N, along -z
    plate.model.cases.push_back(FeLoadCase{"TIP", {tipForce(plate, shape, Vec3(0, 0, force))}});
    const std::vector<StepResults> steps = runCalculix(folder, plate.model);
    if (steps.size() != 1) {
        ADD_FAILURE() << "expected one step in " << folder.string();
        return std::numeric_limits<double>::quiet_NaN();
    }
    return meanTipZ(plate, steps[0]) /
           (force * std::pow(plate.length, 3) / (3.0 * bendingStiffness(plate)));
}

TEST_F(FeWritersTest, CalculixCantileverMatchesBeamTheory) {
    for (ElementShape shape :
         {ElementShape::Quad8, ElementShape::Tri6, ElementShape::Quad4, ElementShape::Tri3}) {
        const double ratio = cantileverRatio(dir_ / shapeName(shape), shape, 10, 2);
        std::printf("cantilever %s (10 x 2 cells): tip deflection / (P L^3 / 3EI) = %.5f\n",
                    shapeName(shape), ratio);
        if (shape != ElementShape::Tri3) {  // S3 locks: reported, not asserted
            EXPECT_NEAR(ratio, 1.0, 0.03) << shapeName(shape);
        }
    }
}

double meanTipZ(const Plate& plate, const StepResults& step) {
    double tip = 0.0;
    for (int n : plate.tipNodes) tip += step.displacement.at(n + 1).z();
    return tip / static_cast<double>(plate.tipNodes.size());
}

double bendingStiffness(const Plate& plate) {
    return plate.youngsModulus * plate.width * std::pow(plate.thickness, 3) / 12.0;
}

// FeElementPressure acts along the element normal whichever way the elements face: a positive
// pressure lifts the plate whose normals point up (+z) and pushes down the one whose normals
// point down, by q L^4 / (8 E I) with q = p b.
TEST_F(FeWritersTest, CalculixPressureActsAlongTheElementNormal) {
    const double pressure = 1000.0;
    for (bool flip : {false, true}) {
        Plate plate = makePlate(ElementShape::Quad8, 10, 2, flip);
        clampRoot(plate);
        plate.model.cases.push_back(
            FeLoadCase{"PRESSURE", {uniformPressure(plate.model, pressure)}});
        const std::vector<StepResults> steps =
            runCalculix(dir_ / (flip ? "down" : "up"), plate.model);
        ASSERT_EQ(steps.size(), 1u);
        const double normalZ = flip ? -1.0 : 1.0;
        const double beam =
            pressure * plate.width * std::pow(plate.length, 4) / (8.0 * bendingStiffness(plate));
        const double tip = meanTipZ(plate, steps[0]);
        std::printf(
            "pressure %+g along normals %+g z: tip %.6e, beam theory %.6e along the normal\n",
            pressure, normalZ, tip, beam);
        EXPECT_NEAR(tip / (normalZ * beam), 1.0, 0.03);
    }
}

// Coordinates of the nodes CalculiX writes to job.frd (with *NODE FILE, OUTPUT=3D: the
// expanded volume elements' nodes too): the " -1" records of the "2C" block.
std::vector<Vec3> frdNodes(const std::string& text) {
    std::vector<Vec3> nodes;
    bool inBlock = false;
    for (const std::string& l : lines(text)) {
        if (l.rfind("    2C", 0) == 0)
            inBlock = true;
        else if (inBlock && l.rfind(" -3", 0) == 0)
            break;
        else if (inBlock && l.rfind(" -1", 0) == 0 && l.size() >= 49)
            nodes.emplace_back(number(l.substr(13, 12)), number(l.substr(25, 12)),
                               number(l.substr(37, 12)));
    }
    return nodes;
}

// OFFSET: CalculiX puts the shell's material where FeGroup::offset says: offset +t/2 (the
// nodes on the top surface) expands the plate to -t <= z <= 0 below its nodes, -t/2 above.
TEST_F(FeWritersTest, CalculixOffsetPlacesTheMidSurface) {
    for (double sign : {1.0, -1.0}) {
        Plate plate = makePlate(ElementShape::Quad8, 4, 1);
        clampRoot(plate);
        plate.model.groups[0].offset = sign * plate.thickness / 2;
        plate.model.cases.push_back(
            FeLoadCase{"TIP", {tipForce(plate, ElementShape::Quad8, Vec3(0, 0, -1))}});
        std::string deck = inpDeckText(plate.model);
        ASSERT_NE(deck.find(sign > 0 ? ", OFFSET=0.5\n" : ", OFFSET=-0.5\n"), std::string::npos);
        // The test asks for the expanded nodes; the writer asks for the shell nodes' results.
        const std::string shellNodes = "*NODE FILE, OUTPUT=2D\n";
        const size_t at = deck.find(shellNodes);
        ASSERT_NE(at, std::string::npos);
        deck.replace(at, shellNodes.size(), "*NODE FILE, OUTPUT=3D\n");
        const std::string shellStresses = "*EL FILE, OUTPUT=2D\n";  // one choice for the whole file
        deck.replace(deck.find(shellStresses), shellStresses.size(), "*EL FILE, OUTPUT=3D\n");
        const fs::path folder = dir_ / (sign > 0 ? "top" : "bottom");
        runCalculixDeck(folder, deck);
        const std::vector<Vec3> nodes = frdNodes(readText((folder / "job.frd").string()));
        ASSERT_GT(nodes.size(), plate.model.nodes.size());
        double low = 1e9, high = -1e9;
        for (const Vec3& p : nodes) {
            low = std::min(low, p.z());
            high = std::max(high, p.z());
        }
        std::printf("offset %+g t: expanded shell from z = %g to %g\n", sign / 2, low, high);
        EXPECT_NEAR(low, sign > 0 ? -plate.thickness : 0.0, 1e-9);
        EXPECT_NEAR(high, sign > 0 ? 0.0 : plate.thickness, 1e-9);
    }
}

FeLoad gravity(const Vec3& a) {
    FeLoad load;
    load.kind = FeLoadKind::Gravity;
    load.acceleration = a;
    return load;
}

FeLoad nodalForce(int node, const Vec3& f) {
    FeLoad load;
    load.kind = FeLoadKind::Force;
    load.forces = {FeNodalForce{node, f}};
    load.total = f;
    return load;
}

// Pressure + gravity + a force on a clamped plate: the printed reaction total is minus the
// applied total. CalculiX leaves the loads that land on supported nodes out of their printed
// reactions (a uniform pressure on the whole plate came back 1/60 short: the root edge's share
// of the consistent loads), so the elements next to the clamp form a massless, unloaded group
// and every load reaches the clamp through the structure.
TEST_F(FeWritersTest, CalculixReactionsBalanceTheLoads) {
    Plate plate = makePlate(ElementShape::Quad8, 10, 2);
    clampRoot(plate);
    FeModel& m = plate.model;
    m.materials.push_back(FeMaterial{"massless", plate.youngsModulus, 0.0, 0.0, std::nullopt});
    m.groups.push_back(FeGroup{"root", 1, plate.thickness, 0.0});
    const double cell = plate.length / 10;
    FeLoad pressure;
    pressure.kind = FeLoadKind::Pressure;
    for (size_t e = 0; e < m.elements.size(); ++e) {
        if (m.nodes[static_cast<size_t>(m.elements[e].nodes[0])].x() < cell / 2) {
            m.elements[e].group = 1;
        } else {
            pressure.pressures.push_back(FeElementPressure{static_cast<int>(e), 2000.0});
        }
    }
    const Vec3 acceleration(0.5, -1.0, -9.81), force(30.0, -20.0, 50.0);
    m.cases.push_back(FeLoadCase{
        "MIXED", {pressure, gravity(acceleration), nodalForce(plate.gridNode.at({20, 4}), force)}});
    const double loadedArea = (plate.length - cell) * plate.width;
    const Vec3 applied = Vec3(0, 0, 2000.0 * loadedArea) +
                         7850.0 * plate.thickness * loadedArea * acceleration + force;

    const std::vector<StepResults> steps = runCalculix(dir_, m);
    ASSERT_EQ(steps.size(), 1u);
    ASSERT_EQ(steps[0].reactionTotal.count("SF_SUPPORTED"), 1u);
    const Vec3 reaction = steps[0].reactionTotal.at("SF_SUPPORTED");
    const double residual = (reaction + applied).norm() / applied.norm();
    std::printf("reaction total (%.7g, %.7g, %.7g), applied (%.7g, %.7g, %.7g): residual %.2e\n",
                reaction.x(), reaction.y(), reaction.z(), applied.x(), applied.y(), applied.z(),
                residual);
    EXPECT_LE(residual, 1e-6);
}

// Nodal forces in place of element loads: each load keeps the resultant the report gives it
// (pressure x vector area, rho t |area| x acceleration), nothing is left for the solver to apply.
TEST_F(FeWritersTest, LumpedLoadsKeepEveryResultant) {
    FeModel m = mixedModel();
    std::vector<std::vector<Vec3>> expected(m.cases.size());
    for (size_t c = 0; c < m.cases.size(); ++c) {
        for (const FeLoad& load : m.cases[c].loads) {
            Vec3 total = Vec3::Zero();
            for (const FeNodalForce& f : load.forces) total += f.force;
            for (const FeElementPressure& p : load.pressures)
                total += p.value * elementAreaVector(m, m.elements[size_t(p.element)]);
            if (load.kind == FeLoadKind::Gravity)
                for (const FeElement& e : m.elements) {
                    const FeGroup& g = m.groups[size_t(e.group)];
                    total += *m.materials[size_t(*g.material)].density * *g.thickness *
                             elementAreaVector(m, e).norm() * load.acceleration;
                }
            expected[c].push_back(total);
        }
    }
    lumpLoadsToNodes(m);
    for (size_t c = 0; c < m.cases.size(); ++c) {
        for (size_t l = 0; l < m.cases[c].loads.size(); ++l) {
            const FeLoad& load = m.cases[c].loads[l];
            EXPECT_TRUE(load.pressures.empty());
            EXPECT_EQ(load.acceleration, Vec3::Zero());
            Vec3 total = Vec3::Zero();
            std::set<int> nodes;
            for (const FeNodalForce& f : load.forces) {
                total += f.force;
                EXPECT_TRUE(nodes.insert(f.node).second) << "node " << f.node << " listed twice";
            }
            EXPECT_GT(expected[c][l].norm(), 0.0);
            EXPECT_LE((total - expected[c][l]).norm(), 1e-12 * expected[c][l].norm()) << m.cases[c].name << " load " << l;
        }
    }
    // The deck then has pressures and gravity as *CLOAD lines only.
    const std::string text = inpDeckText(m);
    EXPECT_EQ(text.find(", P, "), std::string::npos);
    EXPECT_EQ(text.find(", GRAV, "), std::string::npos);
    EXPECT_NE(text.find("*CLOAD"), std::string::npos);
}

// The consistent load of a straight-sided element under a uniform load, node by node: Tri3
// thirds, Quad4 quarters, Tri6 nothing on the corners and thirds on the mid-sides, Quad8 -1/12
// on the corners and thirds on the mid-sides.
TEST_F(FeWritersTest, LumpedSharesAreTheConsistentLoadOfEachShape) {
    for (ElementShape shape : {ElementShape::Tri3, ElementShape::Quad4, ElementShape::Tri6, ElementShape::Quad8}) {
        Plate plate = makePlate(shape, 1, 1);
        FeModel& m = plate.model;
        const FeElement e = m.elements.at(0);
        m.elements.resize(1);
        m.cases.push_back(FeLoadCase{"P", {uniformPressure(m, 1000.0)}});
        const Vec3 total = 1000.0 * elementAreaVector(m, e);
        lumpLoadsToNodes(m);
        std::map<int, Vec3> force;
        for (const FeNodalForce& f : m.cases[0].loads[0].forces) force[f.node] = f.force;
        const int corners = cornerCount(shape);
        for (int k = 0; k < nodeCount(shape); ++k) {
            const bool corner = k < corners;
            const double share = shape == ElementShape::Tri3    ? 1.0 / 3
                                 : shape == ElementShape::Quad4 ? 0.25
                                 : !corner                       ? 1.0 / 3
                                 : shape == ElementShape::Quad8 ? -1.0 / 12
                                                                 : 0.0;
            const auto it = force.find(e.nodes[size_t(k)]);
            const Vec3 got = it == force.end() ? Vec3::Zero() : it->second;
            EXPECT_LE((got - share * total).norm(), 1e-12 * total.norm()) << shapeName(shape) << " node " << k;
        }
    }
}

// CalculiX with the loads as nodal forces: a flat cantilever under pressure and its weight bends
// as with *DLOAD and GRAV (the same consistent loads on a flat plate), and its reactions balance.
TEST_F(FeWritersTest, CalculixNodalLoadsBendAsElementLoads) {
    for (ElementShape shape : {ElementShape::Quad8, ElementShape::Tri6}) {
        Plate plate = makePlate(shape, 10, 2);
        clampRoot(plate);
        FeModel& m = plate.model;
        m.cases.push_back(FeLoadCase{"MIXED", {uniformPressure(m, 2000.0), gravity(Vec3(0.5, -1.0, -9.81))}});
        FeModel lumped = m;
        lumpLoadsToNodes(lumped);
        const std::vector<StepResults> element = runCalculix(dir_, m);
        const std::vector<StepResults> nodal = runCalculix(dir_, lumped);
        ASSERT_EQ(element.size(), 1u);
        ASSERT_EQ(nodal.size(), 1u);
        const int tip = plate.tipNodes.front();
        const Vec3 a = element[0].displacement.at(tip + 1), b = nodal[0].displacement.at(tip + 1);
        std::printf("%s tip displacement: element loads %.7g, nodal loads %.7g\n", shapeName(shape),
                    a.z(), b.z());
        EXPECT_LE((a - b).norm(), 1e-6 * a.norm()) << shapeName(shape);
    }
}

// Two load cases give two steps, each with its own loads only (OP=NEW): the same
// displacements as each case run alone.
TEST_F(FeWritersTest, CalculixLoadCasesAreIndependentSteps) {
    Plate plate = makePlate(ElementShape::Quad8, 10, 2);
    clampRoot(plate);
    const FeLoadCase tip{"TIP", {tipForce(plate, ElementShape::Quad8, Vec3(0, 0, -100.0))}};
    const FeLoadCase lift{"LIFT", {uniformPressure(plate.model, 500.0), gravity(Vec3(0, 0, 9.81))}};
    std::vector<std::vector<StepResults>> runs;
    for (const std::vector<FeLoadCase>& cases :
         {std::vector<FeLoadCase>{tip, lift}, {tip}, {lift}}) {
        plate.model.cases = cases;
        runs.push_back(runCalculix(dir_ / std::to_string(runs.size()), plate.model));
    }
    ASSERT_EQ(runs[0].size(), 2u);
    ASSERT_EQ(runs[1].size(), 1u);
    ASSERT_EQ(runs[2].size(), 1u);
    for (int k = 0; k < 2; ++k) {
        const StepResults& together = runs[0][static_cast<size_t>(k)];
        const StepResults& alone = runs[static_cast<size_t>(k + 1)][0];
        ASSERT_EQ(together.displacement.size(), plate.model.nodes.size());
        double largest = 0.0, difference = 0.0;
        for (const auto& [node, u] : alone.displacement) {
            largest = std::max(largest, u.norm());
            difference = std::max(difference, (together.displacement.at(node) - u).norm());
        }
        std::printf("step %d: largest displacement %.6e, difference from the case alone %.2e\n",
                    k + 1, largest, difference);
        EXPECT_GT(largest, 1e-4);
        EXPECT_LE(difference, 1e-6 * largest);
    }
    // The steps differ: the tip goes down in the first, up in the second.
    EXPECT_LT(meanTipZ(plate, runs[0][0]), 0.0);
    EXPECT_GT(meanTipZ(plate, runs[0][1]), 0.0);
}

// The deck of every shape, two materials, an offset, odd names and two cases of every load kind
// runs as it is (no CalculiX warning). The first case (gravity) moves every plate; the second
// loads only panels 0 and 1, so panels 2 and 3 stay where they are: nothing of the first case's
// gravity or forces is left in the second step.
TEST_F(FeWritersTest, CalculixRunsTheMixedDeck) {
    FeModel m = mixedModel();
    for (FeSupport& s : m.supports) s.dofs.fill(true);  // pinned plates would be mechanisms
    const std::vector<StepResults> steps = runCalculix(dir_, m);
    ASSERT_EQ(steps.size(), m.cases.size());
    for (size_t k = 0; k < steps.size(); ++k) {
        ASSERT_EQ(steps[k].displacement.size(), m.nodes.size());
        std::vector<double> largest(m.groups.size(), 0.0);
        for (const FeElement& e : m.elements) {
            double& group = largest[static_cast<size_t>(e.group)];
            for (int n = 0; n < nodeCount(e.shape); ++n)
                group = std::max(
                    group, steps[k].displacement.at(e.nodes[static_cast<size_t>(n)] + 1).norm());
        }
        for (size_t g = 0; g < m.groups.size(); ++g) {
            std::printf("step %zu, %s: largest displacement %.3e\n", k + 1,
                        m.groups[g].name.c_str(), largest[g]);
            if (k == 0 || g < 2) {
                EXPECT_GT(largest[g], 1e-9) << m.groups[g].name;
            } else {
                EXPECT_EQ(largest[g], 0.0) << m.groups[g].name;
            }
        }
    }
}

}  // namespace
}  // namespace shellforge
