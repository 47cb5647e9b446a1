#pragma once
// The finite-element model the solver decks are written from (Abaqus/CalculiX INP, Nastran BDF,
// Sesam FEM): nodes, shell elements of one to eight nodes, element groups with their material,
// thickness and offset, support node sets and load cases resolved to elements and nodes. Plain
// data: the model layer (model/fe_assembly.h, model/analysis.h) builds it from an evaluation,
// and this module writes it without knowing meshes or surfaces.
//
// Numbering: nodes and elements are 0-based here; every writer numbers them 1..N in this order
// (no gaps, increasing), so a solver's node n is nodes[n - 1] and its element e elements[e - 1].
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/types.h"

namespace shellforge {

// Shell element shapes. Node order: the corners counter-clockwise about the element normal
// (right-hand rule), then for Tri6/Quad8 the mid-side nodes of edges (0,1), (1,2), (2,0) or
// (0,1), (1,2), (2,3), (3,0) -- the order of Abaqus S6/S8R and Nastran CTRIA6/CQUAD8.
enum class ElementShape { Tri3, Tri6, Quad4, Quad8 };

// How a deck carries pressures and gravity: as element loads the solver integrates (*DLOAD,
// PLOAD4/GRAV, Sesam's element loads), or as the nodal forces they are equivalent to
// (io/fe_nodal_loads.h), which the solver applies exactly as the report sums them.
enum class DeckLoads { Element, Nodal };

constexpr int nodeCount(ElementShape shape) {
    switch (shape) {
        case ElementShape::Tri3: return 3;
        case ElementShape::Tri6: return 6;
        case ElementShape::Quad4: return 4;
        case ElementShape::Quad8: return 8;
    }
    return 0;
}
constexpr int cornerCount(ElementShape shape) {
    return shape == ElementShape::Tri3 || shape == ElementShape::Tri6 ? 3 : 4;
}

struct FeElement {
    ElementShape shape = ElementShape::Tri3;
    std::array<int, 8> nodes{};  // first nodeCount(shape) used, 0-based
    int group = 0;               // index into FeModel::groups
};

// Isotropic linear elastic material, SI or whatever consistent units the model uses.
struct FeMaterial {
    std::string name;
    double youngsModulus = 0.0;           // E
    double poissonRatio = 0.0;            // nu
    std::optional<double> density;        // rho (needed by gravity loads)
    std::optional<double> yieldStress;    // written where the format has a place for it
};

// One region of one surface ("<surface>_r<id>"): an Abaqus ELSET, a Nastran PSHELL property, a
// Sesam set. A group with material and thickness has a shell section; groups without one are
// written as mesh only (a deck with an analysis refuses them before writing: fe_assembly.h).
struct FeGroup {
    std::string name;
    std::optional<int> material;      // index into FeModel::materials
    std::optional<double> thickness;  // > 0
    double offset = 0.0;              // reference surface's distance from the mid-surface, along the normal
};

// Nodes held in some of their six degrees of freedom (1-3 translations x, y, z; 4-6 rotations
// about x, y, z), in global axes.
struct FeSupport {
    std::string name;                 // e.g. "SUPPORT1"
    std::vector<int> nodes;           // 0-based, increasing, no duplicates
    std::array<bool, 6> dofs{};       // dofs[k]: degree of freedom k+1 is held at zero
};

// A uniform pressure on one element: the load is `value` times the element's area acting along
// the element's normal (right-hand rule of its corner order). Each writer converts this to its
// format's sign convention (CalculiX/Abaqus *DLOAD P on shells and Nastran PLOAD4 both act along
// the normal, as CalculiX confirms: tests/core/test_fe_writers.cpp).
struct FeElementPressure {
    int element = 0;
    double value = 0.0;
};

struct FeNodalForce {
    int node = 0;
    Vec3 force = Vec3::Zero();
};

enum class FeLoadKind { Pressure, Hydrostatic, Gravity, Force };

// One load of a case, resolved: pressures per element, forces per node, or a gravity field
// acting on every element with a density (mass = rho x thickness x area).
struct FeLoad {
    FeLoadKind kind = FeLoadKind::Pressure;
    std::vector<FeElementPressure> pressures;  // Pressure, Hydrostatic
    std::vector<FeNodalForce> forces;          // Force
    Vec3 acceleration = Vec3::Zero();          // Gravity
    Vec3 total = Vec3::Zero();                 // resultant force, for the report's equilibrium check
};

struct FeLoadCase {
    std::string name;  // "LOAD1" when the model names none
    std::vector<FeLoad> loads;
};

struct FeModel {
    std::string title = "shellforge";
    std::vector<Vec3> nodes;
    std::vector<FeElement> elements;  // grouped: elements of one group are contiguous, groups in order
    std::vector<FeGroup> groups;
    std::vector<FeMaterial> materials;
    std::vector<FeSupport> supports;
    std::vector<FeLoadCase> cases;    // empty: a mesh-only file (no steps, no loads)

    bool hasAnalysis() const { return !supports.empty() || !cases.empty(); }
};

}  // namespace shellforge
