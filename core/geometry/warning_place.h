#pragma once
// Where a warning is, kept beside its text at the place that wrote it, so a viewer can frame it
// without reading the text back. Warnings are strings (the CLI prints them as they are); a
// result with a `warnings` list may also hold a `warningPlaces` list with an entry for each
// warning that has a point, in any order.
#include <cstddef>
#include <string>
#include <vector>

#include "geometry/types.h"

namespace shellforge {

struct WarningPlace {
    std::size_t warning = 0;  // index into the result's warnings
    Vec3 point = Vec3::Zero();
    std::string surface;      // the surface the point is on; empty: the operation's surfaces
};

// Appends `text` to `warnings` and its place to `places`, so the two stay in step. O(1).
inline void addPlacedWarning(std::vector<std::string>& warnings, std::vector<WarningPlace>& places,
                             std::string text, const Vec3& point, std::string surface = {}) {
    places.push_back(WarningPlace{warnings.size(), point, std::move(surface)});
    warnings.push_back(std::move(text));
}

}  // namespace shellforge
