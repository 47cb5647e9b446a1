#pragma once
// Reading faceted files (STL, OBJ, OFF, PLY, VRML 2.0, DXF) as they are written: every point
// and every polygon of the file, in the file's order, nothing welded, oriented or dropped. The
// repair (mesh/facet_repair) does the rest and reports what it changed.
#include <string>
#include <string_view>

#include "io/mesh_io.h"  // MeshIoError
#include "io/polygon_soup.h"

namespace shellforge {

// Reads `path` by its extension, case-insensitive:
//   .stl  ASCII or binary (binary when the size is 84 + 50 x the header's triangle count, even
//         if the header starts with "solid"); every facet corner is a point of its own
//   .obj  v and f lines (v, v/vt, v/vt/vn, v//vn; negative indices relative to the end)
//   .off  OFF, COFF, NOFF, CNOFF, STOFF headers; extra per-vertex and per-face data ignored
//   .ply  ASCII and binary (either byte order); x y z of any numeric type, a face list named
//         vertex_indices or vertex_index; every other property and element skipped
//   .wrl  (or .vrml) VRML 2.0: IndexedFaceSet in Shape, under Transform and the grouping
//         nodes, DEF/USE; points in world coordinates (one copy per use); other nodes skipped
//   .dxf  ASCII DXF: 3DFACE, POLYLINE polyface and polygon meshes, MESH, in model space;
//         blocks expanded where INSERT (and MINSERT's grid) places them
// Not read: VRML Inline (other files) and the ccw flag (faces stay as written), binary DXF,
// OFF in 4 or n dimensions and binary OFF.
// The result has at least one polygon, every polygon 3 or more corners, every corner a valid
// index into points, every point finite; polygonPlace gives the line (text formats, 1-based)
// or byte offset (binary STL and PLY) where each polygon starts.
// Throws MeshIoError naming the file and the line or byte offset, the field and what was
// expected: unknown extension, unreadable or empty file, binary DXF, truncated data, a count
// larger than the data, an index out of range, a non-finite number, no polygons at all.
// O(file size) time; memory about the file plus the soup (the file is read whole). Counts in
// headers are checked against the file size before anything is allocated for them.
PolygonSoup readPolygonSoup(const std::string& path);

// The same on a file's bytes already in memory: `path` chooses the format by its extension and
// names the file in messages; nothing is opened. Throws as readPolygonSoup. O(data size).
PolygonSoup readPolygonSoupFromBytes(const std::string& path, std::string_view data);

}  // namespace shellforge
