#pragma once
// Which faceted Boolean, in a header of its own so that plain model data (model/operations.h)
// can name it without pulling in the Boolean itself (ops/mesh_boolean.h includes this).

namespace shellforge {

// Difference is the first operand minus the second.
enum class BooleanOperation { Union, Intersection, Difference };

}  // namespace shellforge
