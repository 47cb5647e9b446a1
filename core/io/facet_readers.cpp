// Faceted files read as written: the format chosen by the extension, the checks every soup
// passes, and the STL, OBJ and OFF readers (PLY, VRML and DXF have files of their own).
//
// Why by hand and not OpenMesh::IO (OpenMesh 9.0, measured 2026-12 with a throwaway program on
// PolyMesh_ArrayKernelT): read_mesh returned true and reported nothing usable for
//   - a binary STL cut at byte 700 of 1084: true, 0 faces, no message;
//   - a binary STL whose header claims 2^31 - 1 triangles: true, 0 faces, no message;
//   - an ASCII STL with "vertex nan 0 0": true, 2 vertices, 0 faces, no message;
//   - an OBJ face with index 0 or 9 of 3 vertices: true, face dropped, "ImporterT: Face
//     contains invalid vertex index" on omerr, no file, no line;
//   - a PLY announcing 5 vertices and holding 3: false, "Unexpected end of file while
//     reading." on omerr, no line; a PLY face index out of range: true, face dropped;
//   - a COFF file with per-vertex colours: true, 0 vertices, 0 faces;
// and it welds STL corners (two triangles sharing an edge gave 4 vertices, not 6), so the file
// as written (what the repair must count) is lost. A binary STL whose header starts with
// "solid" it did read correctly. Its messages never carry a position and go to omerr, not to
// the caller; our contract is a MeshIoError naming the file and the line or byte.
#include "io/facet_readers.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "io/internal/file_extension.h"
#include "io/internal/soup_readers.h"
#include "io/internal/text_scan.h"

namespace shellforge {
namespace soup_readers {
namespace {

using text_scan::equalsIgnoreCase;
using text_scan::Lexer;
using text_scan::Places;

// ---------------------------------------------------------------------------------------------
// STL

constexpr uint64_t kStlHeader = 84;
constexpr uint64_t kStlFacet = 50;

const char* const kAxisName[] = {"x", "y", "z"};

PolygonSoup readStlBinary(const Places& places, std::string_view data, uint32_t count) {
    if (3 * uint64_t{count} > kMaxIndex)
        throw MeshIoError(places.file("too many facets for one soup: " + std::to_string(count)));
    PolygonSoup soup;
    soup.format = "STL binary";
    soup.placesAreBytes = true;
    soup.points.resize(3 * size_t{count});
    soup.corners.resize(3 * size_t{count});
    soup.offsets.resize(size_t{count} + 1);
    soup.polygonPlace.resize(count);
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    for (uint32_t t = 0; t < count; ++t) {
        const uint64_t facet = kStlHeader + kStlFacet * t;
        for (int v = 0; v < 3; ++v) {
            Vec3& point = soup.points[3 * size_t{t} + v];
            for (int k = 0; k < 3; ++k) {
                const uint64_t at = facet + 12 + 12 * v + 4 * k;
                const float x = std::bit_cast<float>(text_scan::readLittleEndian32(bytes + at));
                if (!std::isfinite(x)) {
                    throw MeshIoError(places.byte(
                        at, "facet " + std::to_string(t + 1) + " of " + std::to_string(count) +
                                ": the " + kAxisName[k] + " coordinate of corner " +
                                std::to_string(v + 1) + " is not a finite number"));
                }
                point[k] = x;
            }
            soup.corners[3 * size_t{t} + v] = static_cast<int>(3 * t + v);
        }
        soup.offsets[t + 1] = static_cast<int>(3 * (t + 1));
        soup.polygonPlace[t] = static_cast<long>(facet);
    }
    return soup;
}

void readStlVertex(Lexer& lex, PolygonSoup& soup) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = lex.number("coordinate");
    if (soup.points.size() >= kMaxIndex) lex.fail("too many vertices");
    soup.corners.push_back(static_cast<int>(soup.points.size()));
    soup.points.push_back(p);
}

// One "facet normal ... endfacet" after its "facet" keyword.
void readStlFacet(const Places& places, Lexer& lex, PolygonSoup& soup) {
    const long place = lex.line();
    lex.expect("normal");
    for (int k = 0; k < 3; ++k) lex.number("normal component");
    lex.expect("outer");
    lex.expect("loop");
    const size_t first = soup.corners.size();
    for (;;) {
        std::string_view keyword = lex.next();
        if (equalsIgnoreCase(keyword, "endloop")) break;
        if (!equalsIgnoreCase(keyword, "vertex"))
            lex.fail("expected \"vertex\" or \"endloop\", found " + lex.describe(keyword));
        readStlVertex(lex, soup);
    }
    if (soup.corners.size() - first < 3) {
        lex.fail("a facet needs at least 3 vertices, found " +
                 std::to_string(soup.corners.size() - first));
    }
    closePolygon(places, soup, place);
    lex.expect("endfacet");
}

PolygonSoup readStlAscii(const Places& places, std::string_view text) {
    PolygonSoup soup;
    soup.format = "STL ASCII";
    Lexer lex(places, text);
    lex.expect("solid");
    lex.restOfLine();  // the solid's name
    for (;;) {
        std::string_view token = lex.next();
        if (equalsIgnoreCase(token, "facet")) {
            readStlFacet(places, lex, soup);
        } else if (equalsIgnoreCase(token, "endsolid")) {
            lex.restOfLine();
            token = lex.next();
            if (token.empty()) break;
            if (!equalsIgnoreCase(token, "solid"))
                lex.fail("expected \"solid\" or the end of the file, found " + lex.describe(token));
            lex.restOfLine();
        } else {
            lex.fail("expected \"facet\" or \"endsolid\", found " + lex.describe(token));
        }
    }
    return soup;
}

// ASCII when the text starts with "solid" and its first kilobyte is text: a binary header may
// start with "solid" too, but the triangle count and the float bytes after it hold control
// characters (a NUL in any count below 2^24 and in every coordinate 0).
bool looksLikeAsciiStl(std::string_view data) {
    size_t i = 0;
    while (i < data.size() && Lexer::isSpace(data[i])) ++i;
    if (data.size() - i < 5 || !equalsIgnoreCase(data.substr(i, 5), "solid")) return false;
    const size_t n = std::min<size_t>(data.size(), 1024);
    for (size_t k = 0; k < n; ++k) {
        const unsigned char c = static_cast<unsigned char>(data[k]);
        if ((c < 32 && !Lexer::isSpace(data[k])) || c == 127) return false;
    }
    return true;
}

[[noreturn]] void failStlSize(const Places& places, uint64_t size, uint32_t count) {
    if (size < kStlHeader) {
        throw MeshIoError(
            places.byte(size,
                        "file ends inside the 84-byte header of a binary STL (and it is not ASCII "
                        "STL, which starts with \"solid\" and holds only text)"));
    }
    const uint64_t expected = kStlHeader + kStlFacet * count;
    const std::string sizes = " (binary STL: 84 + 50 x " + std::to_string(count) + " = " +
                              std::to_string(expected) + " bytes expected, " +
                              std::to_string(size) + " found)";
    if (size > expected) {
        throw MeshIoError(places.byte(expected, std::to_string(size - expected) +
                                                    " bytes after the last of the " +
                                                    std::to_string(count) + " facets" + sizes));
    }
    const uint64_t facet = (size - kStlHeader) / kStlFacet;  // the first incomplete one
    throw MeshIoError(places.byte(kStlHeader + kStlFacet * facet,
                                  "file ends inside facet " + std::to_string(facet + 1) + " of " +
                                      std::to_string(count) + sizes));
}

}  // namespace

PolygonSoup readStl(const Places& places, std::string_view data) {
    // The size decides first: some binary exporters start the header with "solid".
    uint32_t count = 0;
    if (data.size() >= kStlHeader) {
        count =
            text_scan::readLittleEndian32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
        if (data.size() == kStlHeader + kStlFacet * count)
            return readStlBinary(places, data, count);
    }
    if (looksLikeAsciiStl(data)) return readStlAscii(places, data);
    failStlSize(places, data.size(), count);
}

// ---------------------------------------------------------------------------------------------
// Wavefront OBJ

namespace {

// A face corner "a", "a/b", "a/b/c" or "a//c" as a 0-based point index.
int objCorner(const Lexer& lex, std::string_view token, size_t defined) {
    long long i = lex.integerFrom(token.substr(0, token.find('/')), "a vertex index");
    const std::string known = std::to_string(defined) + " vertices defined";
    if (i == 0) lex.fail("face index 0 (OBJ indices start at 1; " + known + ")");
    const long long resolved = i > 0 ? i - 1 : static_cast<long long>(defined) + i;
    if (resolved < 0 || resolved >= static_cast<long long>(defined)) {
        lex.fail("face index " + std::to_string(i) + " is out of range (" + known +
                 (i < 0 ? "; negative indices count back from the last)" : " so far)"));
    }
    return static_cast<int>(resolved);
}

}  // namespace

PolygonSoup readObj(const Places& places, std::string_view text) {
    PolygonSoup soup;
    soup.format = "OBJ";
    Lexer lex(places, text);
    while (!lex.atEnd()) {
        std::string_view keyword = lex.nextOnLine();
        if (keyword == "v") {
            Vec3 p;
            for (int k = 0; k < 3; ++k)
                p[k] = lex.numberFrom(lex.nextOnLine(), std::string(kAxisName[k]) + " coordinate");
            if (soup.points.size() >= kMaxIndex) lex.fail("too many vertices");
            soup.points.push_back(p);  // an optional w or vertex colour is ignored
        } else if (keyword == "f" || keyword == "fo") {
            const long place = lex.line();
            const size_t first = soup.corners.size();
            for (std::string_view token = lex.nextOnLine(); !token.empty() && token[0] != '#';
                 token = lex.nextOnLine()) {
                soup.corners.push_back(objCorner(lex, token, soup.points.size()));
            }
            if (soup.corners.size() - first < 3) {
                lex.fail("a face needs at least 3 corners, found " +
                         std::to_string(soup.corners.size() - first));
            }
            closePolygon(places, soup, place);
        }
        // vt, vn, g, o, usemtl, mtllib, s, l, comments and blank lines say nothing about facets.
        lex.skipLine();
    }
    return soup;
}

// ---------------------------------------------------------------------------------------------
// OFF (Geomview): [ST][C][N]OFF, counts, vertices one a line, faces "n i0 .. in-1" one a line.

namespace {

void readOffHeader(Lexer& lex) {
    std::string_view header = lex.next();
    std::string_view rest = header;
    for (std::string_view prefix : {"ST", "C", "N"}) {
        if (rest.substr(0, prefix.size()) == prefix) rest.remove_prefix(prefix.size());
    }
    if (rest == "4OFF" || rest == "nOFF" || rest == "4nOFF")
        lex.fail("OFF in 4 or n dimensions (" + text_scan::show(header) + ") is not supported");
    if (rest != "OFF") {
        lex.fail("expected an OFF header (OFF, COFF, NOFF, CNOFF, STOFF, ...), found " +
                 lex.describe(header));
    }
}

}  // namespace

PolygonSoup readOff(const Places& places, std::string_view text) {
    PolygonSoup soup;
    soup.format = "OFF";
    Lexer lex(places, text);
    lex.setComment('#');
    readOffHeader(lex);
    std::string_view first = lex.next();
    if (first == "BINARY") lex.fail("binary OFF is not supported");
    const long long vertices = lex.integerFrom(first, "the number of vertices");
    const size_t faces = lex.count("the number of faces");
    lex.integer("the number of edges");
    // A vertex line takes 6 bytes at least: a lying count fails before anything is reserved.
    if (vertices < 0 || static_cast<unsigned long long>(vertices) > lex.remainingBytes() / 6 + 1)
        lex.fail("the header announces " + std::to_string(vertices) +
                 " vertices, more than the rest of the file can hold");
    soup.points.reserve(static_cast<size_t>(vertices));
    for (long long i = 0; i < vertices; ++i) {
        Vec3 p;
        p[0] = lex.number("x coordinate");
        p[1] = lex.numberFrom(lex.nextOnLine(), "y coordinate");
        p[2] = lex.numberFrom(lex.nextOnLine(), "z coordinate");
        soup.points.push_back(p);
        lex.skipLine();  // colour, normal or texture coordinates
    }
    for (size_t f = 0; f < faces; ++f) {
        const long long n = lex.integer("the corner count of face " + std::to_string(f + 1));
        const long place = lex.line();
        if (n < 3 || static_cast<unsigned long long>(n) > lex.remainingBytes())
            lex.fail("face " + std::to_string(f + 1) + " has " + std::to_string(n) +
                     " corners (3 or more, on its line, expected)");
        for (long long k = 0; k < n; ++k) {
            const long long i = lex.integerFrom(lex.nextOnLine(), "a vertex index");
            if (i < 0 || i >= vertices) {
                lex.fail("vertex index " + std::to_string(i) + " is out of range (" +
                         std::to_string(vertices) + " vertices; OFF indices start at 0)");
            }
            soup.corners.push_back(static_cast<int>(i));
        }
        closePolygon(places, soup, place);
        lex.skipLine();  // a face colour
    }
    return soup;
}

}  // namespace soup_readers

namespace {

using text_scan::Places;
using Reader = PolygonSoup (*)(const Places&, std::string_view);

Reader readerFor(const Places& places) {
    const std::string ext = file_extension::lowerExtension(places.path());
    if (ext == ".stl") return soup_readers::readStl;
    if (ext == ".obj") return soup_readers::readObj;
    if (ext == ".off") return soup_readers::readOff;
    if (ext == ".ply") return soup_readers::readPly;
    if (ext == ".wrl" || ext == ".vrml") return soup_readers::readVrml;
    if (ext == ".dxf") return soup_readers::readDxf;
    throw MeshIoError(
        places.file((ext.empty() ? std::string("no file extension")
                                 : "unknown faceted format extension \"" + ext + "\"") +
                    " (readable: .stl .obj .off .ply .wrl .dxf)"));
}

// What every reader promises; a reader bug shows here as an error rather than as a bad index
// handed to the repair.
void checkSoup(const Places& places, const PolygonSoup& soup) {
    auto fail = [&](size_t polygon, const std::string& what) {
        const long place = soup.polygonPlace[polygon];
        throw MeshIoError(soup.placesAreBytes ? places.byte(static_cast<uint64_t>(place), what)
                                              : places.line(place, what));
    };
    if (soup.polygonCount() == 0) {
        throw MeshIoError(places.file("no faces in the file (" + soup.format + ", " +
                                      std::to_string(soup.points.size()) + " points)"));
    }
    if (soup.polygonPlace.size() != soup.polygonCount() || soup.offsets.front() != 0 ||
        static_cast<size_t>(soup.offsets.back()) != soup.corners.size())
        throw MeshIoError(places.file("internal error: inconsistent polygon table"));
    for (size_t k = 0; k < soup.polygonCount(); ++k) {
        if (soup.offsets[k + 1] - soup.offsets[k] < 3)
            fail(k, "a polygon with fewer than 3 corners");
        for (int c = soup.offsets[k]; c < soup.offsets[k + 1]; ++c) {
            if (soup.corners[c] < 0 || static_cast<size_t>(soup.corners[c]) >= soup.points.size())
                fail(k, "corner index " + std::to_string(soup.corners[c]) + " is out of range");
        }
    }
    for (const Vec3& p : soup.points) {
        if (!p.allFinite()) throw MeshIoError(places.file("a point is not finite"));
    }
}

}  // namespace

PolygonSoup readPolygonSoup(const std::string& path) {
    // The extension is checked before the file is opened, so a wrong one is named as such.
    const Places places(path, Places::Style::CannotRead);
    readerFor(places);
    return readPolygonSoupFromBytes(path, text_scan::readWholeFile(places));
}

PolygonSoup readPolygonSoupFromBytes(const std::string& path, std::string_view data) {
    const Places places(path, Places::Style::CannotRead);
    const Reader reader = readerFor(places);
    if (data.empty()) throw MeshIoError(places.file("the file is empty"));
    PolygonSoup soup = reader(places, data);
    checkSoup(places, soup);
    return soup;
}

}  // namespace shellforge
