#pragma once
// Primitives placed by clicks on the work plane (the GUI's Create panel): the points clicked so
// far give a SurfaceSpec, the same entry a typed dialog or a file gives, so it is checked by
// EditableDocument::addSurface as the reader checks a file. Plain geometry, no Qt.
//
//   plane     2 points: opposite corners of a rectangle in the work plane
//   cylinder  3: base centre, a point on the rim (radius), the height (a point along the normal)
//   cone      4: base centre, a base rim point, the height, a point giving the top radius
//   sphere    2: centre, a point on the sphere (radius)
//   torus     3: centre, a point on the tube's centre circle (major radius), a point giving the
//              minor radius (its distance from that circle)
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/types.h"
#include "model/model.h"
#include "model/work_plane.h"

namespace shellforge {

// Points that fix a primitive of `kind` (table above); 0 for a kind that is not placed by
// clicks (Coons, mesh, ...). O(1).
int placementPointCount(SurfaceKind kind);

// Whether the point after the `given` ones is a height along the work plane's normal through
// the first point (cylinder and cone: the third) rather than a point of the plane. O(1).
bool placementPointIsHeight(SurfaceKind kind, int given);

// The point of the line through `base` along unit `axis` nearest to the ray origin + t direction:
// where a click "along the normal" lands. When the ray runs parallel to the line (cosine above
// 1 - 1e-12, a unitless bound), the ray origin's projection on the line. Never throws. O(1).
Vec3 nearestOnLineToRay(const Vec3& base, const Vec3& axis, const Vec3& rayOrigin,
                        const Vec3& direction);

// The surface that `points` (at least 1, at most placementPointCount(kind); the first ones in
// the work plane) give, named `name`, with the default segments of the primitive dialog.
// Values not yet clicked take sizes from those that are (a preview while placing): radius 4
// grid steps when only the centre is given, height 2 radii, cone top radius half the base,
// torus minor radius a quarter of the major. A negative height (clicked below the plane) turns
// the axis to -normal. The result is not checked (a rim clicked on the centre gives radius 0:
// addSurface refuses it with the reader's message). Throws GeometryError for a kind that is
// not placed by clicks or a points count outside [1, placementPointCount]. O(1).
SurfaceSpec placedPrimitive(SurfaceKind kind, const WorkPlane& plane,
                            const std::vector<Vec3>& points, const std::string& name);

// Line segments outlining a primitive (circles of `circleSegments` chords, a few generators,
// the rectangle of a plane) for a preview drawing. Empty for kinds without an outline here.
// O(circleSegments).
std::vector<std::vector<Vec3>> primitiveOutline(const SurfaceSpec& surface, int circleSegments = 48);

}  // namespace shellforge
