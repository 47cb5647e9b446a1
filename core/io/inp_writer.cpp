// Abaqus/CalculiX INP from an FeModel: the mesh with one element set per group, and with an
// analysis (supports or load cases) a deck CalculiX and Abaqus run as it is.
//
// Conventions checked with CalculiX 2.20 (tests/core/test_fe_writers.cpp):
// - *DLOAD P on a shell acts along the element normal (a positive P lifts a plate whose corners
//   run counter-clockwise seen from above; the Abaqus manual says the same of conventional
//   shells: "the force vector points along the element SPOS normal"), so FeElementPressure is
//   written as it is;
// - *SHELL SECTION OFFSET is the reference (nodal) surface's distance from the mid-surface in
//   thicknesses, along the normal: FeGroup::offset / thickness (OFFSET=0.5 expands the shell
//   below its nodes).
// - CalculiX prints reactions without the loads that land on supported nodes themselves, so a
//   reaction total equals minus the applied total only when no load acts on a supported node.
// Every data field fits in 20 characters: CalculiX reads no more of a field.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "io/fe_writers.h"
#include "io/internal/deck_text.h"
#include "io/internal/number_field.h"

namespace shellforge {
namespace {

constexpr size_t kFieldWidth = 20;
// Models up to this many nodes get every displacement in the .dat file too (readable by
// people and tests); larger ones only in the .frd file.
constexpr size_t kPrintAllNodesUpTo = 1000;

// Abaqus labels: letters, digits and underscores, starting with a letter, at most 80
// characters, compared case-insensitively (Abaqus upper-cases unquoted labels).
class AbaqusNames {
public:
    std::string make(std::string_view raw, std::string_view fallback) {
        std::string name;
        for (char c : raw) {
            bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
            name.push_back(ok ? c : '_');
        }
        if (name.empty()) name = fallback;
        if (!((name[0] >= 'a' && name[0] <= 'z') || (name[0] >= 'A' && name[0] <= 'Z')))
            name.insert(0, "G_");
        if (name.size() > 80) name.resize(80);
        std::string unique = name;
        for (int suffix = 2; used_.count(upper(unique)); ++suffix) {
            // Appended piecewise: "_" + std::to_string() trips a GCC 12 -Wrestrict false alarm.
            std::string tail = std::to_string(suffix);
            unique = name.substr(0, 80 - tail.size() - 1);
            unique += '_';
            unique += tail;
        }
        used_.insert(upper(unique));
        return unique;
    }

private:
    static std::string upper(std::string s) {
        for (char& c : s) {
            if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
        }
        return s;
    }
    std::unordered_set<std::string> used_;
};

void putNumber(std::string& out, double v) {
    char buffer[32];
    out.append(buffer, number_field::formatWithin(v, kFieldWidth, buffer));
}
void putInt(std::string& out, long long v) { out += std::to_string(v); }

const char* elementType(ElementShape shape) {
    switch (shape) {
        case ElementShape::Tri3:
            return "S3";
        case ElementShape::Tri6:
            return "S6";
        case ElementShape::Quad4:
            return "S4";  // full integration: S4R hourglasses in CalculiX
        case ElementShape::Quad8:
            return "S8R";
    }
    return "S3";
}

// The labels of everything the deck names; element sets, node sets and materials are separate
// namespaces.
struct Labels {
    std::vector<std::string> elset;     // per group
    std::vector<std::string> material;  // per material
    std::string placeholderMaterial;    // for sections without a material (mesh-only decks)
    std::vector<std::string> support;   // per support
    std::string supported, all;         // union of the supports; every node
};

void writeNodes(std::string& out, const FeModel& model) {
    out += "*NODE\n";
    for (size_t v = 0; v < model.nodes.size(); ++v) {
        const Vec3& p = model.nodes[v];
        putInt(out, static_cast<long long>(v + 1));
        for (int k = 0; k < 3; ++k) {
            out += ", ";
            putNumber(out, p[k]);
        }
        out += '\n';
    }
}

// One *ELEMENT block per group and shape; element number = index + 1. Empty groups are left
// out: Abaqus rejects an empty *ELEMENT block.
void writeElements(std::string& out, const FeModel& model, const std::vector<int>& order,
                   const std::vector<size_t>& groupStart, const Labels& labels) {
    constexpr ElementShape kShapes[] = {ElementShape::Tri3, ElementShape::Tri6, ElementShape::Quad4,
                                        ElementShape::Quad8};
    for (size_t g = 0; g < model.groups.size(); ++g) {
        for (ElementShape shape : kShapes) {
            bool opened = false;
            for (size_t k = groupStart[g]; k < groupStart[g + 1]; ++k) {
                const FeElement& e = model.elements[static_cast<size_t>(order[k])];
                if (e.shape != shape) continue;
                if (!opened) {
                    out += "*ELEMENT, TYPE=";
                    out += elementType(shape);
                    out += ", ELSET=" + labels.elset[g] + '\n';
                    opened = true;
                }
                putInt(out, order[k] + 1);
                for (int n = 0; n < nodeCount(shape); ++n) {
                    out += ", ";
                    putInt(out, e.nodes[static_cast<size_t>(n)] + 1);
                }
                out += '\n';
            }
        }
    }
}

void writeSections(std::string& out, const FeModel& model, const std::vector<size_t>& groupStart,
                   Labels& labels, AbaqusNames& materialNames) {
    for (size_t g = 0; g < model.groups.size(); ++g) {
        const FeGroup& group = model.groups[g];
        if (!group.thickness || groupStart[g] == groupStart[g + 1]) continue;
        std::string material;
        if (group.material) {
            material = labels.material[static_cast<size_t>(*group.material)];
        } else {
            if (labels.placeholderMaterial.empty())
                labels.placeholderMaterial = materialNames.make("", "SHELL_MATERIAL");
            material = labels.placeholderMaterial;
        }
        out += "*SHELL SECTION, ELSET=" + labels.elset[g] + ", MATERIAL=" + material;
        if (group.offset != 0.0) {
            out += ", OFFSET=";
            putNumber(out, group.offset / *group.thickness);
        }
        out += '\n';
        putNumber(out, *group.thickness);
        out += '\n';
    }
}

// Materials without a Young's modulus (feModelFromMesh's names) are left for the analyst.
void writeMaterials(std::string& out, const FeModel& model, const Labels& labels) {
    for (size_t i = 0; i < model.materials.size(); ++i) {
        const FeMaterial& m = model.materials[i];
        out += "*MATERIAL, NAME=" + labels.material[i] + '\n';
        if (!(m.youngsModulus > 0)) {
            out += "** material properties to be defined by the analyst\n";
            continue;
        }
        out += "*ELASTIC\n";
        putNumber(out, m.youngsModulus);
        out += ", ";
        putNumber(out, m.poissonRatio);
        out += '\n';
        if (m.density) {
            out += "*DENSITY\n";
            putNumber(out, *m.density);
            out += '\n';
        }
        if (m.yieldStress) {
            // A *PLASTIC card would make the steps nonlinear; the yield stress is for the analyst.
            out += "** yield stress ";
            putNumber(out, *m.yieldStress);
            out += '\n';
        }
    }
    if (!labels.placeholderMaterial.empty()) {
        out += "*MATERIAL, NAME=" + labels.placeholderMaterial + '\n';
        out += "** material properties to be defined by the analyst\n";
    }
}

void writeNodeSet(std::string& out, const std::string& name, const std::vector<int>& nodes) {
    out += "*NSET, NSET=" + name + '\n';
    for (size_t k = 0; k < nodes.size(); ++k) {
        putInt(out, nodes[k] + 1);
        out += (k % 8 == 7 || k + 1 == nodes.size()) ? "\n" : ", ";
    }
}

// Node sets per support (and their union, for the reaction totals), *BOUNDARY per held range.
void writeSupports(std::string& out, const FeModel& model, const Labels& labels) {
    std::vector<int> supported;
    for (size_t s = 0; s < model.supports.size(); ++s) {
        const FeSupport& support = model.supports[s];
        if (support.nodes.empty()) continue;
        writeNodeSet(out, labels.support[s], support.nodes);
        supported.insert(supported.end(), support.nodes.begin(), support.nodes.end());
    }
    std::sort(supported.begin(), supported.end());
    supported.erase(std::unique(supported.begin(), supported.end()), supported.end());
    if (!supported.empty()) writeNodeSet(out, labels.supported, supported);
    if (model.nodes.size() <= kPrintAllNodesUpTo && !model.nodes.empty()) {
        out += "*NSET, NSET=" + labels.all + ", GENERATE\n1, ";
        putInt(out, static_cast<long long>(model.nodes.size()));
        out += ", 1\n";
    }
    bool opened = false;
    for (size_t s = 0; s < model.supports.size(); ++s) {
        const FeSupport& support = model.supports[s];
        if (support.nodes.empty()) continue;
        for (int first = 0; first < 6; ++first) {
            if (!support.dofs[static_cast<size_t>(first)] ||
                (first > 0 && support.dofs[static_cast<size_t>(first - 1)]))
                continue;
            int last = first;
            while (last + 1 < 6 && support.dofs[static_cast<size_t>(last + 1)]) ++last;
            if (!opened) out += "*BOUNDARY\n";
            opened = true;
            out += labels.support[s] + ", " + std::to_string(first + 1) + ", " +
                   std::to_string(last + 1) + '\n';
        }
    }
}

// A case's loads summed per element and node: Abaqus does not add two values given for the
// same element or degree of freedom in one step, it keeps one.
struct CaseLoads {
    std::map<int, double> pressure;
    std::map<int, Vec3> force;
    Vec3 gravity = Vec3::Zero();
};

CaseLoads sumLoads(const FeLoadCase& c) {
    CaseLoads sum;
    for (const FeLoad& load : c.loads) {
        for (const FeElementPressure& p : load.pressures) sum.pressure[p.element] += p.value;
        for (const FeNodalForce& f : load.forces) {
            auto [it, inserted] = sum.force.try_emplace(f.node, Vec3::Zero());
            it->second += f.force;
        }
        if (load.kind == FeLoadKind::Gravity) sum.gravity += load.acceleration;
    }
    return sum;
}

void writeStepLoads(std::string& out, const FeModel& model, const CaseLoads& loads,
                    const Labels& labels, const std::vector<size_t>& groupStart) {
    // OP=NEW in every step: a case must not inherit the loads of the one before.
    out += "*DLOAD, OP=NEW\n";
    for (const auto& [element, value] : loads.pressure) {
        if (value == 0.0) continue;
        putInt(out, element + 1);
        out += ", P, ";
        putNumber(out, value);  // P on a shell acts along its normal, as FeElementPressure
        out += '\n';
    }
    const double g = loads.gravity.norm();
    for (size_t i = 0; g > 0 && i < model.groups.size(); ++i) {
        const FeGroup& group = model.groups[i];
        if (groupStart[i] == groupStart[i + 1] || !group.material) continue;
        const std::optional<double>& rho =
            model.materials[static_cast<size_t>(*group.material)].density;
        if (!rho || !(*rho > 0)) continue;  // GRAV needs a density; massless groups feel nothing
        out += labels.elset[i] + ", GRAV, ";
        putNumber(out, g);
        for (int k = 0; k < 3; ++k) {
            out += ", ";
            putNumber(out, loads.gravity[k] / g);
        }
        out += '\n';
    }
    out += "*CLOAD, OP=NEW\n";
    for (const auto& [node, force] : loads.force) {
        for (int k = 0; k < 3; ++k) {
            if (force[k] == 0.0) continue;
            putInt(out, node + 1);
            out += ", " + std::to_string(k + 1) + ", ";
            putNumber(out, force[k]);
            out += '\n';
        }
    }
}

void writeStep(std::string& out, const FeModel& model, const FeLoadCase& c, const Labels& labels,
               const std::vector<size_t>& groupStart) {
    out += "** load case " + deck_text::singleLine(c.name) + '\n';
    out += "*STEP\n*STATIC\n";
    writeStepLoads(out, model, sumLoads(c), labels, groupStart);
    bool anySupported = false;
    for (const FeSupport& s : model.supports) anySupported = anySupported || !s.nodes.empty();
    if (anySupported) out += "*NODE PRINT, NSET=" + labels.supported + ", TOTALS=YES\nRF\n";
    if (model.nodes.size() <= kPrintAllNodesUpTo && !model.nodes.empty())
        out += "*NODE PRINT, NSET=" + labels.all + "\nU\n";
    // OUTPUT=2D: results on the shell nodes themselves, not on the 3D elements CalculiX expands them to.
    out += "*NODE FILE, OUTPUT=2D\nU\n*EL FILE, OUTPUT=2D\nS\n*END STEP\n";
}

}  // namespace

std::string inpDeckText(const FeModel& model) {
    std::vector<size_t> groupStart;
    const std::vector<int> order = deck_text::elementsByGroup(model, groupStart);

    Labels labels;
    AbaqusNames elsetNames, nsetNames, materialNames;
    for (const FeGroup& g : model.groups) labels.elset.push_back(elsetNames.make(g.name, "GROUP"));
    for (const FeMaterial& m : model.materials)
        labels.material.push_back(materialNames.make(m.name, "MATERIAL"));
    for (const FeSupport& s : model.supports)
        labels.support.push_back(nsetNames.make(s.name, "SUPPORT"));
    labels.supported = nsetNames.make("SF_SUPPORTED", "");
    labels.all = nsetNames.make("SF_ALL", "");

    std::string out;
    out.reserve(model.nodes.size() * 72 + model.elements.size() * 48 + 1024);
    std::string title = deck_text::singleLine(model.title);
    if (!title.empty() && title[0] == '*') title[0] = '_';  // a leading * would make it a keyword
    out += "*HEADING\n" + title + "\n** written by ShellForge\n";
    writeNodes(out, model);
    writeElements(out, model, order, groupStart, labels);
    writeSections(out, model, groupStart, labels, materialNames);
    writeMaterials(out, model, labels);
    if (!model.hasAnalysis()) return out;
    writeSupports(out, model, labels);
    for (const FeLoadCase& c : model.cases) writeStep(out, model, c, labels, groupStart);
    return out;
}

}  // namespace shellforge
