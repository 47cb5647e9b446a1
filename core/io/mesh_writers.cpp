// Mesh writers: OBJ, STL (binary/ASCII), legacy VTK, Gmsh MSH 4.1 and Abaqus INP (through the
// solver-deck writer, inp_writer.cpp).
//
// Every writer formats the whole file into one std::string with std::to_chars (shortest
// round-trip for doubles: exact on re-read, and several times faster than iostreams), then hands
// it to writeFileAtomically. The mesh is validated first, so a bad mesh never reaches the disk
// and never disturbs an existing file.
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/fe_writers.h"
#include "io/internal/file_extension.h"
#include "io/mesh_io.h"

namespace shellforge {
namespace {

constexpr std::string_view kSupportedExtensions = ".obj .stl .vtk .msh .inp";

// Append-only text buffer with fast number formatting. Numbers are formatted straight into
// the buffer behind a cursor (no temporary, no per-append size bookkeeping of std::string),
// which roughly halves the time of a large MSH export compared with std::string::append.
class TextBuffer {
public:
    explicit TextBuffer(size_t reserveBytes) { text_.resize(std::max<size_t>(reserveBytes, 64)); }

    TextBuffer& put(std::string_view s) {
        ensure(s.size());
        std::memcpy(text_.data() + used_, s.data(), s.size());
        used_ += s.size();
        return *this;
    }
    TextBuffer& put(char c) {
        ensure(1);
        text_[used_++] = c;
        return *this;
    }
    TextBuffer& putDouble(double v) { return putNumber(v); }
    TextBuffer& putFloat(float v) { return putNumber(v); }
    TextBuffer& putInt(long long v) { return putNumber(v); }

    // The text written so far; the buffer is consumed.
    std::string take() {
        text_.resize(used_);
        used_ = 0;
        return std::move(text_);
    }

private:
    static constexpr size_t kLongestNumber = 32;  // "-1.2345678901234567e-308" and the like

    template <typename T>
    TextBuffer& putNumber(T v) {
        ensure(kLongestNumber);
        char* at = text_.data() + used_;
        auto result = std::to_chars(at, at + kLongestNumber, v);
        used_ += static_cast<size_t>(result.ptr - at);
        return *this;
    }
    void ensure(size_t n) {
        if (used_ + n > text_.size()) text_.resize(std::max(2 * text_.size(), used_ + n));
    }

    std::string text_;
    size_t used_ = 0;
};

// The mesh with its groups made explicit: at least one group, a group index per triangle, and
// the triangles listed group by group (stable), which OBJ, MSH and INP all need.
struct GroupedMesh {
    const IndexedMesh& mesh;
    std::vector<MeshGroup> groups;
    std::vector<int> groupOf;        // per triangle
    std::vector<int> order;          // triangle indices sorted by group, stable
    std::vector<size_t> groupStart;  // groups.size()+1 offsets into order
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw MeshIoError("cannot write " + path + ": " + what);
}

// Rejects anything that would produce a file other programs misread: out-of-range indices,
// non-finite coordinates, per-triangle arrays of the wrong length.
void validate(const std::string& path, const IndexedMesh& mesh) {
    const size_t nodeCount = mesh.nodes.size();
    if (nodeCount > static_cast<size_t>(std::numeric_limits<int>::max()))
        fail(path, "too many nodes");
    for (size_t i = 0; i < nodeCount; ++i) {
        const Vec3& p = mesh.nodes[i];
        if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
            fail(path, "node " + std::to_string(i) + " has a non-finite coordinate");
    }
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        for (int n : mesh.triangles[t]) {
            if (n < 0 || static_cast<size_t>(n) >= nodeCount) {
                fail(path, "triangle " + std::to_string(t) + " refers to node " +
                               std::to_string(n) + " but the mesh has " +
                               std::to_string(nodeCount) + " nodes");
            }
        }
    }
    if (!mesh.triangleGroup.empty() && mesh.triangleGroup.size() != mesh.triangles.size()) {
        fail(path, "triangleGroup has " + std::to_string(mesh.triangleGroup.size()) +
                       " entries for " + std::to_string(mesh.triangles.size()) + " triangles");
    }
    if (!mesh.triangleQuality.empty() && mesh.triangleQuality.size() != mesh.triangles.size()) {
        fail(path, "triangleQuality has " + std::to_string(mesh.triangleQuality.size()) +
                       " entries for " + std::to_string(mesh.triangles.size()) + " triangles");
    }
    const size_t groupCount = std::max<size_t>(mesh.groups.size(), 1);
    for (size_t t = 0; t < mesh.triangleGroup.size(); ++t) {
        int g = mesh.triangleGroup[t];
        if (g < 0 || static_cast<size_t>(g) >= groupCount) {
            fail(path, "triangle " + std::to_string(t) + " is in group " + std::to_string(g) +
                           " but the mesh has " + std::to_string(mesh.groups.size()) + " groups");
        }
    }
    for (const MeshGroup& group : mesh.groups) {
        if (group.thickness && !(std::isfinite(*group.thickness) && *group.thickness > 0)) {
            fail(path, "group \"" + group.name + "\" has thickness " +
                           std::to_string(*group.thickness) + "; it must be positive");
        }
    }
}

GroupedMesh groupMesh(const IndexedMesh& mesh) {
    GroupedMesh g{mesh, mesh.groups, {}, {}, {}};
    if (g.groups.empty()) g.groups.push_back(MeshGroup{"default", std::nullopt, std::nullopt});
    const size_t n = mesh.triangles.size();
    g.groupOf = mesh.triangleGroup.empty() ? std::vector<int>(n, 0) : mesh.triangleGroup;
    // Counting sort: linear and stable, which keeps triangle order inside each group.
    g.groupStart.assign(g.groups.size() + 1, 0);
    for (int group : g.groupOf) ++g.groupStart[group + 1];
    for (size_t i = 1; i < g.groupStart.size(); ++i) g.groupStart[i] += g.groupStart[i - 1];
    g.order.resize(n);
    std::vector<size_t> next(g.groupStart.begin(), g.groupStart.end() - 1);
    for (size_t t = 0; t < n; ++t) g.order[next[g.groupOf[t]]++] = static_cast<int>(t);
    return g;
}

// One line of text: a name must not break the line structure of any format.
std::string singleLine(std::string_view s) {
    std::string out(s);
    for (char& c : out) {
        if (c == '\n' || c == '\r' || c == '\t' || c == '\0') c = ' ';
    }
    return out;
}

Vec3 triangleNormal(const IndexedMesh& mesh, const std::array<int, 3>& tri) {
    const Vec3& a = mesh.nodes[tri[0]];
    Vec3 n = (mesh.nodes[tri[1]] - a).cross(mesh.nodes[tri[2]] - a);
    double len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

// ---------------------------------------------------------------------------------------------
// Wavefront OBJ

std::string writeObj(const GroupedMesh& g, const WriteOptions& options) {
    const IndexedMesh& mesh = g.mesh;
    TextBuffer out(mesh.nodes.size() * 64 + mesh.triangles.size() * 32 + 256);
    out.put("# ").put(singleLine(options.title)).put(" (written by ShellForge)\n");
    for (const Vec3& p : mesh.nodes) {
        out.put("v ").putDouble(p.x()).put(' ').putDouble(p.y()).put(' ').putDouble(p.z());
        out.put('\n');
    }
    for (size_t group = 0; group < g.groups.size(); ++group) {
        std::string name = singleLine(g.groups[group].name);
        out.put("g ").put(name.empty() ? std::string("default") : name).put('\n');
        for (size_t k = g.groupStart[group]; k < g.groupStart[group + 1]; ++k) {
            const auto& tri = mesh.triangles[g.order[k]];
            out.put("f ").putInt(tri[0] + 1).put(' ').putInt(tri[1] + 1).put(' ');
            out.putInt(tri[2] + 1).put('\n');
        }
    }
    return out.take();
}

// ---------------------------------------------------------------------------------------------
// STL

void putLittleEndian(char*& p, uint32_t v) {
    for (int i = 0; i < 4; ++i) *p++ = static_cast<char>((v >> (8 * i)) & 0xffu);
}

void putFloatLE(char*& p, float f) { putLittleEndian(p, std::bit_cast<uint32_t>(f)); }

std::string writeStlBinary(const std::string& path, const IndexedMesh& mesh,
                           const WriteOptions& options) {
    if (mesh.triangles.size() > std::numeric_limits<uint32_t>::max())
        fail(path, "too many triangles for binary STL");
    std::string out(84 + 50 * mesh.triangles.size(), '\0');
    // The header must not start with "solid", or readers would take the file for ASCII STL.
    std::string header = "ShellForge binary STL: " + singleLine(options.title);
    header.resize(80, ' ');
    std::memcpy(out.data(), header.data(), 80);
    char* p = out.data() + 80;
    putLittleEndian(p, static_cast<uint32_t>(mesh.triangles.size()));
    for (const auto& tri : mesh.triangles) {
        Vec3 n = triangleNormal(mesh, tri);
        for (int i = 0; i < 3; ++i) putFloatLE(p, static_cast<float>(n[i]));
        for (int v : tri) {
            const Vec3& x = mesh.nodes[v];
            for (int i = 0; i < 3; ++i) putFloatLE(p, static_cast<float>(x[i]));
        }
        *p++ = 0;  // attribute byte count
        *p++ = 0;
    }
    return out;
}

std::string writeStlAscii(const IndexedMesh& mesh, const WriteOptions& options) {
    TextBuffer out(mesh.triangles.size() * 200 + 256);
    std::string name = singleLine(options.title);
    out.put("solid ").put(name).put('\n');
    auto putVec = [&](const Vec3& v) {
        out.putFloat(static_cast<float>(v.x())).put(' ');
        out.putFloat(static_cast<float>(v.y())).put(' ');
        out.putFloat(static_cast<float>(v.z())).put('\n');
    };
    for (const auto& tri : mesh.triangles) {
        out.put("  facet normal ");
        putVec(triangleNormal(mesh, tri));
        out.put("    outer loop\n");
        for (int v : tri) {
            out.put("      vertex ");
            putVec(mesh.nodes[v]);
        }
        out.put("    endloop\n  endfacet\n");
    }
    out.put("endsolid ").put(name).put('\n');
    return out.take();
}

// ---------------------------------------------------------------------------------------------
// Legacy VTK

std::string writeVtk(const GroupedMesh& g, const WriteOptions& options) {
    const IndexedMesh& mesh = g.mesh;
    const size_t m = mesh.triangles.size();
    TextBuffer out(mesh.nodes.size() * 64 + m * 48 + 512);
    std::string title = singleLine(options.title);
    if (title.size() > 255) title.resize(255);  // the legacy format caps the title line at 256
    out.put("# vtk DataFile Version 3.0\n").put(title.empty() ? "shellforge" : title);
    out.put("\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ").putInt(mesh.nodes.size());
    out.put(" double\n");
    for (const Vec3& p : mesh.nodes) {
        out.putDouble(p.x()).put(' ').putDouble(p.y()).put(' ').putDouble(p.z()).put('\n');
    }
    out.put("CELLS ").putInt(m).put(' ').putInt(4 * m).put('\n');
    for (const auto& tri : mesh.triangles) {
        out.put("3 ").putInt(tri[0]).put(' ').putInt(tri[1]).put(' ').putInt(tri[2]).put('\n');
    }
    out.put("CELL_TYPES ").putInt(m).put('\n');
    for (size_t t = 0; t < m; ++t) out.put("5\n");  // VTK_TRIANGLE
    out.put("CELL_DATA ").putInt(m).put('\n');
    out.put("SCALARS region int 1\nLOOKUP_TABLE default\n");
    for (int group : g.groupOf) out.putInt(group).put('\n');
    if (!mesh.triangleQuality.empty()) {
        out.put("SCALARS quality double 1\nLOOKUP_TABLE default\n");
        for (double q : mesh.triangleQuality) out.putDouble(q).put('\n');
    }
    return out.take();
}

// ---------------------------------------------------------------------------------------------
// Gmsh MSH 4.1 ASCII
//
// One discrete surface entity per group (tag = group index + 1), each carrying one physical
// group of the same tag. MSH 4.1 attaches every node to an entity, so each node goes in the
// block of the group whose triangle uses it first (nodes used by no triangle go to the first
// group); elements refer to nodes by global tag, so sharing nodes across entities is valid.
// Node tags are node index + 1 and element tags triangle index + 1, so numbering survives a
// round trip.

std::string mshName(std::string_view name) {
    std::string out = singleLine(name);
    std::replace(out.begin(), out.end(), '"', '\'');  // MSH has no escape for quotes
    return out;
}

std::string writeMsh(const GroupedMesh& g) {
    const IndexedMesh& mesh = g.mesh;
    const size_t groupCount = g.groups.size();
    const size_t nodeCount = mesh.nodes.size();

    std::vector<int> owner(nodeCount, -1);
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        for (int v : mesh.triangles[t]) {
            if (owner[v] < 0) owner[v] = g.groupOf[t];
        }
    }
    for (int& o : owner) {
        if (o < 0) o = 0;
    }
    // Nodes bucketed by owning group (counting sort keeps index order inside a block).
    std::vector<size_t> nodeStart(groupCount + 1, 0);
    for (int o : owner) ++nodeStart[o + 1];
    for (size_t i = 1; i <= groupCount; ++i) nodeStart[i] += nodeStart[i - 1];
    std::vector<int> nodeOrder(nodeCount);
    {
        std::vector<size_t> next(nodeStart.begin(), nodeStart.end() - 1);
        for (size_t v = 0; v < nodeCount; ++v) nodeOrder[next[owner[v]]++] = static_cast<int>(v);
    }

    // Bounding box of each entity: the nodes of its triangles and the nodes it owns.
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<Vec3> boxMin(groupCount, Vec3::Constant(inf));
    std::vector<Vec3> boxMax(groupCount, Vec3::Constant(-inf));
    auto grow = [&](size_t group, const Vec3& p) {
        boxMin[group] = boxMin[group].cwiseMin(p);
        boxMax[group] = boxMax[group].cwiseMax(p);
    };
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        for (int v : mesh.triangles[t]) grow(g.groupOf[t], mesh.nodes[v]);
    }
    for (size_t v = 0; v < nodeCount; ++v) grow(owner[v], mesh.nodes[v]);

    TextBuffer out(nodeCount * 72 + mesh.triangles.size() * 36 + groupCount * 160 + 512);
    out.put("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");

    out.put("$PhysicalNames\n").putInt(groupCount).put('\n');
    for (size_t i = 0; i < groupCount; ++i) {
        out.put("2 ").putInt(i + 1).put(" \"").put(mshName(g.groups[i].name)).put("\"\n");
    }
    out.put("$EndPhysicalNames\n");

    out.put("$Entities\n0 0 ").putInt(groupCount).put(" 0\n");
    for (size_t i = 0; i < groupCount; ++i) {
        bool empty = boxMin[i].x() > boxMax[i].x();
        Vec3 lo = empty ? Vec3::Zero() : boxMin[i];
        Vec3 hi = empty ? Vec3::Zero() : boxMax[i];
        out.putInt(i + 1);
        for (int k = 0; k < 3; ++k) out.put(' ').putDouble(lo[k]);
        for (int k = 0; k < 3; ++k) out.put(' ').putDouble(hi[k]);
        // one physical tag (= entity tag), no bounding curves
        out.put(" 1 ").putInt(i + 1).put(" 0\n");
    }
    out.put("$EndEntities\n");

    size_t nodeBlocks = 0;
    for (size_t i = 0; i < groupCount; ++i) nodeBlocks += nodeStart[i + 1] > nodeStart[i];
    out.put("$Nodes\n").putInt(nodeBlocks).put(' ').putInt(nodeCount).put(' ');
    out.putInt(nodeCount ? 1 : 0).put(' ').putInt(nodeCount).put('\n');
    for (size_t i = 0; i < groupCount; ++i) {
        size_t begin = nodeStart[i], end = nodeStart[i + 1];
        if (begin == end) continue;
        out.put("2 ").putInt(i + 1).put(" 0 ").putInt(end - begin).put('\n');
        for (size_t k = begin; k < end; ++k) out.putInt(nodeOrder[k] + 1).put('\n');
        for (size_t k = begin; k < end; ++k) {
            const Vec3& p = mesh.nodes[nodeOrder[k]];
            out.putDouble(p.x()).put(' ').putDouble(p.y()).put(' ').putDouble(p.z()).put('\n');
        }
    }
    out.put("$EndNodes\n");

    const size_t m = mesh.triangles.size();
    size_t elementBlocks = 0;
    for (size_t i = 0; i < groupCount; ++i) elementBlocks += g.groupStart[i + 1] > g.groupStart[i];
    out.put("$Elements\n").putInt(elementBlocks).put(' ').putInt(m).put(' ');
    out.putInt(m ? 1 : 0).put(' ').putInt(m).put('\n');
    for (size_t i = 0; i < groupCount; ++i) {
        size_t begin = g.groupStart[i], end = g.groupStart[i + 1];
        if (begin == end) continue;
        out.put("2 ").putInt(i + 1).put(" 2 ").putInt(end - begin).put('\n');  // 2 = triangle
        for (size_t k = begin; k < end; ++k) {
            int t = g.order[k];
            const auto& tri = mesh.triangles[t];
            out.putInt(t + 1).put(' ').putInt(tri[0] + 1).put(' ').putInt(tri[1] + 1).put(' ');
            out.putInt(tri[2] + 1).put('\n');
        }
    }
    out.put("$EndElements\n");
    return out.take();
}

using file_extension::lowerExtension;

}  // namespace

// Here rather than in fe_writers.cpp: writeMesh needs it, and fe_writers.cpp's dispatch would
// pull every deck writer into programs that only write meshes.
FeModel feModelFromMesh(const IndexedMesh& mesh, const std::string& title) {
    FeModel model;
    model.title = title;
    model.nodes = mesh.nodes;
    const std::vector<MeshGroup> groups =
        mesh.groups.empty() ? std::vector<MeshGroup>{MeshGroup{"default", std::nullopt, std::nullopt}} : mesh.groups;
    for (const MeshGroup& g : groups) {
        FeGroup group{g.name, std::nullopt, g.thickness, 0.0};
        if (g.material) {
            int index = 0;
            while (static_cast<size_t>(index) < model.materials.size() &&
                   model.materials[static_cast<size_t>(index)].name != *g.material)
                ++index;
            if (static_cast<size_t>(index) == model.materials.size())
                model.materials.push_back(FeMaterial{*g.material, 0.0, 0.0, {}, {}});
            group.material = index;
        }
        model.groups.push_back(group);
    }
    model.elements.reserve(mesh.triangles.size());
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        FeElement e;
        e.shape = ElementShape::Tri3;
        for (int k = 0; k < 3; ++k) e.nodes[static_cast<size_t>(k)] = mesh.triangles[t][static_cast<size_t>(k)];
        e.group = mesh.triangleGroup.empty() ? 0 : mesh.triangleGroup[t];
        model.elements.push_back(e);
    }
    return model;
}

std::optional<MeshFormat> formatFromPath(const std::string& path) {
    std::string ext = lowerExtension(path);
    if (ext == ".obj") return MeshFormat::Obj;
    if (ext == ".stl") return MeshFormat::Stl;
    if (ext == ".vtk") return MeshFormat::Vtk;
    if (ext == ".msh") return MeshFormat::Msh;
    if (ext == ".inp") return MeshFormat::Inp;
    return std::nullopt;
}

void writeMesh(const std::string& path, const IndexedMesh& mesh, const WriteOptions& options) {
    std::optional<MeshFormat> format = formatFromPath(path);
    if (!format) {
        std::string ext = lowerExtension(path);
        fail(path, (ext.empty() ? std::string("no file extension")
                                : "unknown mesh format extension \"" + ext + "\"") +
                       " (supported: " + std::string(kSupportedExtensions) + ")");
    }
    validate(path, mesh);
    std::string contents;
    switch (*format) {
        case MeshFormat::Obj:
            contents = writeObj(groupMesh(mesh), options);
            break;
        case MeshFormat::Stl:
            contents = options.stlAscii ? writeStlAscii(mesh, options)
                                        : writeStlBinary(path, mesh, options);
            break;
        case MeshFormat::Vtk:
            contents = writeVtk(groupMesh(mesh), options);
            break;
        case MeshFormat::Msh:
            contents = writeMsh(groupMesh(mesh));
            break;
        case MeshFormat::Inp:
            // One INP writer: the mesh-only deck is the FE model's deck without an analysis.
            contents = inpDeckText(feModelFromMesh(mesh, options.title));
            break;
    }
    writeFileAtomically(path, contents);
}

}  // namespace shellforge
