#include "io/fe_nodal_loads.h"

#include <cstddef>
#include <map>

namespace shellforge {
namespace {

constexpr double kTri3[] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
constexpr double kQuad4[] = {0.25, 0.25, 0.25, 0.25};
constexpr double kTri6[] = {0.0, 0.0, 0.0, 1.0 / 3, 1.0 / 3, 1.0 / 3};
constexpr double kQuad8[] = {-1.0 / 12, -1.0 / 12, -1.0 / 12, -1.0 / 12, 1.0 / 3, 1.0 / 3, 1.0 / 3, 1.0 / 3};

// Forces summed per node in node order, so a deck lists each loaded node once.
class NodalSums {
public:
    void share(const FeElement& e, const Vec3& force) {
        const double* shares = nodalShares(e.shape);
        for (int k = 0; k < nodeCount(e.shape); ++k) {
            if (shares[k] == 0.0) continue;
            add(e.nodes[std::size_t(k)], shares[k] * force);
        }
    }
    void add(int node, const Vec3& force) {
        auto [it, inserted] = m_forces.try_emplace(node, Vec3::Zero());
        it->second += force;
    }
    std::vector<FeNodalForce> forces() const {
        std::vector<FeNodalForce> out;
        out.reserve(m_forces.size());
        for (const auto& [node, force] : m_forces) out.push_back({node, force});
        return out;
    }

private:
    std::map<int, Vec3> m_forces;
};

}  // namespace

Vec3 elementAreaVector(const FeModel& model, const FeElement& element) {
    const auto& x = model.nodes;
    const auto& n = element.nodes;
    if (cornerCount(element.shape) == 3)
        return 0.5 * (x[std::size_t(n[1])] - x[std::size_t(n[0])]).cross(x[std::size_t(n[2])] - x[std::size_t(n[0])]);
    return 0.5 * (x[std::size_t(n[2])] - x[std::size_t(n[0])]).cross(x[std::size_t(n[3])] - x[std::size_t(n[1])]);
}

const double* nodalShares(ElementShape shape) {
    switch (shape) {
        case ElementShape::Tri3: return kTri3;
        case ElementShape::Tri6: return kTri6;
        case ElementShape::Quad4: return kQuad4;
        case ElementShape::Quad8: return kQuad8;
    }
    return kTri3;
}

void lumpLoadsToNodes(FeModel& model) {
    for (FeLoadCase& c : model.cases) {
        for (FeLoad& load : c.loads) {
            NodalSums sums;
            for (const FeNodalForce& f : load.forces) sums.add(f.node, f.force);
            for (const FeElementPressure& p : load.pressures) {
                const FeElement& e = model.elements[std::size_t(p.element)];
                sums.share(e, p.value * elementAreaVector(model, e));
            }
            if (load.kind == FeLoadKind::Gravity) {
                for (const FeElement& e : model.elements) {
                    const FeGroup& group = model.groups[std::size_t(e.group)];
                    if (!group.material || !group.thickness) continue;
                    const auto& rho = model.materials[std::size_t(*group.material)].density;
                    if (!rho || !(*rho > 0)) continue;  // massless: no weight, as GRAV gives
                    sums.share(e, *rho * *group.thickness * elementAreaVector(model, e).norm() * load.acceleration);
                }
                load.acceleration = Vec3::Zero();
            }
            load.pressures.clear();
            load.forces = sums.forces();
        }
    }
}

}  // namespace shellforge
