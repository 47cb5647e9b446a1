#pragma once
// Sketch-and-extrude (Mezentsev & Woehler, see README References): a closed base stroke
// imprinted on a mesh becomes the ring B; a silhouette profile (a 2D screen stroke with its
// camera, or points already in 3D) is swept to place scaled copies of B; the faces inside B are
// removed, the rings sewn, the top closed and the result optimized. "in" digs a cavity instead
// of growing a boss.
#include <array>
#include <optional>
#include <vector>

#include "geometry/error.h"
#include "geometry/screen_camera.h"
#include "geometry/surface.h"
#include "mesh/mesh_checkpoint.h"
#include "mesh/quality.h"
#include "mesh/shell_mesh.h"
#include "ops/extrude_direction.h"

namespace shellforge {

// The camera a screen stroke was drawn with. Matrices are column-major (OpenGL/GLM order);
// stroke points are window pixels, origin top left, y down (as Qt mouse events), so
// ndc = (2 px / w - 1, 1 - 2 py / h).
struct ExtrudeProfile {
    std::vector<Vec2> stroke;  // screen points, with camera
    std::optional<ScreenCamera> camera;
    std::vector<Vec3> points;  // or: the profile already in 3D (then stroke is empty)
};

struct ExtrudeOptions {
    double tolerance = 1e-9;
    double targetLength = 0.0;  // 0: the mean edge length of the mesh around the base ring
    bool optimize = true;
};

struct ExtrudeResult {
    int facesAdded = 0, facesRemoved = 0;
    int rings = 0;              // ring copies placed by the sweep
    std::vector<Vec3> profile;  // the profile in 3D as used (on its projection plane)
    double targetLength = 0.0;
    double imprintSeconds = 0.0, sweepSeconds = 0.0, optimizeSeconds = 0.0, totalSeconds = 0.0;
    QualityStats quality;  // of the faces made or changed, after optimization
};

class ExtrudeError : public Error {
public:
    using Error::Error;
};

// Extrudes `mesh` in place: imprints `base` (a closed loop; a repeated closing point is
// dropped) as the ring B, sweeps the profile over it towards `direction` (out: along the mean
// normal of B, a boss; in: against it, a cavity) and optimizes the new faces and the mesh around
// B towards options.targetLength (0: the mean edge length of the faces nearest to the base).
//
// Strokes drawn by hand are conditioned first (geometry/stroke.h), the same way for the GUI and
// a replayed file, which stores them raw: the base's overshoot or small loop at the close is
// trimmed, and unless it is already even and smooth (as a scripted one is, which is then used as
// it is) it is smoothed and resampled to the mesh's local edge length; a silhouette is smoothed
// between its corners, its drawn-straight pieces made straight, a piece within 6 degrees of the
// base's direction made level (a flat top stays one flat region), its ends put on B with their
// neighbours, and its sweep advances both walkers unless the profile clearly turns. A profile of
// straight segments (a scripted one) is used as it is.
//
// Takes: `surface`, the mesh's exact surface, or nullptr for a faceted mesh. The profile is
// either a screen stroke with its camera or points in 3D (not both); its ends must lie near two
// points of B on opposite sides, and the rest on the extrusion's side (a profile drawn on the
// other side of the surface is mirrored). Preconditions: as imprintStroke's; with
// `checkpoint`, it was opened on this mesh and is still open.
//
// Returns the counts, the profile as used (in its plane), the stage timings and the quality of
// the faces made or changed. The new vertices are off the surface ((u,v) NaN), B's edges and
// the rings at the profile's sharp corners carry EdgeOnTrimming, and the regions are found
// again (B separates the deck from the wall).
//
// Throws ExtrudeError (what and where) on an open or self-crossing base ring, a base point
// farther than half an edge from the mesh ("off the surface"), a ring that does not enclose a
// part of the surface, a bad camera or a profile seen edge-on, a profile whose ends are far from
// the ring or that folds back, a non-finite input or a negative target length. A failure at any
// stage (checks, imprint, sweep, optimization) leaves the mesh exactly as it was: elements,
// handles, flags, regions and R-tree contents. With `checkpoint`, every change is handed to it
// and the caller commits or restores it (restoring after a success undoes the whole
// extrusion); without, the extrusion opens its own.
//
// Cost: local to B, the new faces and the optimization zone around them (the mesh is not
// copied), plus O(faces) for counting the faces and finding the regions again (with
// `checkpoint`, two more passes over the faces' regions, for the relabelled ones).
ExtrudeResult extrude(ShellMesh& mesh, const Surface* surface, const std::vector<Vec3>& base,
                      const ExtrudeProfile& profile, ExtrudeDirection direction,
                      const ExtrudeOptions& options, MeshCheckpoint* checkpoint = nullptr);

}  // namespace shellforge
