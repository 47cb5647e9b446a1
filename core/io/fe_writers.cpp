// Solver decks: format dispatch and the checks every deck passes before it is written. The
// texts themselves: inp_writer.cpp, bdf_writer.cpp, sesam_writer.cpp; feModelFromMesh is in
// mesh_writers.cpp, so that writing a mesh does not link every deck writer.
#include "io/fe_writers.h"
#include "io/internal/file_extension.h"

#include <cmath>
#include <limits>
#include <string>

namespace shellforge {
namespace {

constexpr const char* kSupportedDecks = ".inp .bdf .fem";

[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw MeshIoError("cannot write " + path + ": " + what);
}

using file_extension::lowerExtension;

bool finite(const Vec3& v) {
    return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

std::string quoted(const std::string& name) { return "\"" + name + "\""; }

void validateMesh(const std::string& path, const FeModel& model) {
    const size_t nodeTotal = model.nodes.size();
    if (nodeTotal >= static_cast<size_t>(std::numeric_limits<int>::max()) ||
        model.elements.size() >= static_cast<size_t>(std::numeric_limits<int>::max()))
        fail(path, "too many nodes or elements");
    for (size_t i = 0; i < nodeTotal; ++i) {
        if (!finite(model.nodes[i]))
            fail(path, "node " + std::to_string(i) + " has a non-finite coordinate");
    }
    for (size_t e = 0; e < model.elements.size(); ++e) {
        const FeElement& element = model.elements[e];
        const int n = nodeCount(element.shape);
        for (int k = 0; k < n; ++k) {
            const int node = element.nodes[static_cast<size_t>(k)];
            if (node < 0 || static_cast<size_t>(node) >= nodeTotal) {
                fail(path, "element " + std::to_string(e) + " refers to node " +
                               std::to_string(node) + " but the model has " +
                               std::to_string(nodeTotal) + " nodes");
            }
            for (int j = 0; j < k; ++j) {
                if (element.nodes[static_cast<size_t>(j)] == node)
                    fail(path, "element " + std::to_string(e) + " uses node " +
                                   std::to_string(node) + " twice");
            }
        }
        if (element.group < 0 || static_cast<size_t>(element.group) >= model.groups.size()) {
            fail(path, "element " + std::to_string(e) + " is in group " +
                           std::to_string(element.group) + " but the model has " +
                           std::to_string(model.groups.size()) + " groups");
        }
    }
}

void validateProperties(const std::string& path, const FeModel& model) {
    for (const FeMaterial& m : model.materials) {
        const bool ok = std::isfinite(m.youngsModulus) && m.youngsModulus >= 0 &&
                        std::isfinite(m.poissonRatio) && m.poissonRatio > -1 &&
                        m.poissonRatio < 0.5 &&
                        (!m.density || (std::isfinite(*m.density) && *m.density >= 0)) &&
                        (!m.yieldStress || (std::isfinite(*m.yieldStress) && *m.yieldStress > 0));
        if (!ok) {
            fail(path,
                 "material " + quoted(m.name) +
                     " needs E >= 0, -1 < nu < 0.5, density >= 0 and yield stress > 0 (finite)");
        }
    }
    for (const FeGroup& g : model.groups) {
        if (g.material &&
            (*g.material < 0 || static_cast<size_t>(*g.material) >= model.materials.size())) {
            fail(path, "group " + quoted(g.name) + " refers to material " +
                           std::to_string(*g.material) + " but the model has " +
                           std::to_string(model.materials.size()) + " materials");
        }
        if (g.thickness && !(std::isfinite(*g.thickness) && *g.thickness > 0)) {
            fail(path, "group " + quoted(g.name) + " has thickness " +
                           std::to_string(*g.thickness) + "; it must be positive");
        }
        if (!std::isfinite(g.offset))
            fail(path, "group " + quoted(g.name) + " has a non-finite offset");
    }
}

// A deck with an analysis is run as it is: every group with elements needs a shell section
// with a real material, and gravity needs some mass to act on.
void validateAnalysis(const std::string& path, const FeModel& model) {
    std::vector<bool> used(model.groups.size(), false);
    for (const FeElement& e : model.elements) used[static_cast<size_t>(e.group)] = true;
    bool anyDensity = false;
    for (size_t i = 0; i < model.groups.size(); ++i) {
        const FeGroup& g = model.groups[i];
        if (!used[i]) continue;
        if (!g.material || !g.thickness) {
            fail(path, "group " + quoted(g.name) + " has no " +
                           (g.material ? "thickness" : "material") +
                           "; an analysis needs a material and a thickness for every group");
        }
        const FeMaterial& m = model.materials[static_cast<size_t>(*g.material)];
        if (!(m.youngsModulus > 0)) {
            fail(path, "material " + quoted(m.name) + " of group " + quoted(g.name) +
                           " has no Young's modulus; an analysis needs E > 0");
        }
        anyDensity = anyDensity || (m.density && *m.density > 0);
    }
    for (const FeLoadCase& c : model.cases) {
        for (const FeLoad& load : c.loads) {
            if (load.kind == FeLoadKind::Gravity && !anyDensity)
                fail(path,
                     "load case " + quoted(c.name) + " has gravity but no material has a density");
        }
    }
}

void validateSupportsAndLoads(const std::string& path, const FeModel& model) {
    const auto nodeInRange = [&](int n) {
        return n >= 0 && static_cast<size_t>(n) < model.nodes.size();
    };
    for (const FeSupport& s : model.supports) {
        for (size_t k = 0; k < s.nodes.size(); ++k) {
            if (!nodeInRange(s.nodes[k]))
                fail(path, "support " + quoted(s.name) + " refers to node " +
                               std::to_string(s.nodes[k]) + " but the model has " +
                               std::to_string(model.nodes.size()) + " nodes");
            if (k > 0 && s.nodes[k] <= s.nodes[k - 1])
                fail(path, "support " + quoted(s.name) + " lists its nodes out of order or twice");
        }
    }
    for (const FeLoadCase& c : model.cases) {
        const std::string where = "load case " + quoted(c.name);
        for (const FeLoad& load : c.loads) {
            for (const FeElementPressure& p : load.pressures) {
                if (p.element < 0 || static_cast<size_t>(p.element) >= model.elements.size())
                    fail(path, where + " loads element " + std::to_string(p.element) +
                                   " but the model has " + std::to_string(model.elements.size()) +
                                   " elements");
                if (!std::isfinite(p.value)) fail(path, where + " has a non-finite pressure");
            }
            for (const FeNodalForce& f : load.forces) {
                if (!nodeInRange(f.node))
                    fail(path, where + " loads node " + std::to_string(f.node) +
                                   " but the model has " + std::to_string(model.nodes.size()) +
                                   " nodes");
                if (!finite(f.force)) fail(path, where + " has a non-finite force");
            }
            if (!finite(load.acceleration)) fail(path, where + " has a non-finite acceleration");
        }
    }
}

}  // namespace

std::optional<DeckFormat> deckFormatFromPath(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".inp") return DeckFormat::Inp;
    if (ext == ".bdf") return DeckFormat::Bdf;
    if (ext == ".fem") return DeckFormat::Fem;
    return std::nullopt;
}

void validateFeModel(const std::string& path, const FeModel& model) {
    validateMesh(path, model);
    validateProperties(path, model);
    validateSupportsAndLoads(path, model);
    if (model.hasAnalysis()) validateAnalysis(path, model);
}

void writeFeModel(const std::string& path, const FeModel& model) {
    const std::optional<DeckFormat> format = deckFormatFromPath(path);
    if (!format) {
        const std::string ext = lowerExtension(path);
        fail(path, (ext.empty() ? std::string("no file extension")
                                : "unknown solver deck extension \"" + ext + "\"") +
                       " (supported: " + kSupportedDecks + ")");
    }
    validateFeModel(path, model);
    std::string text;
    switch (*format) {
        case DeckFormat::Inp:
            text = inpDeckText(model);
            break;
        case DeckFormat::Bdf:
            text = bdfText(model);
            break;
        case DeckFormat::Fem:
            text = sesamFemText(model);
            break;
    }
    writeFileAtomically(path, text);
}

}  // namespace shellforge
