#pragma once
// What an engineer attaches to a region of a meshed surface and the solver receives. Plain
// data, so the model (model/model.h) and the GUI can hold it without the mesh library.
#include <optional>
#include <string>

namespace shellforge {

// The side of a region the sea is on, for hydrostatic loads: along the surface normal
// S_u x S_v, or opposite it. Unset: the side facing away from the model's interior.
enum class WettedSide { Normal, Opposite };

struct RegionAttributes {
    std::optional<std::string> material;  // a name of the model's "materials"
    std::optional<double> thickness;      // > 0
    std::optional<double> offset;         // reference surface's distance from the mid-surface
    std::optional<WettedSide> wetted;
    bool operator==(const RegionAttributes&) const = default;
};

}  // namespace shellforge
