#pragma once
// The lines remesh (mesh/frontal_remesh.h) cuts a region open along when no one chart holds it:
// a parameter line of a region wrapping around both directions of a torus, a latitude of a
// region round both poles of a sphere. The cut's new nodes lie at unit metric length along the
// line on the exact surface; the pieces on both sides share them.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geometry/surface.h"
#include "mesh/frontal_mesher.h"
#include "mesh/shell_mesh.h"
#include "mesh/size_field.h"

namespace shellforge::region_cut {

// Throws MeshingError "cannot remesh the region: WHAT (near WHERE)".
[[noreturn]] void refuse(const std::string& what, const Vec3& where);

// The region's boundary as directed chart edges (domain on the left, as its faces are
// counter-clockwise about S_u x S_v), with the mesh vertex of every point.
struct RegionDomain {
    FrontalDomain domain;
    std::vector<TriMesh::VertexHandle> vertexOfPoint;
    std::map<std::pair<int, int>, std::uint8_t> edgeFlags;  // by vertex indices, lower first
};

// A cut along the parameter line `radial` = at, with its new nodes (at unit metric length on the
// exact surface, `along` their other parameter). A region that wraps around both periodic
// directions (a torus less a hole) fits no planar chart: cut open there, the line bounds the band
// on both sides with the same nodes; the band wraps around the other direction only, an annulus
// in log-polar. A region round both poles: the line (a latitude) bounds both polar disks.
struct SeamCut {
    int radial = 1;
    double at = 0.0;
    std::vector<double> along;  // node parameters in [0, 1), increasing
};

// The line is chosen in the widest gap between the region's kept nodes and edges (their radial
// parameter intervals); of the two directions, the one leaving the shorter band (the smaller
// log-polar scale) when both keep a size from every kept node, else the one keeping farther;
// refused when the nearest kept node would be within half a size of it (poor elements there).
// `d`: the region's kept edges (points in any chart: their (u,v) is the shell's). Throws
// MeshingError (refuse, saying where; unitMetricNodes: too many nodes). O(the kept points)
// metric evaluations per direction, plus the line's nodes.
SeamCut chooseCut(const ShellMesh& shell, const Surface& surface, const SizeField& size, const RegionDomain& d,
                  const FrontalOptions& options);

// A region round both poles (apexes) of a surface periodic along them (a vessel head less a
// nozzle's hole) fits no one polar chart: it is cut along a line of the parameter that runs from
// pole to pole (`radial` = at: a latitude), and each side is a disk round its pole. The line lies
// in the widest gap of the kept edges' and nodes' radial intervals (`d` in (u,v), the radial
// parameter not periodic), as near the middle of the surface (radial 0.5, where both polar charts
// stretch least) as keeps a size from every kept node, else where it keeps the most. Throws
// MeshingError (refuse, naming the nearest kept node) when that is under half a size, or when
// the line's nodes are so few that its polygon in either polar chart would pass near or across
// kept nodes (a short line near a pole: chords sagging more than half the way to them), and
// from unitMetricNodes (too many nodes). O(64 x the domain's points) metric evaluations, and
// the line's nodes for each candidate tried.
SeamCut chooseLatitudeCut(const ShellMesh& shell, const Surface& surface, const SizeField& size, const RegionDomain& d,
                          int radial, const FrontalOptions& options);

}  // namespace shellforge::region_cut
