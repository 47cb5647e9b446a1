// Faceted files read as written (io/facet_readers.h): a unit cube in every format, each
// format's variants, error messages naming file and place, and mutated files that must end in
// a valid soup or a MeshIoError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/facet_readers.h"

namespace shellforge {
namespace {

namespace fs = std::filesystem;

// The unit cube: 8 corners, 6 outward quads.
const std::vector<Vec3> kCubePoints = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                       {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const std::vector<std::vector<int>> kCubeQuads = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                  {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

std::vector<std::vector<int>> cubeTriangles() {
    std::vector<std::vector<int>> out;
    for (const auto& q : kCubeQuads) {
        out.push_back({q[0], q[1], q[2]});
        out.push_back({q[0], q[2], q[3]});
    }
    return out;
}

std::vector<int> polygon(const PolygonSoup& soup, size_t k) {
    return {soup.corners.begin() + soup.offsets[k], soup.corners.begin() + soup.offsets[k + 1]};
}

std::string num(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

// Polygons as indices into points, in the file's order; the cube is read as written.
void expectSoup(const PolygonSoup& soup, const std::vector<Vec3>& points,
                const std::vector<std::vector<int>>& polygons) {
    ASSERT_EQ(soup.points.size(), points.size());
    for (size_t i = 0; i < points.size(); ++i)
        EXPECT_LT((soup.points[i] - points[i]).norm(), 1e-12) << "point " << i;
    ASSERT_EQ(soup.polygonCount(), polygons.size());
    for (size_t k = 0; k < polygons.size(); ++k) EXPECT_EQ(polygon(soup, k), polygons[k]) << k;
    EXPECT_EQ(soup.polygonPlace.size(), polygons.size());
}

// The corners of each polygon as points, for formats that do not share points (STL).
std::vector<std::vector<Vec3>> polygonPoints(const PolygonSoup& soup) {
    std::vector<std::vector<Vec3>> out;
    for (size_t k = 0; k < soup.polygonCount(); ++k) {
        out.emplace_back();
        for (int c : polygon(soup, k)) out.back().push_back(soup.points[static_cast<size_t>(c)]);
    }
    return out;
}

void expectValid(const PolygonSoup& soup) {
    ASSERT_GT(soup.polygonCount(), 0u);
    ASSERT_EQ(soup.offsets.front(), 0);
    ASSERT_EQ(static_cast<size_t>(soup.offsets.back()), soup.corners.size());
    ASSERT_EQ(soup.polygonPlace.size(), soup.polygonCount());
    for (size_t k = 0; k < soup.polygonCount(); ++k) ASSERT_GE(soup.offsets[k + 1] - soup.offsets[k], 3);
    for (int c : soup.corners) {
        ASSERT_GE(c, 0);
        ASSERT_LT(static_cast<size_t>(c), soup.points.size());
    }
    for (const Vec3& p : soup.points) ASSERT_TRUE(p.allFinite());
}

template <class T>
void append(std::string& out, T value, bool bigEndian = false) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (bigEndian) std::reverse(bytes, bytes + sizeof(T));
    out.append(bytes, sizeof(T));
}

std::string stlBinary(const std::vector<std::vector<Vec3>>& facets, std::string header = "binary") {
    std::string out = header;
    out.resize(80, ' ');
    append<uint32_t>(out, static_cast<uint32_t>(facets.size()));
    for (const auto& f : facets) {
        for (int k = 0; k < 3; ++k) append<float>(out, 0.0f);
        for (const Vec3& p : f)
            for (int k = 0; k < 3; ++k) append<float>(out, static_cast<float>(p[k]));
        append<uint16_t>(out, 0);
    }
    return out;
}

std::vector<std::vector<Vec3>> cubeFacets() {
    std::vector<std::vector<Vec3>> out;
    for (const auto& t : cubeTriangles())
        out.push_back({kCubePoints[t[0]], kCubePoints[t[1]], kCubePoints[t[2]]});
    return out;
}

std::string stlAscii(const std::vector<std::vector<Vec3>>& facets) {
    std::string out = "solid cube\n";
    for (const auto& f : facets) {
        out += "  facet normal 0 0 0\n    outer loop\n";
        for (const Vec3& p : f) out += "      vertex " + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
        out += "    endloop\n  endfacet\n";
    }
    return out + "endsolid cube\n";
}

std::string cubeObj() {
    std::string out = "# cube\no cube\n";
    for (const Vec3& p : kCubePoints) out += "v " + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
    out += "vn 0 0 1\nvt 0 0\ng side\nusemtl steel\ns off\n";
    for (const auto& q : kCubeQuads)
        out += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " +
               std::to_string(q[2] + 1) + " " + std::to_string(q[3] + 1) + "\n";
    return out;
}

std::string cubeOff(const std::string& header = "OFF") {
    std::string out = header + "\n# a unit cube\n8 6 12\n";
    for (const Vec3& p : kCubePoints) {
        out += num(p.x()) + " " + num(p.y()) + " " + num(p.z());
        if (header.find('C') != std::string::npos) out += " 0.5 0.5 0.5 1";  // colour
        out += "  # corner\n";
    }
    for (const auto& q : kCubeQuads)
        out += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
               " " + std::to_string(q[3]) + " 255 0 0\n";
    return out;
}

std::string cubePlyAscii() {
    std::string out =
        "ply\nformat ascii 1.0\ncomment a unit cube\nelement vertex 8\nproperty float x\n"
        "property float y\nproperty float z\nproperty uchar red\nelement face 6\n"
        "property list uchar int vertex_indices\nproperty int flags\nelement edge 1\n"
        "property int vertex1\nproperty int vertex2\nend_header\n";
    for (const Vec3& p : kCubePoints) out += num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + " 200\n";
    for (const auto& q : kCubeQuads)
        out += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
               " " + std::to_string(q[3]) + " 7\n";
    return out + "0 1\n";
}

// Binary cube: coordinates as float or double, list counts as uchar or int, with a skipped
// vertex property before x, a skipped face list after the corners, and a skipped element.
std::string cubePlyBinary(bool bigEndian, bool doubles, bool intCounts) {
    const std::string real = doubles ? "double" : "float";
    const std::string count = intCounts ? "int" : "uchar";
    std::string out = "ply\nformat " + std::string(bigEndian ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 8\nproperty short id\nproperty " + real + " x\nproperty " +
                      real + " y\nproperty " + real + " z\nelement face 6\nproperty list " + count +
                      " uint vertex_index\nproperty list uchar float texcoord\nelement extra 2\n"
                      "property double w\nend_header\n";
    for (size_t i = 0; i < kCubePoints.size(); ++i) {
        append<int16_t>(out, static_cast<int16_t>(i), bigEndian);
        for (int k = 0; k < 3; ++k) {
            if (doubles) append<double>(out, kCubePoints[i][k], bigEndian);
            else append<float>(out, static_cast<float>(kCubePoints[i][k]), bigEndian);
        }
    }
    for (const auto& q : kCubeQuads) {
        if (intCounts) append<int32_t>(out, 4, bigEndian);
        else append<uint8_t>(out, 4);
        for (int c : q) append<uint32_t>(out, static_cast<uint32_t>(c), bigEndian);
        append<uint8_t>(out, 2);
        append<float>(out, 0.25f, bigEndian);
        append<float>(out, 0.75f, bigEndian);
    }
    append<double>(out, 1.0, bigEndian);
    append<double>(out, 2.0, bigEndian);
    return out;
}

class FacetReadersTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("shellforge_test_facets_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    std::string write(const std::string& name, const std::string& bytes) const {
        std::ofstream out(path(name), std::ios::binary);
        out << bytes;
        return path(name);
    }

    PolygonSoup read(const std::string& name, const std::string& bytes) const {
        return readPolygonSoup(write(name, bytes));
    }

    // The read fails with a MeshIoError whose message holds every piece of `expected`.
    void expectError(const std::string& name, const std::string& bytes,
                     std::initializer_list<std::string> expected) const {
        try {
            readPolygonSoup(write(name, bytes));
            ADD_FAILURE() << name << ": no error, expected one containing " << *expected.begin();
        } catch (const MeshIoError& e) {
            const std::string message = e.what();
            for (const std::string& piece : expected)
                EXPECT_NE(message.find(piece), std::string::npos)
                    << "message \"" << message << "\" lacks \"" << piece << "\"";
        }
    }

    fs::path dir_;
};

// ---------------------------------------------------------------------------------------------
// STL

TEST_F(FacetReadersTest, BinaryStlCubeKeepsEveryCornerAsWritten) {
    PolygonSoup soup = read("cube.stl", stlBinary(cubeFacets()));
    EXPECT_EQ(soup.format, "STL binary");
    EXPECT_TRUE(soup.placesAreBytes);
    ASSERT_EQ(soup.polygonCount(), 12u);
    EXPECT_EQ(soup.points.size(), 36u);  // not welded
    EXPECT_EQ(polygonPoints(soup), cubeFacets());
    EXPECT_EQ(soup.polygonPlace[0], 84);
    EXPECT_EQ(soup.polygonPlace[11], 84 + 50 * 11);
}

TEST_F(FacetReadersTest, BinaryStlWhoseHeaderStartsWithSolidIsReadAsBinary) {
    PolygonSoup soup = read("solid.STL", stlBinary(cubeFacets(), "solid exported by a CAD system"));
    EXPECT_EQ(soup.format, "STL binary");
    EXPECT_EQ(polygonPoints(soup), cubeFacets());
}

TEST_F(FacetReadersTest, TruncatedBinaryStlNamesTheByteAndTheFacet) {
    std::vector<std::vector<Vec3>> facets;
    for (int i = 0; i < 20; ++i) facets.push_back({{0, 0, 0}, {1, 0, 0}, {0, 1.0 + i, 0}});
    const std::string bytes = stlBinary(facets).substr(0, 700);
    expectError("hull.stl", bytes,
                {"cannot read \"" + path("hull.stl") + "\": byte 684: file ends inside facet 13 of 20 "
                 "(binary STL: 84 + 50 x 20 = 1084 bytes expected, 700 found)"});
    // A "solid" header does not turn a truncated binary file into bad ASCII.
    expectError("cut.stl", stlBinary(facets, "solid x").substr(0, 700), {"byte 684", "facet 13 of 20"});
}

TEST_F(FacetReadersTest, BinaryStlClaimingBillionsOfFacetsFailsWithoutAllocating) {
    std::string bytes = stlBinary(cubeFacets());
    const uint32_t huge = 0x80000000u;
    std::memcpy(&bytes[80], &huge, 4);
    expectError("huge.stl", bytes, {"file ends inside facet 13 of 2147483648", "byte 684"});
    std::memcpy(&bytes[80], "\x01\x00\x00\x00", 4);
    expectError("long.stl", bytes, {"550 bytes after the last of the 1 facets", "byte 134"});
    expectError("short.stl", bytes.substr(0, 50), {"byte 50", "84-byte header"});
}

TEST_F(FacetReadersTest, BinaryStlWithNanNamesTheByte) {
    std::string bytes = stlBinary(cubeFacets());
    const float nan = std::nanf("");
    std::memcpy(&bytes[84 + 50 + 12 + 12 + 4], &nan, 4);  // facet 2, corner 2, y
    expectError("nan.stl", bytes, {"byte 162", "facet 2 of 12", "y coordinate of corner 2", "not a finite"});
}

TEST_F(FacetReadersTest, AsciiStlCubeWithLinesOfFacets) {
    PolygonSoup soup = read("cube.stl", stlAscii(cubeFacets()));
    EXPECT_EQ(soup.format, "STL ASCII");
    EXPECT_FALSE(soup.placesAreBytes);
    EXPECT_EQ(polygonPoints(soup), cubeFacets());
    EXPECT_EQ(soup.points.size(), 36u);
    EXPECT_EQ(soup.polygonPlace[0], 2);
    EXPECT_EQ(soup.polygonPlace[1], 9);  // 7 lines a facet
}

TEST_F(FacetReadersTest, AsciiStlKeepsQuadFacetsAndReadsSeveralSolids) {
    PolygonSoup soup = read("quad.stl",
                            "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                            "vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\nsolid b\n"
                            "FACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 1\nVERTEX 1 0 1\nVERTEX 1 1 1\n"
                            "ENDLOOP\nENDFACET\nENDSOLID b\n");
    ASSERT_EQ(soup.polygonCount(), 2u);
    EXPECT_EQ(polygon(soup, 0).size(), 4u);
    EXPECT_EQ(polygon(soup, 1).size(), 3u);
    EXPECT_EQ(soup.polygonPlace[1], 12);
}

TEST_F(FacetReadersTest, AsciiStlWithNanNamesTheLine) {
    expectError("nan.stl",
                "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n"
                "vertex 0 1 0\nendloop\nendfacet\nendsolid a\n",
                {"cannot read \"" + path("nan.stl") + "\": line 5: coordinate \"nan\" is not a finite number"});
    expectError("open.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
                {"line 4", "expected \"vertex\" or \"endloop\", found the end of the file"});
    expectError("none.stl", "solid a\nendsolid a\n", {"no faces"});
}

// ---------------------------------------------------------------------------------------------
// OBJ

TEST_F(FacetReadersTest, ObjCubeKeepsQuadsAndLines) {
    PolygonSoup soup = read("cube.OBJ", cubeObj());
    EXPECT_EQ(soup.format, "OBJ");
    expectSoup(soup, kCubePoints, kCubeQuads);
    EXPECT_EQ(soup.polygonPlace[0], 16);
    EXPECT_EQ(soup.polygonPlace[5], 21);
}

TEST_F(FacetReadersTest, ObjIndexFormsNegativeIndicesAndPolygons) {
    PolygonSoup soup = read("forms.obj",
                            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nvt 0 0\nvn 0 0 1\n"
                            "f 1/1 2/1 3/1\nf 1/1/1 3/1/1 4/1/1\nf 1//1 2//1 3//1 5//1 4//1\n"
                            "f -5 -4 -3  # the first triangle again\n");
    ASSERT_EQ(soup.polygonCount(), 4u);
    EXPECT_EQ(polygon(soup, 0), (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(polygon(soup, 1), (std::vector<int>{0, 2, 3}));
    EXPECT_EQ(polygon(soup, 2), (std::vector<int>{0, 1, 2, 4, 3}));
    EXPECT_EQ(polygon(soup, 3), (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(soup.polygonPlace[3], 11);
}

TEST_F(FacetReadersTest, ObjBadIndicesNameTheLine) {
    std::string eight;
    for (int i = 0; i < 8; ++i) eight += "v " + std::to_string(i) + " 0 0\n";
    expectError("a.obj", eight + "\n\n\nf 1 2 3\nf 0 1 2\n",
                {"cannot read \"" + path("a.obj") + "\": line 13: face index 0 (OBJ indices start at 1; "
                 "8 vertices defined)"});
    expectError("b.obj", eight + "f 1 2 9\n", {"line 9", "face index 9 is out of range", "8 vertices"});
    expectError("c.obj", eight + "f 1 2 -9\n", {"line 9", "face index -9 is out of range"});
    expectError("d.obj", eight + "f 1 2\n", {"line 9", "at least 3 corners, found 2"});
    expectError("e.obj", eight + "f 1 2 x\n", {"line 9", "vertex index", "\"x\""});
    expectError("f.obj", "v 0 0 0\nv 1 inf 0\n", {"line 2", "y coordinate \"inf\" is not a finite number"});
    expectError("g.obj", eight, {"no faces", "8 points"});
}

// ---------------------------------------------------------------------------------------------
// OFF

TEST_F(FacetReadersTest, OffCubeWithCommentsAndColours) {
    for (const char* header : {"OFF", "COFF", "NOFF", "CNOFF"}) {
        PolygonSoup soup = read("cube.off", cubeOff(header));
        EXPECT_EQ(soup.format, "OFF");
        expectSoup(soup, kCubePoints, kCubeQuads);
        EXPECT_EQ(soup.polygonPlace[0], 12) << header;
    }
}

TEST_F(FacetReadersTest, OffErrorsNameTheLine) {
    expectError("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                {"line 6", "vertex index 3 is out of range", "3 vertices"});
    expectError("b.off", "OFX\n3 1 0\n", {"line 1", "expected an OFF header", "\"OFX\""});
    expectError("c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", {"line 4", "x coordinate", "end of the file"});
    expectError("d.off", "OFF\n300000000 1 0\n0 0 0\n", {"line 2", "300000000 vertices"});
    expectError("e.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", {"line 6", "2 corners"});
}

// ---------------------------------------------------------------------------------------------
// PLY

TEST_F(FacetReadersTest, PlyAsciiCubeSkipsOtherPropertiesAndElements) {
    PolygonSoup soup = read("cube.ply", cubePlyAscii());
    EXPECT_EQ(soup.format, "PLY ASCII");
    expectSoup(soup, kCubePoints, kCubeQuads);
    EXPECT_EQ(soup.polygonPlace[0], 24);
    EXPECT_FALSE(soup.placesAreBytes);
}

TEST_F(FacetReadersTest, PlyBinaryCubeInBothByteOrdersAndTypes) {
    for (bool big : {false, true}) {
        for (bool doubles : {false, true}) {
            for (bool intCounts : {false, true}) {
                SCOPED_TRACE(std::to_string(big) + std::to_string(doubles) + std::to_string(intCounts));
                const std::string bytes = cubePlyBinary(big, doubles, intCounts);
                PolygonSoup soup = read("cube.ply", bytes);
                EXPECT_EQ(soup.format, big ? "PLY binary big endian" : "PLY binary little endian");
                expectSoup(soup, kCubePoints, kCubeQuads);
                EXPECT_TRUE(soup.placesAreBytes);
                const size_t header = bytes.find("end_header\n") + 11;
                const size_t vertex = 2 + 3 * (doubles ? 8 : 4);
                const size_t face = (intCounts ? 4 : 1) + 16 + 9;
                EXPECT_EQ(soup.polygonPlace[0], static_cast<long>(header + 8 * vertex));
                EXPECT_EQ(soup.polygonPlace[2], static_cast<long>(header + 8 * vertex + 2 * face));
            }
        }
    }
}

TEST_F(FacetReadersTest, PlyWrongElementCountsFail) {
    std::string ascii = cubePlyAscii();
    std::string more = ascii;
    more.replace(more.find("element face 6"), 14, "element face 7");
    // The seventh face is the edge record: a list of 0 corners.
    expectError("more.ply", more, {"line 30", "element \"face\" record 7 of 7: a face with 0 corners"});
    std::string huge = ascii;
    huge.replace(huge.find("element vertex 8"), 16, "element vertex 4000000000");
    expectError("huge.ply", huge, {"line 4", "\"vertex\" announces 4000000000 records, more than the data"});
    std::string fewer = ascii;
    fewer.replace(fewer.find("element vertex 8"), 16, "element vertex 7");
    expectError("fewer.ply", fewer, {"line 23", "element \"face\" record 1 of 6: a face with 0 corners"});
    std::string binary = cubePlyBinary(false, false, false);
    binary.replace(binary.find("element vertex 8"), 16, "element vertex 9");
    expectError("bin.ply", binary, {"byte 381: element \"face\" record 1 of 6: a face with 0 corners"});
    std::string cut = cubePlyBinary(true, true, true);
    expectError("cut.ply", cut.substr(0, cut.size() - 12), {"byte", "file ends inside element \"extra\" record 1 of 2"});
}

TEST_F(FacetReadersTest, PlyHeaderAndIndexErrors) {
    std::string ascii = cubePlyAscii();
    std::string format = ascii;
    format.replace(format.find("ascii"), 5, "binary_middle_endian");
    expectError("f.ply", format, {"line 2", "unknown PLY format \"binary_middle_endian\""});
    std::string index = ascii;
    index.replace(index.find("4 3 0 4 7"), 9, "4 3 0 4 8");
    expectError("i.ply", index, {"line 29", "face 6 refers to vertex 8 but the file has 8 vertices"});
    std::string type = ascii;
    type.replace(type.find("property float y"), 16, "property real y");
    expectError("t.ply", type, {"line 6", "unknown PLY property type \"real\""});
    std::string noFace = ascii;
    noFace.replace(noFace.find("vertex_indices"), 14, "corner_indices");
    expectError("n.ply", noFace, {"vertex_indices or vertex_index"});
    expectError("e.ply", "ply\nformat ascii 1.0\nelement vertex 0\n", {"end_header"});
}

}  // namespace
}  // namespace shellforge
