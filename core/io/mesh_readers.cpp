// Mesh readers: Wavefront OBJ, STL (binary and ASCII) and Gmsh MSH 4.1 ASCII.
//
// Files are read whole into memory and parsed with std::from_chars. Input is untrusted: every
// index and count is checked before use, counts from headers are never trusted for allocation,
// and every problem becomes a MeshIoError of the form "file:line: what was expected".
#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "io/internal/text_scan.h"
#include "io/mesh_io.h"

namespace shellforge {
namespace {

using text_scan::equalsIgnoreCase;
using text_scan::Lexer;
using text_scan::parseDouble;
using text_scan::parseFloat;
using text_scan::parseInt;
using text_scan::Places;
using text_scan::readLittleEndian32;

constexpr std::string_view kReadableExtensions = ".obj .stl .msh";

// Groups looked up by name, created on first use so that names which never get a triangle
// (an OBJ "o" line followed by "g" lines, say) do not become empty groups.
class GroupTable {
public:
    explicit GroupTable(IndexedMesh& mesh) : mesh_(mesh) {}
    int indexOf(const std::string& name) {
        auto [it, inserted] = byName_.try_emplace(name, static_cast<int>(mesh_.groups.size()));
        if (inserted) mesh_.groups.push_back(MeshGroup{name, std::nullopt, std::nullopt});
        return it->second;
    }

private:
    IndexedMesh& mesh_;
    std::unordered_map<std::string, int> byName_;
};

// ---------------------------------------------------------------------------------------------
// Wavefront OBJ

IndexedMesh readObj(const std::string& path, std::string_view text) {
    IndexedMesh mesh;
    GroupTable groups(mesh);
    const Places places(path, Places::Style::PathColon);
    Lexer lex(places, text);
    std::string groupName = "default";
    int group = -1;  // resolved lazily at the first face after a g/o line
    std::vector<int> polygon;
    static const char* const kAxis[] = {"the x coordinate of a vertex", "the y coordinate",
                                        "the z coordinate"};

    while (!lex.atEnd()) {
        std::string_view keyword = lex.nextOnLine();
        if (keyword == "v") {
            Vec3 p;
            for (int k = 0; k < 3; ++k) {
                std::string_view token = lex.nextOnLine();
                if (!parseDouble(token, p[k]))
                    lex.fail("expected " + std::string(kAxis[k]) + ", found " +
                             lex.describe(token));
            }
            if (mesh.nodes.size() >= static_cast<size_t>(std::numeric_limits<int>::max()))
                lex.fail("too many vertices");
            mesh.nodes.push_back(p);  // an optional w or vertex colour is ignored
        } else if (keyword == "f") {
            polygon.clear();
            for (std::string_view token = lex.nextOnLine(); !token.empty() && token[0] != '#';
                 token = lex.nextOnLine()) {
                // "a", "a/b", "a/b/c", "a//c": only the position index matters here.
                std::string_view index = token.substr(0, token.find('/'));
                long long i;
                if (!parseInt(index, i))
                    lex.fail("expected a vertex index in a face, found " + lex.describe(token));
                const long long defined = static_cast<long long>(mesh.nodes.size());
                if (i == 0) lex.fail("vertex index 0 in a face (OBJ indices start at 1)");
                long long resolved = i > 0 ? i - 1 : defined + i;  // negative: relative to end
                if (resolved < 0 || resolved >= defined) {
                    lex.fail("face refers to vertex " + std::to_string(i) + " but only " +
                             std::to_string(defined) + " vertices are defined");
                }
                polygon.push_back(static_cast<int>(resolved));
            }
            if (polygon.size() < 3) {
                lex.fail("a face needs at least 3 vertices, found " +
                         std::to_string(polygon.size()));
            }
            if (group < 0) group = groups.indexOf(groupName);
            // Fan triangulation: exact for the convex polygons exporters write.
            for (size_t k = 1; k + 1 < polygon.size(); ++k) {
                mesh.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
                mesh.triangleGroup.push_back(group);
            }
        } else if (keyword == "g" || keyword == "o") {
            std::string_view name = lex.restOfLine();
            groupName = name.empty() ? "default" : std::string(name);
            group = -1;
        }
        // Everything else (vn, vt, usemtl, mtllib, s, l, comments, blank lines) is not needed
        // for a triangle mesh.
        lex.skipLine();
    }
    return mesh;
}

// ---------------------------------------------------------------------------------------------
// STL

// Exactly coincident vertices are merged; -0 and +0 are the same point.
struct FloatPoint {
    std::array<uint32_t, 3> bits;
    bool operator==(const FloatPoint&) const = default;
};

struct FloatPointHash {
    size_t operator()(const FloatPoint& p) const {
        uint64_t h = 0x9e3779b97f4a7c15ull;
        for (uint32_t b : p.bits) {
            h ^= b;
            h *= 0xff51afd7ed558ccdull;
            h ^= h >> 32;
        }
        return static_cast<size_t>(h);
    }
};

class VertexMerger {
public:
    explicit VertexMerger(IndexedMesh& mesh) : mesh_(mesh) {}
    int add(const std::array<float, 3>& x) {
        FloatPoint key;
        for (int k = 0; k < 3; ++k) key.bits[k] = std::bit_cast<uint32_t>(x[k] == 0 ? 0.0f : x[k]);
        auto [it, inserted] = index_.try_emplace(key, static_cast<int>(mesh_.nodes.size()));
        if (inserted) mesh_.nodes.emplace_back(x[0], x[1], x[2]);
        return it->second;
    }
    void reserve(size_t n) { index_.reserve(n); }

private:
    IndexedMesh& mesh_;
    std::unordered_map<FloatPoint, int, FloatPointHash> index_;
};

IndexedMesh readStlBinary(const std::string& path, std::string_view data, uint32_t count) {
    IndexedMesh mesh;
    mesh.groups.push_back(MeshGroup{"default", std::nullopt, std::nullopt});
    mesh.triangles.reserve(count);
    mesh.triangleGroup.assign(count, 0);
    VertexMerger merger(mesh);
    merger.reserve(count / 2 + 16);
    const auto* p = reinterpret_cast<const unsigned char*>(data.data()) + 84;
    for (uint32_t t = 0; t < count; ++t, p += 50) {
        std::array<int, 3> tri;
        for (int v = 0; v < 3; ++v) {
            std::array<float, 3> x;
            for (int k = 0; k < 3; ++k) {
                x[k] = std::bit_cast<float>(readLittleEndian32(p + 12 + 12 * v + 4 * k));
                if (!std::isfinite(x[k])) {
                    throw MeshIoError(path + ": triangle " + std::to_string(t + 1) +
                                      " has a vertex coordinate that is not a finite number");
                }
            }
            tri[v] = merger.add(x);
        }
        mesh.triangles.push_back(tri);
    }
    return mesh;
}

IndexedMesh readStlAscii(const std::string& path, std::string_view text) {
    IndexedMesh mesh;
    GroupTable groups(mesh);
    VertexMerger merger(mesh);
    const Places places(path, Places::Style::PathColon);
    Lexer lex(places, text);
    std::vector<int> loop;

    lex.expect("solid");
    for (;;) {  // one iteration per solid; each solid becomes a group
        std::string_view name = lex.restOfLine();
        int group = groups.indexOf(name.empty() ? "default" : std::string(name));
        for (;;) {
            std::string_view token = lex.next();
            if (equalsIgnoreCase(token, "endsolid")) break;
            if (!equalsIgnoreCase(token, "facet")) {
                lex.fail("expected \"facet\" or \"endsolid\", found " + lex.describe(token));
            }
            lex.expect("normal");
            for (int k = 0; k < 3; ++k) lex.number("a facet normal component");
            lex.expect("outer");
            lex.expect("loop");
            loop.clear();
            for (;;) {
                std::string_view keyword = lex.next();
                if (equalsIgnoreCase(keyword, "endloop")) break;
                if (!equalsIgnoreCase(keyword, "vertex"))
                    lex.fail("expected \"vertex\" or \"endloop\", found " + lex.describe(keyword));
                std::array<float, 3> x;
                for (int k = 0; k < 3; ++k) {
                    std::string_view token = lex.next();
                    if (!parseFloat(token, x[k]))
                        lex.fail("expected a vertex coordinate, found " + lex.describe(token));
                }
                loop.push_back(merger.add(x));
            }
            if (loop.size() < 3) {
                lex.fail("a facet needs at least 3 vertices, found " + std::to_string(loop.size()));
            }
            for (size_t k = 1; k + 1 < loop.size(); ++k) {
                mesh.triangles.push_back({loop[0], loop[k], loop[k + 1]});
                mesh.triangleGroup.push_back(group);
            }
            lex.expect("endfacet");
        }
        lex.restOfLine();  // the name after endsolid is optional and not checked
        std::string_view token = lex.next();
        if (token.empty()) break;
        if (!equalsIgnoreCase(token, "solid"))
            lex.fail("expected \"solid\" or the end of the file, found " + lex.describe(token));
    }
    return mesh;
}

bool startsWithSolid(std::string_view data) {
    size_t i = 0;
    while (i < data.size() &&
           (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) {
        ++i;
    }
    return data.size() - i >= 5 && equalsIgnoreCase(data.substr(i, 5), "solid");
}

IndexedMesh readStl(const std::string& path, std::string_view data) {
    // Binary when the size matches the triangle count exactly: some binary exporters start
    // the header with "solid" too, so the size check must come first.
    if (data.size() >= 84) {
        uint32_t count =
            readLittleEndian32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
        uint64_t expected = 84 + 50 * uint64_t{count};
        if (data.size() == expected) return readStlBinary(path, data, count);
        if (startsWithSolid(data)) return readStlAscii(path, data);
        throw MeshIoError(path + ": not a valid binary STL: the header announces " +
                          std::to_string(count) + " triangles (" + std::to_string(expected) +
                          " bytes) but the file has " + std::to_string(data.size()) + " bytes" +
                          (data.size() < expected ? " (truncated?)" : ""));
    }
    if (startsWithSolid(data)) return readStlAscii(path, data);
    throw MeshIoError(path + ": not an STL file: " + std::to_string(data.size()) +
                      " bytes is too short for binary STL (84 at least) and the text does not "
                      "start with \"solid\"");
}

// ---------------------------------------------------------------------------------------------
// Gmsh MSH 4.1 ASCII

struct MshTriangle {
    long long tag;
    std::array<int, 3> nodes;
    int group;
};

class MshReader {
public:
    MshReader(const std::string& path, std::string_view text)
        : path_(path),
          places_(path, Places::Style::PathColon),
          lex_(places_, text),
          groups_(mesh_) {}

    IndexedMesh read() {
        bool sawFormat = false;
        for (std::string_view section = lex_.next(); !section.empty(); section = lex_.next()) {
            if (section[0] != '$') {
                lex_.fail("expected a section such as $Nodes, found " + lex_.describe(section));
            }
            if (!sawFormat && section != "$MeshFormat") {
                lex_.fail("expected $MeshFormat at the start of the file, found " +
                          lex_.describe(section));
            }
            if (section == "$MeshFormat") {
                readFormat();
                sawFormat = true;
            } else if (section == "$PhysicalNames") {
                readPhysicalNames();
            } else if (section == "$Entities") {
                readEntities();
            } else if (section == "$Nodes") {
                readNodes();
            } else if (section == "$Elements") {
                readElements();
            } else {
                skipSection(section);
            }
        }
        if (!sawFormat) throw MeshIoError(path_ + ": empty file, expected $MeshFormat");
        finish();
        return std::move(mesh_);
    }

private:
    void expectEnd(std::string_view endTag) {
        std::string_view token = lex_.next();
        if (token != endTag) {
            lex_.fail("expected " + std::string(endTag) + ", found " + lex_.describe(token));
        }
    }

    void readFormat() {
        std::string_view version = lex_.next();
        if (version != "4.1") {
            lex_.fail("unsupported MSH version " + lex_.describe(version) +
                      " (only MSH 4.1 ASCII is read; re-save with Gmsh)");
        }
        long long fileType = lex_.integer("the file type (0 = ASCII)");
        if (fileType != 0) lex_.fail("binary MSH is not supported; save the mesh as ASCII");
        lex_.integer("the data size");
        expectEnd("$EndMeshFormat");
    }

    void readPhysicalNames() {
        size_t n = lex_.count("the number of physical names");
        for (size_t i = 0; i < n; ++i) {
            long long dim = lex_.integer("the dimension of a physical name");
            long long tag = lex_.integer("a physical tag");
            std::string name = lex_.quoted("a physical name");
            // Only surface groups carry triangles; the groups are created now so that they
            // keep the file's order (and survive even when empty).
            if (dim == 2 && !physicalGroup_.count(tag)) physicalGroup_[tag] = groups_.indexOf(name);
        }
        expectEnd("$EndPhysicalNames");
    }

    void readEntities() {
        size_t counts[4];
        counts[0] = lex_.count("the number of points");
        counts[1] = lex_.count("the number of curves");
        counts[2] = lex_.count("the number of surfaces");
        counts[3] = lex_.count("the number of volumes");
        for (int dim = 0; dim < 4; ++dim) {
            for (size_t i = 0; i < counts[dim]; ++i) {
                long long tag = lex_.integer("an entity tag");
                int coordinates = dim == 0 ? 3 : 6;
                for (int k = 0; k < coordinates; ++k) lex_.number("an entity bounding box value");
                size_t physicals = lex_.count("the number of physical tags");
                for (size_t k = 0; k < physicals; ++k) {
                    long long physical = lex_.integer("a physical tag");
                    if (k == 0) entityPhysical_[{dim, tag}] = physical;
                }
                if (dim > 0) {
                    size_t bounding = lex_.count("the number of bounding entities");
                    for (size_t k = 0; k < bounding; ++k) lex_.integer("a bounding entity tag");
                }
            }
        }
        expectEnd("$EndEntities");
    }

    void readNodes() {
        size_t blocks = lex_.count("the number of node blocks");
        size_t total = lex_.count("the number of nodes");
        lex_.integer("the minimum node tag");
        lex_.integer("the maximum node tag");
        // Every node takes at least 8 bytes of text, which caps what a lying header can reserve.
        nodeTags_.reserve(std::min(total, lex_.remainingBytes() / 8));
        mesh_.nodes.reserve(std::min(total, lex_.remainingBytes() / 8));
        std::vector<long long> blockTags;
        for (size_t b = 0; b < blocks; ++b) {
            long long dim = lex_.integer("the entity dimension of a node block");
            lex_.integer("the entity tag of a node block");
            long long parametric = lex_.integer("the parametric flag of a node block");
            size_t n = lex_.count("the number of nodes in the block");
            if (dim < 0 || dim > 3) lex_.fail("entity dimension must be 0 to 3");
            if (parametric != 0 && parametric != 1) lex_.fail("parametric flag must be 0 or 1");
            const int values = 3 + (parametric ? static_cast<int>(dim) : 0);
            blockTags.clear();
            for (size_t i = 0; i < n; ++i) blockTags.push_back(lex_.integer("a node tag"));
            for (size_t i = 0; i < n; ++i) {
                Vec3 p;
                p.x() = lex_.number("the x coordinate of a node");
                p.y() = lex_.number("the y coordinate of a node");
                p.z() = lex_.number("the z coordinate of a node");
                for (int k = 3; k < values; ++k) lex_.number("a parametric coordinate");
                nodeTags_.push_back(blockTags[i]);
                mesh_.nodes.push_back(p);
            }
        }
        if (nodeTags_.size() != total) {
            lex_.fail("the $Nodes header announces " + std::to_string(total) +
                      " nodes but the blocks hold " + std::to_string(nodeTags_.size()));
        }
        expectEnd("$EndNodes");
        indexNodes();
    }

    // Orders the nodes by tag, so a file written by writeMesh (node tag = index + 1, blocks
    // per entity) comes back in its original order, and builds the tag lookup.
    void indexNodes() {
        const size_t n = nodeTags_.size();
        std::vector<size_t> order(n);
        for (size_t i = 0; i < n; ++i) order[i] = i;
        if (!std::is_sorted(nodeTags_.begin(), nodeTags_.end())) {
            std::stable_sort(order.begin(), order.end(),
                             [&](size_t a, size_t b) { return nodeTags_[a] < nodeTags_[b]; });
            std::vector<long long> tags(n);
            std::vector<Vec3> nodes(n);
            for (size_t i = 0; i < n; ++i) {
                tags[i] = nodeTags_[order[i]];
                nodes[i] = mesh_.nodes[order[i]];
            }
            nodeTags_ = std::move(tags);
            mesh_.nodes = std::move(nodes);
        }
        for (size_t i = 1; i < n; ++i) {
            if (nodeTags_[i] == nodeTags_[i - 1]) {
                lex_.fail("node tag " + std::to_string(nodeTags_[i]) +
                          " is defined more than once in $Nodes");
            }
        }
        nodesIndexed_ = true;
    }

    int nodeIndex(long long tag) const {
        if (!nodeTags_.empty() && tag >= nodeTags_.front()) {
            // Unsigned difference: tags come from the file and may be anywhere in the range.
            unsigned long long guess = static_cast<unsigned long long>(tag) -
                                       static_cast<unsigned long long>(nodeTags_.front());
            if (guess < nodeTags_.size() && nodeTags_[guess] == tag)
                return static_cast<int>(guess);  // dense numbering: no search
        }
        auto it = std::lower_bound(nodeTags_.begin(), nodeTags_.end(), tag);
        if (it == nodeTags_.end() || *it != tag) return -1;
        return static_cast<int>(it - nodeTags_.begin());
    }

    int groupForEntity(int dim, long long tag) {
        auto entity = entityPhysical_.find({dim, tag});
        if (entity != entityPhysical_.end()) {
            long long physical = entity->second;
            auto it = physicalGroup_.find(physical);
            if (it != physicalGroup_.end()) return it->second;
            int group = groups_.indexOf("physical_" + std::to_string(physical));
            physicalGroup_[physical] = group;
            return group;
        }
        // No physical group: each entity becomes its own group.
        return groups_.indexOf("surface_" + std::to_string(tag));
    }

    void readElements() {
        if (!nodesIndexed_) lex_.fail("$Elements comes before $Nodes");
        size_t blocks = lex_.count("the number of element blocks");
        size_t total = lex_.count("the number of elements");
        lex_.integer("the minimum element tag");
        lex_.integer("the maximum element tag");
        size_t seen = 0;
        for (size_t b = 0; b < blocks; ++b) {
            long long dim = lex_.integer("the entity dimension of an element block");
            long long entity = lex_.integer("the entity tag of an element block");
            long long type = lex_.integer("the element type of an element block");
            size_t n = lex_.count("the number of elements in the block");
            int group = type == 2 ? groupForEntity(static_cast<int>(dim), entity) : -1;
            for (size_t i = 0; i < n; ++i, ++seen) {
                long long tag = lex_.integer("an element tag");
                // Element lists are line-based: one element per line, so elements of types
                // this reader skips need no table of node counts.
                if (type != 2) {
                    lex_.skipLine();
                    continue;
                }
                MshTriangle tri{tag, {}, group};
                int k = 0;
                for (std::string_view token = lex_.nextOnLine(); !token.empty();
                     token = lex_.nextOnLine(), ++k) {
                    long long nodeTag;
                    if (!parseInt(token, nodeTag))
                        lex_.fail("expected a node tag of element " + std::to_string(tag) +
                                  ", found " + lex_.describe(token));
                    if (k >= 3) {
                        lex_.fail("triangle element " + std::to_string(tag) +
                                  " has more than 3 node tags");
                    }
                    int index = nodeIndex(nodeTag);
                    if (index < 0) {
                        lex_.fail("element " + std::to_string(tag) + " refers to node " +
                                  std::to_string(nodeTag) + ", which is not in $Nodes");
                    }
                    tri.nodes[k] = index;
                }
                if (k != 3) {
                    lex_.fail("triangle element " + std::to_string(tag) + " has " +
                              std::to_string(k) + " node tags, expected 3");
                }
                triangles_.push_back(tri);
            }
        }
        if (seen != total) {
            lex_.fail("the $Elements header announces " + std::to_string(total) +
                      " elements but the blocks hold " + std::to_string(seen));
        }
        expectEnd("$EndElements");
    }

    void skipSection(std::string_view section) {
        std::string endTag = "$End" + std::string(section.substr(1));
        int startLine = lex_.line();
        for (std::string_view token = lex_.next(); token != endTag; token = lex_.next()) {
            if (token.empty()) {
                throw MeshIoError(path_ + ":" + std::to_string(startLine) + ": section " +
                                  std::string(section) + " has no " + endTag);
            }
        }
    }

    void finish() {
        // Element tags give the triangle order (writeMesh lists them group by group).
        auto byTag = [](const MshTriangle& a, const MshTriangle& b) { return a.tag < b.tag; };
        if (!std::is_sorted(triangles_.begin(), triangles_.end(), byTag))
            std::stable_sort(triangles_.begin(), triangles_.end(), byTag);
        mesh_.triangles.reserve(triangles_.size());
        mesh_.triangleGroup.reserve(triangles_.size());
        for (const MshTriangle& t : triangles_) {
            mesh_.triangles.push_back(t.nodes);
            mesh_.triangleGroup.push_back(t.group);
        }
    }

    const std::string& path_;
    Places places_;
    Lexer lex_;
    IndexedMesh mesh_;
    GroupTable groups_;
    std::vector<long long> nodeTags_;  // parallel to mesh_.nodes
    bool nodesIndexed_ = false;
    std::map<std::pair<int, long long>, long long> entityPhysical_;  // (dim, tag) -> physical
    std::unordered_map<long long, int> physicalGroup_;               // physical tag -> group
    std::vector<MshTriangle> triangles_;
};

// The format of `path`'s extension if it is one readMesh reads; throws MeshIoError otherwise.
MeshFormat checkedReadableFormat(const std::string& path) {
    std::optional<MeshFormat> format = formatFromPath(path);
    if (!format) {
        std::string ext = std::filesystem::path(path).extension().string();
        throw MeshIoError("cannot read " + path + ": " +
                          (ext.empty() ? std::string("no file extension")
                                       : "unknown mesh format extension \"" + ext + "\"") +
                          " (readable: " + std::string(kReadableExtensions) + ")");
    }
    if (*format == MeshFormat::Vtk || *format == MeshFormat::Inp) {
        throw MeshIoError("cannot read " + path + ": reading " +
                          std::filesystem::path(path).extension().string() +
                          " files is not supported (readable: " + std::string(kReadableExtensions) +
                          ")");
    }
    return *format;
}

}  // namespace

IndexedMesh readMesh(const std::string& path) {
    // The extension is checked before the file is opened, so a wrong one is named as such.
    checkedReadableFormat(path);
    return readMeshFromBytes(path, text_scan::readWholeFile(Places(path, Places::Style::PathColon)));
}

IndexedMesh readMeshFromBytes(const std::string& path, std::string_view data) {
    switch (checkedReadableFormat(path)) {
        case MeshFormat::Obj:
            return readObj(path, data);
        case MeshFormat::Stl:
            return readStl(path, data);
        case MeshFormat::Msh:
            return MshReader(path, data).read();
        default:
            break;
    }
    return {};
}

}  // namespace shellforge
