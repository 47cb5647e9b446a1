#pragma once
// Writing finite-element meshes (OBJ, STL, legacy VTK, Gmsh MSH 4.1, Abaqus INP) and reading
// triangle meshes back (OBJ, STL, MSH 4.1). The writers take a plain indexed triangle mesh, so
// this module knows nothing of OpenMesh; the model layer flattens its shells into it.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/error.h"
#include "geometry/types.h"

namespace shellforge {

// A named group of triangles: one region of one surface. Becomes a Gmsh physical group, an
// Abaqus ELSET (with *SHELL SECTION when thickness is set), an OBJ group, a VTK cell value.
struct MeshGroup {
    std::string name;
    std::optional<std::string> material;
    std::optional<double> thickness;
};

struct IndexedMesh {
    std::vector<Vec3> nodes;
    std::vector<std::array<int, 3>> triangles;  // 0-based node indices, counter-clockwise
    std::vector<int> triangleGroup;             // index into groups, one per triangle (may be empty: one group)
    std::vector<MeshGroup> groups;
    std::vector<double> triangleQuality;        // alpha per triangle (VTK cell data); may be empty
};

enum class MeshFormat { Obj, Stl, Vtk, Msh, Inp };

struct WriteOptions {
    bool stlAscii = false;   // STL is binary unless asked
    std::string title = "shellforge";
};

// Format from the extension (.obj .stl .vtk .msh .inp, case-insensitive); nullopt if unknown.
std::optional<MeshFormat> formatFromPath(const std::string& path);

// Error reading or writing a mesh file; the message names the file and, when reading, the line.
class MeshIoError : public Error {
public:
    using Error::Error;
};

// Writes `mesh` in the format of `path`'s extension. The mesh is checked first: finite node
// coordinates, triangle node indices in range, triangleGroup and triangleQuality empty or one
// per triangle, group indices in range, group thicknesses positive. Writes atomically: to a
// temporary file in the same folder, then renamed over `path`. On any failure (one of those
// checks, unknown extension, missing folder, disk full) throws MeshIoError ("cannot write
// PATH: what") and leaves no file behind and any existing file at `path` untouched. O(size);
// the whole file is built in memory before it is written.
void writeMesh(const std::string& path, const IndexedMesh& mesh, const WriteOptions& options = {});

// Reads OBJ (v/f, polygons fan-triangulated, g/o groups), STL (binary or ASCII, coincident
// vertices merged exactly) or MSH 4.1 ASCII (3-node triangles, physical groups), by the
// extension of `path`. Throws MeshIoError naming the file (and the line, for malformed text)
// when the file cannot be read, its extension is unknown or not readable (.vtk, .inp), or its
// contents are malformed. O(size).
IndexedMesh readMesh(const std::string& path);

// The same on a file's bytes already in memory (`path` gives the format by its extension and
// names the file in messages; nothing is opened). Throws as readMesh. O(data size).
IndexedMesh readMeshFromBytes(const std::string& path, std::string_view data);

// Writes `contents` to `path` atomically (temporary file + rename). Throws MeshIoError naming
// `path` and the system's reason (empty name, missing folder, no permission, disk full);
// then no temporary is left and any existing file at `path` is untouched.
void writeFileAtomically(const std::string& path, const std::string& contents);

}  // namespace shellforge
