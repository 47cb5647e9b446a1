// ASCII DXF: the faceted entities of model space (3DFACE, POLYLINE polyface and polygon meshes
// with their VERTEX records, MESH), blocks expanded where INSERT places them, paper space
// skipped. Written by hand rather than with dxflib or DIME (Debian's libdxflib-dev, libdime-dev;
// not measured here): the format is a code line and a value line per group and these entities
// are specified by a few dozen codes, so a reader that knows the line of every group (for the
// messages and polygonPlace) is smaller than an adapter to either library's callbacks; dxflib is
// GPL (QCAD's) and DIME's Debian package is a 2011 snapshot.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/internal/soup_readers.h"
#include "io/internal/text_scan.h"

namespace shellforge::soup_readers {
namespace {

using text_scan::Places;

struct DxfPair {
    int code = 0;
    std::string_view value;
    long line = 0;  // of the group code
};

// An entity: its type (the value of its 0 group) and the groups up to the next 0 group.
struct DxfEntity {
    std::string_view type;
    long line = 0;
    std::vector<DxfPair> groups;
};

struct DxfBlock {
    Vec3 base = Vec3::Zero();
    long line = 0;
    std::vector<DxfEntity> entities;
};

// INSERTs copy blocks, nested ones exponentially often: what they would emit is bounded first,
// to this many groups more than the file holds.
constexpr uint64_t kMaxExpansion = 50'000'000;
constexpr int kMaxInsertDepth = 100;

class DxfReader {
public:
    DxfReader(const Places& places, std::string_view text)
        : places_(places), p_(text.data()), end_(text.data() + text.size()) {}

    PolygonSoup read() {
        soup_.format = "DXF";
        DxfPair pair;
        while (nextPair(pair)) {
            if (pair.code != 0 || pair.value != "SECTION") continue;
            const long line = pair.line;
            if (!nextPair(pair)) break;
            if (pair.code == 2 && pair.value == "ENTITIES")
                entities_ = entityList(line, "ENDSEC", "the ENTITIES section");
            if (pair.code == 2 && pair.value == "BLOCKS") readBlocks(line);
        }
        limit_ = kMaxExpansion + pairs_;
        if (cost(entities_, 0) > limit_) {
            throw MeshIoError(places_.file(
                "the drawing, with every INSERT expanded, would hold more than " +
                std::to_string(limit_) + " groups (" + std::to_string(pairs_) + " in the file)"));
        }
        emit(entities_, Eigen::Affine3d::Identity(), true);
        return std::move(soup_);
    }

private:
    // One group: a code line and a value line, both trimmed. False at the end of the file.
    bool nextPair(DxfPair& pair) {
        if (havePending_) {
            havePending_ = false;
            pair = pending_;
            return true;
        }
        std::string_view code = nextLine();
        if (p_ >= end_ && code.empty()) return false;
        pair.line = line_;
        long long value = 0;
        if (!text_scan::parseInt(code, value) || value < -5 || value > 1071)
            fail(pair.line,
                 "expected a group code (an integer 0 to 1071), found " + text_scan::show(code));
        if (p_ >= end_)
            fail(pair.line,
                 "the file ends after group code " + std::to_string(value) + ", before its value");
        pair.code = static_cast<int>(value);
        pair.value = nextLine();
        ++pairs_;
        return true;
    }

    std::string_view nextLine() {
        const char* start = p_;
        while (p_ < end_ && *p_ != '\n') ++p_;
        const char* stop = p_;
        if (p_ < end_) ++p_;
        ++line_;
        while (start < stop && text_scan::Lexer::isSpace(*start)) ++start;
        while (stop > start && text_scan::Lexer::isSpace(stop[-1])) --stop;
        return {start, static_cast<size_t>(stop - start)};
    }

    [[noreturn]] void fail(long line, const std::string& what) const {
        throw MeshIoError(places_.line(line, what));
    }

    // The next entity (ENDSEC, ENDBLK and SEQEND included), false at the end of the file. The
    // pair ending it (the next 0 group) is kept pending.
    bool nextEntity(DxfEntity& entity) {
        DxfPair pair;
        if (!nextPair(pair)) return false;
        if (pair.code != 0)
            fail(pair.line, "expected an entity (group code 0), found group code " +
                                std::to_string(pair.code));
        entity.type = pair.value;
        entity.line = pair.line;
        entity.groups.clear();
        while (nextPair(pair)) {
            if (pair.code == 0) {
                pending_ = pair;
                havePending_ = true;
                break;
            }
            entity.groups.push_back(pair);
        }
        return true;
    }

    // The entities up to `end` (ENDSEC, or ENDBLK in a block) of what opened at `line`.
    std::vector<DxfEntity> entityList(long line, std::string_view end, const std::string& what) {
        std::vector<DxfEntity> list;
        DxfEntity entity;
        for (;;) {
            if (!nextEntity(entity)) fail(line, what + " has no " + std::string(end));
            if (entity.type == end) return list;
            if (entity.type == "ENDSEC") fail(line, what + " has no " + std::string(end));
            list.push_back(entity);
        }
    }

    // BLOCK (name 2, base point 10/20/30), its entities, ENDBLK; up to ENDSEC.
    void readBlocks(long sectionLine) {
        DxfEntity entity;
        for (;;) {
            if (!nextEntity(entity)) fail(sectionLine, "the BLOCKS section has no ENDSEC");
            if (entity.type == "ENDSEC") return;
            if (entity.type != "BLOCK") continue;
            DxfBlock block;
            block.line = entity.line;
            std::string_view name;
            for (const DxfPair& g : entity.groups) {
                if (g.code == 2) name = g.value;
                if (g.code == 10 || g.code == 20 || g.code == 30)
                    block.base[g.code / 10 - 1] = real(g);
            }
            block.entities =
                entityList(entity.line, "ENDBLK", "the BLOCK " + text_scan::show(name));
            blocks_[name] = std::move(block);
        }
    }

    // Paper space (group 67 = 1) is a drawing sheet, not the model.
    bool inPaperSpace(const DxfEntity& e) const {
        for (const DxfPair& g : e.groups) {
            if (g.code == 67) return integer(g) == 1;
        }
        return false;
    }

    void emit(const std::vector<DxfEntity>& list, const Eigen::Affine3d& toWorld, bool model) {
        for (size_t i = 0; i < list.size(); ++i) {
            const DxfEntity& e = list[i];
            if (model && inPaperSpace(e)) continue;
            if (e.type == "3DFACE") {
                face3d(e, toWorld);
            } else if (e.type == "POLYLINE") {
                polyline(list, i, toWorld);
            } else if (e.type == "MESH") {
                mesh(e, toWorld);
            } else if (e.type == "INSERT") {
                insert(e, toWorld);
            }
            // LWPOLYLINE, LINE, TEXT, ATTRIB, ... carry no facets.
        }
    }

    double real(const DxfPair& pair) const {
        double value;
        const text_scan::NumberRead read = text_scan::readNumber(pair.value, value);
        if (read == text_scan::NumberRead::NotFinite)
            fail(pair.line + 1, "coordinate " + text_scan::show(pair.value) + " (group " +
                                    std::to_string(pair.code) + ") is not a finite number");
        if (read != text_scan::NumberRead::Ok)
            fail(pair.line + 1, "expected a number for group " + std::to_string(pair.code) +
                                    ", found " + text_scan::show(pair.value));
        return value;
    }

    long long integer(const DxfPair& pair) const {
        long long value;
        if (!text_scan::parseInt(pair.value, value))
            fail(pair.line + 1, "expected an integer for group " + std::to_string(pair.code) +
                                    ", found " + text_scan::show(pair.value));
        return value;
    }

    // Corner k's coordinate axis a is group 10 + k + 10 a (10/20/30 .. 13/23/33).
    void face3d(const DxfEntity& e, const Eigen::Affine3d& toWorld) {
        Vec3 corner[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
        bool fourth = false;
        for (const DxfPair& g : e.groups) {
            if (g.code < 10 || g.code > 33 || g.code % 10 > 3) continue;
            corner[g.code % 10][g.code / 10 - 1] = real(g);
            if (g.code % 10 == 3) fourth = true;
        }
        // A triangle is written with its fourth corner equal to its third.
        const int n = fourth && corner[3] != corner[2] ? 4 : 3;
        if (soup_.points.size() + 4 > kMaxIndex) fail(e.line, "too many points");
        for (int k = 0; k < n; ++k) {
            soup_.corners.push_back(static_cast<int>(soup_.points.size()));
            soup_.points.push_back(toWorld * corner[k]);
        }
        closePolygon(places_, soup_, e.line);
    }

    long long flags(const DxfEntity& e) const {
        for (const DxfPair& g : e.groups) {
            if (g.code == 70) return integer(g);
        }
        return 0;
    }

    // POLYLINE then VERTEX entities then SEQEND. A polyface mesh (flag 64) has coordinate
    // vertices (flags 64 | 128) and face records (128: corners 71..74, 1-based, negative for an
    // invisible edge, 0 for none); a polygon mesh (flag 16) has M x N vertices (71, 72), row by
    // row. Other polylines are lines: their vertices are skipped.
    void polyline(const std::vector<DxfEntity>& list, size_t& i, const Eigen::Affine3d& toWorld) {
        const DxfEntity& start = list[i];
        const long long kind = flags(start);
        const bool polyface = (kind & 64) != 0;
        const bool grid = !polyface && (kind & 16) != 0;
        const size_t base = soup_.points.size();
        const size_t firstPolygon = soup_.polygonCount();
        for (++i;; ++i) {
            if (i == list.size()) fail(start.line, "the POLYLINE has no SEQEND");
            const DxfEntity& v = list[i];
            if (v.type == "SEQEND") break;
            if (v.type != "VERTEX")
                fail(v.line, "expected VERTEX or SEQEND after the POLYLINE of line " +
                                 std::to_string(start.line) + ", found " + text_scan::show(v.type));
            const long long f = flags(v);
            if (grid || (polyface && (f & 128) && (f & 64))) {
                coordinateVertex(v, toWorld);
            } else if (polyface && (f & 128)) {
                polyfaceFace(v, base);
            }
        }
        if (grid) gridFaces(start, kind, base);
        // Face records may precede coordinates in a careless writer: indices are checked now.
        const size_t vertices = soup_.points.size() - base;
        for (size_t k = firstPolygon; k < soup_.polygonCount(); ++k) {
            for (int c = soup_.offsets[k]; c < soup_.offsets[k + 1]; ++c) {
                if (static_cast<size_t>(soup_.corners[c]) - base < vertices) continue;
                fail(soup_.polygonPlace[k],
                     "face record refers to vertex " + std::to_string(soup_.corners[c] - base + 1) +
                         " but the polyface mesh has " + std::to_string(vertices) + " vertices");
            }
        }
    }

    // The quads of an M x N polygon mesh, vertex (m, n) at m * N + n, wrapping around in M
    // (flag 1) and in N (flag 32) when closed; placed at the POLYLINE's line.
    void gridFaces(const DxfEntity& start, long long kind, size_t base) {
        long long rows = 0, columns = 0;
        for (const DxfPair& g : start.groups) {
            if (g.code == 71) rows = integer(g);
            if (g.code == 72) columns = integer(g);
        }
        const size_t vertices = soup_.points.size() - base;
        // rows <= vertices / columns first: the product of two garbage counts must not wrap.
        if (rows < 0 || columns < 0 ||
            (columns > 0 && static_cast<unsigned long long>(rows) > vertices / columns) ||
            static_cast<unsigned long long>(rows) * columns != vertices)
            fail(start.line, "a polygon mesh of " + std::to_string(rows) + " x " +
                                 std::to_string(columns) + " vertices (groups 71, 72) has " +
                                 std::to_string(vertices));
        if (rows < 2 || columns < 2) return;
        const long long m = (kind & 1) ? rows : rows - 1;
        const long long n = (kind & 32) ? columns : columns - 1;
        auto at = [&](long long r, long long c) {
            return static_cast<int>(base + static_cast<size_t>((r % rows) * columns + c % columns));
        };
        for (long long r = 0; r < m; ++r) {
            for (long long c = 0; c < n; ++c) {
                for (int corner : {at(r, c), at(r, c + 1), at(r + 1, c + 1), at(r + 1, c)})
                    soup_.corners.push_back(corner);
                closePolygon(places_, soup_, start.line);
            }
        }
    }

    void coordinateVertex(const DxfEntity& v, const Eigen::Affine3d& toWorld) {
        Vec3 p = Vec3::Zero();
        for (const DxfPair& g : v.groups) {
            if (g.code == 10 || g.code == 20 || g.code == 30) p[g.code / 10 - 1] = real(g);
        }
        if (soup_.points.size() >= kMaxIndex) fail(v.line, "too many points");
        soup_.points.push_back(toWorld * p);
    }

    void polyfaceFace(const DxfEntity& v, size_t base) {
        int corners = 0;
        for (const DxfPair& g : v.groups) {
            if (g.code < 71 || g.code > 74) continue;
            const long long index = std::llabs(integer(g));
            if (index == 0) continue;
            if (index > static_cast<long long>(kMaxIndex - base))
                fail(g.line + 1, "vertex index out of range");
            soup_.corners.push_back(static_cast<int>(base + static_cast<size_t>(index) - 1));
            ++corners;
        }
        if (corners < 3)
            fail(v.line, "a polyface face record with " + std::to_string(corners) +
                             " corners (3 or 4 expected)");
        closePolygon(places_, soup_, v.line);
    }

    // MESH (AutoCAD 2010): 92 vertex count, the vertices (10/20/30), 93 face list size, then 90
    // values: per face its corner count and that many 0-based indices.
    void mesh(const DxfEntity& e, const Eigen::Affine3d& toWorld) {
        const std::vector<DxfPair>& g = e.groups;
        const size_t base = soup_.points.size();
        size_t i = 0;
        while (i < g.size() && g[i].code != 92) ++i;
        if (i == g.size()) fail(e.line, "a MESH without its vertex count (group 92)");
        const long long vertices = integer(g[i++]);
        if (vertices < 0 || static_cast<unsigned long long>(vertices) > (g.size() - i) / 3)
            fail(g[i - 1].line,
                 "MESH vertex count " + std::to_string(vertices) + " is more than its groups hold");
        if (soup_.points.size() + static_cast<size_t>(vertices) > kMaxIndex)
            fail(e.line, "too many points");
        for (long long k = 0; k < vertices; ++k, i += 3) {
            if (g[i].code != 10 || g[i + 1].code != 20 || g[i + 2].code != 30)
                fail(g[i].line,
                     "expected the groups 10, 20, 30 of MESH vertex " + std::to_string(k + 1));
            soup_.points.push_back(toWorld * Vec3(real(g[i]), real(g[i + 1]), real(g[i + 2])));
        }
        while (i < g.size() && g[i].code != 93) ++i;
        if (i == g.size()) fail(e.line, "a MESH without its face list (group 93)");
        const long long size = integer(g[i++]);
        if (size < 0 || static_cast<unsigned long long>(size) > g.size() - i)
            fail(g[i - 1].line,
                 "MESH face list size " + std::to_string(size) + " is more than its groups hold");
        const size_t end = i + static_cast<size_t>(size);
        for (size_t k = i; k < end; ++k) {
            if (g[k].code != 90)
                fail(g[k].line, "expected group 90 in the MESH face list, found group " +
                                    std::to_string(g[k].code));
        }
        while (i < end) {
            const long place = g[i].line;
            const long long n = integer(g[i++]);
            if (n < 3 || static_cast<unsigned long long>(n) > end - i)
                fail(place, "a MESH face of " + std::to_string(n) +
                                " corners (3 or more, within the list, expected)");
            for (long long k = 0; k < n; ++k, ++i) {
                const long long index = integer(g[i]);
                if (index < 0 || index >= vertices)
                    fail(g[i].line, "MESH face index " + std::to_string(index) +
                                        " is out of range (" + std::to_string(vertices) +
                                        " vertices, indices start at 0)");
                soup_.corners.push_back(static_cast<int>(base + static_cast<size_t>(index)));
            }
            closePolygon(places_, soup_, place);
        }
    }

    struct InsertFields {
        std::string_view block;
        Vec3 at = Vec3::Zero();
        Vec3 scale = Vec3::Ones();
        double degrees = 0;
        Vec3 normal = Vec3::UnitZ();
        long long columns = 1, rows = 1;  // MINSERT's grid
        double columnSpacing = 0, rowSpacing = 0;
    };

    InsertFields insertFields(const DxfEntity& e) const {
        InsertFields f;
        for (const DxfPair& g : e.groups) {
            const int c = g.code;
            if (c == 2) f.block = g.value;
            if (c == 10 || c == 20 || c == 30) f.at[c / 10 - 1] = real(g);
            if (c >= 41 && c <= 43) f.scale[c - 41] = real(g);
            if (c == 50) f.degrees = real(g);
            if (c == 210 || c == 220 || c == 230) f.normal[(c - 210) / 10] = real(g);
            if (c == 70) f.columns = std::max(1LL, integer(g));
            if (c == 71) f.rows = std::max(1LL, integer(g));
            if (c == 44) f.columnSpacing = real(g);
            if (c == 45) f.rowSpacing = real(g);
        }
        return f;
    }

    // The object coordinate system of an extrusion direction (the DXF arbitrary axis rule).
    static Eigen::Matrix3d objectToWorld(Vec3 normal) {
        normal = normal.norm() > 0 ? normal.normalized() : Vec3::UnitZ();
        const bool nearZ = std::abs(normal.x()) < 1.0 / 64 && std::abs(normal.y()) < 1.0 / 64;
        const Vec3 x = ((nearZ ? Vec3::UnitY() : Vec3::UnitZ()).cross(normal)).normalized();
        Eigen::Matrix3d m;
        m << x, normal.cross(x).normalized(), normal;
        return m;
    }

    // The block's entities placed: OCS * T(at) * R(degrees) * T(grid) * S(scale) * T(-base).
    void insert(const DxfEntity& e, const Eigen::Affine3d& toWorld) {
        const InsertFields f = insertFields(e);
        const DxfBlock& block = blocks_.at(f.block);  // cost() has checked it exists
        Eigen::Affine3d ocs = Eigen::Affine3d::Identity();
        ocs.linear() = objectToWorld(f.normal);
        const double radians = f.degrees * 3.14159265358979323846 / 180;
        for (long long row = 0; row < f.rows; ++row) {
            for (long long column = 0; column < f.columns; ++column) {
                const Vec3 grid(column * f.columnSpacing, row * f.rowSpacing, 0);
                const Eigen::Affine3d place = ocs * Eigen::Translation3d(f.at) *
                                              Eigen::AngleAxisd(radians, Vec3::UnitZ()) *
                                              Eigen::Translation3d(grid) * Eigen::Scaling(f.scale) *
                                              Eigen::Translation3d(-block.base);
                emit(block.entities, toWorld * place, false);
            }
        }
    }

    // Groups the list would emit with every INSERT expanded (saturating above limit_); fails
    // on an unknown block, a block inserting itself, or nesting beyond kMaxInsertDepth.
    uint64_t cost(const std::vector<DxfEntity>& list, int depth) {
        uint64_t total = 0;
        for (const DxfEntity& e : list) {
            uint64_t c = e.groups.size() + 1;
            if (e.type == "INSERT") {
                const InsertFields f = insertFields(e);
                const uint64_t copies =
                    product(static_cast<uint64_t>(f.columns), static_cast<uint64_t>(f.rows));
                c = product(copies, blockCost(f.block, e.line, depth + 1) + 1);
            }
            total = std::min(total + c, limit_ + 1);
        }
        return total;
    }

    uint64_t product(uint64_t a, uint64_t b) const {
        uint64_t result;
        if (__builtin_mul_overflow(a, b, &result) || result > limit_) return limit_ + 1;
        return result;
    }

    uint64_t blockCost(std::string_view name, long line, int depth) {
        if (depth > kMaxInsertDepth)
            fail(line, "INSERTs nested more than " + std::to_string(kMaxInsertDepth) + " deep");
        auto block = blocks_.find(name);
        if (block == blocks_.end())
            fail(line,
                 "INSERT of the block " + text_scan::show(name) + ", which BLOCKS does not define");
        constexpr uint64_t kInProgress = ~uint64_t{0};
        auto [known, inserted] = blockCost_.try_emplace(name, kInProgress);
        if (!inserted) {
            if (known->second == kInProgress)
                fail(line, "the block " + text_scan::show(name) + " inserts itself");
            return known->second;
        }
        const uint64_t value = cost(block->second.entities, depth);
        blockCost_[name] = value;
        return value;
    }

    const Places& places_;
    const char* p_;
    const char* end_;
    long line_ = 0;
    DxfPair pending_;
    bool havePending_ = false;
    PolygonSoup soup_;
    std::vector<DxfEntity> entities_;
    std::unordered_map<std::string_view, DxfBlock> blocks_;
    std::unordered_map<std::string_view, uint64_t> blockCost_;
    uint64_t pairs_ = 0;  // groups read
    uint64_t limit_ = kMaxExpansion;
};

}  // namespace

PolygonSoup readDxf(const Places& places, std::string_view text) {
    if (text.substr(0, 18) == "AutoCAD Binary DXF")
        throw MeshIoError(
            places.file("binary DXF is not supported; save the drawing as ASCII DXF"));
    return DxfReader(places, text).read();
}

}  // namespace shellforge::soup_readers
