// Faceted files read as written (io/facet_readers.h): a unit cube in every format, each
// format's variants, error messages naming file and place, and mutated files that must end in
// a valid soup or a MeshIoError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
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
#include <iostream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <typeinfo>
#include <utility>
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
    for (size_t k = 0; k < soup.polygonCount(); ++k)
        ASSERT_GE(soup.offsets[k + 1] - soup.offsets[k], 3);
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
        for (const Vec3& p : f)
            out += "      vertex " + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
        out += "    endloop\n  endfacet\n";
    }
    return out + "endsolid cube\n";
}

std::string cubeObj() {
    std::string out = "# cube\no cube\n";
    for (const Vec3& p : kCubePoints)
        out += "v " + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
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
        out += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " +
               std::to_string(q[2]) + " " + std::to_string(q[3]) + " 255 0 0\n";
    return out;
}

std::string cubePlyAscii() {
    std::string out =
        "ply\nformat ascii 1.0\ncomment a unit cube\nelement vertex 8\nproperty float x\n"
        "property float y\nproperty float z\nproperty uchar red\nelement face 6\n"
        "property list uchar int vertex_indices\nproperty int flags\nelement edge 1\n"
        "property int vertex1\nproperty int vertex2\nend_header\n";
    for (const Vec3& p : kCubePoints)
        out += num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + " 200\n";
    for (const auto& q : kCubeQuads)
        out += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " +
               std::to_string(q[2]) + " " + std::to_string(q[3]) + " 7\n";
    return out + "0 1\n";
}

// Binary cube: coordinates as float or double, list counts as uchar or int, with a skipped
// vertex property before x, a skipped face list after the corners, and a skipped element.
std::string cubePlyBinary(bool bigEndian, bool doubles, bool intCounts) {
    const std::string real = doubles ? "double" : "float";
    const std::string count = intCounts ? "int" : "uchar";
    std::string out =
        "ply\nformat " + std::string(bigEndian ? "binary_big_endian" : "binary_little_endian") +
        " 1.0\nelement vertex 8\nproperty short id\nproperty " + real + " x\nproperty " + real +
        " y\nproperty " + real + " z\nelement face 6\nproperty list " + count +
        " uint vertex_index\nproperty list uchar float texcoord\nelement extra 2\n"
        "property double w\nend_header\n";
    for (size_t i = 0; i < kCubePoints.size(); ++i) {
        append<int16_t>(out, static_cast<int16_t>(i), bigEndian);
        for (int k = 0; k < 3; ++k) {
            if (doubles)
                append<double>(out, kCubePoints[i][k], bigEndian);
            else
                append<float>(out, static_cast<float>(kCubePoints[i][k]), bigEndian);
        }
    }
    for (const auto& q : kCubeQuads) {
        if (intCounts)
            append<int32_t>(out, 4, bigEndian);
        else
            append<uint8_t>(out, 4);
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
                {"cannot read \"" + path("hull.stl") +
                 "\": byte 684: file ends inside facet 13 of 20 "
                 "(binary STL: 84 + 50 x 20 = 1084 bytes expected, 700 found)"});
    // A "solid" header does not turn a truncated binary file into bad ASCII.
    expectError("cut.stl", stlBinary(facets, "solid x").substr(0, 700),
                {"byte 684", "facet 13 of 20"});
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
    expectError("nan.stl", bytes,
                {"byte 162", "facet 2 of 12", "y coordinate of corner 2", "not a finite"});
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
    PolygonSoup soup =
        read("quad.stl",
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
                {"cannot read \"" + path("nan.stl") +
                 "\": line 5: coordinate \"nan\" is not a finite number"});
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
                {"cannot read \"" + path("a.obj") +
                 "\": line 13: face index 0 (OBJ indices start at 1; "
                 "8 vertices defined)"});
    expectError("b.obj", eight + "f 1 2 9\n",
                {"line 9", "face index 9 is out of range", "8 vertices"});
    expectError("c.obj", eight + "f 1 2 -9\n", {"line 9", "face index -9 is out of range"});
    expectError("d.obj", eight + "f 1 2\n", {"line 9", "at least 3 corners, found 2"});
    expectError("e.obj", eight + "f 1 2 x\n", {"line 9", "vertex index", "\"x\""});
    expectError("f.obj", "v 0 0 0\nv 1 inf 0\n",
                {"line 2", "y coordinate \"inf\" is not a finite number"});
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
    expectError("c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n",
                {"line 4", "x coordinate", "end of the file"});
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
                SCOPED_TRACE(std::to_string(big) + std::to_string(doubles) +
                             std::to_string(intCounts));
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

TEST_F(FacetReadersTest, PlyIntegerCoordinatesAndShortIndices) {
    std::string bytes =
        "ply\nformat binary_big_endian 1.0\nelement vertex 8\nproperty int x\nproperty uchar y\n"
        "property int16 z\nelement face 6\nproperty list ushort ushort "
        "vertex_indices\nend_header\n";
    for (const Vec3& p : kCubePoints) {
        append<int32_t>(bytes, static_cast<int32_t>(p.x()), true);
        append<uint8_t>(bytes, static_cast<uint8_t>(p.y()));
        append<int16_t>(bytes, static_cast<int16_t>(p.z()), true);
    }
    for (const auto& q : kCubeQuads) {
        append<uint16_t>(bytes, 4, true);
        for (int c : q) append<uint16_t>(bytes, static_cast<uint16_t>(c), true);
    }
    expectSoup(read("int.ply", bytes), kCubePoints, kCubeQuads);
}

TEST_F(FacetReadersTest, PlyWrongElementCountsFail) {
    std::string ascii = cubePlyAscii();
    std::string more = ascii;
    more.replace(more.find("element face 6"), 14, "element face 7");
    // The seventh face is the edge record: a list of 0 corners.
    expectError("more.ply", more,
                {"line 30", "element \"face\" record 7 of 7: a face with 0 corners"});
    std::string huge = ascii;
    huge.replace(huge.find("element vertex 8"), 16, "element vertex 4000000000");
    expectError("huge.ply", huge,
                {"line 4", "\"vertex\" announces 4000000000 records, more than the data"});
    std::string fewer = ascii;
    fewer.replace(fewer.find("element vertex 8"), 16, "element vertex 7");
    expectError("fewer.ply", fewer,
                {"line 23", "element \"face\" record 1 of 6: a face with 0 corners"});
    std::string binary = cubePlyBinary(false, false, false);
    binary.replace(binary.find("element vertex 8"), 16, "element vertex 9");
    expectError("bin.ply", binary,
                {"byte 381: element \"face\" record 1 of 6: a face with 0 corners"});
    std::string cut = cubePlyBinary(true, true, true);
    expectError("cut.ply", cut.substr(0, cut.size() - 12),
                {"byte", "file ends inside element \"extra\" record 1 of 2"});
}

TEST_F(FacetReadersTest, PlyHeaderAndIndexErrors) {
    std::string ascii = cubePlyAscii();
    std::string format = ascii;
    format.replace(format.find("ascii"), 5, "binary_middle_endian");
    expectError("f.ply", format, {"line 2", "unknown PLY format \"binary_middle_endian\""});
    std::string index = ascii;
    index.replace(index.find("4 3 0 4 7"), 9, "4 3 0 4 8");
    expectError("i.ply", index,
                {"line 29", "face 6 refers to vertex 8 but the file has 8 vertices"});
    std::string type = ascii;
    type.replace(type.find("property float y"), 16, "property real y");
    expectError("t.ply", type, {"line 6", "unknown PLY property type \"real\""});
    std::string keyword = ascii;
    keyword.replace(keyword.find("comment"), 7, "remark");
    expectError("k.ply", keyword, {"line 3", "unknown PLY header keyword \"remark\""});
    std::string noFace = ascii;
    noFace.replace(noFace.find("vertex_indices"), 14, "corner_indices");
    expectError("n.ply", noFace, {"vertex_indices or vertex_index"});
    expectError("e.ply", "ply\nformat ascii 1.0\nelement vertex 0\n", {"end_header"});
}

// ---------------------------------------------------------------------------------------------
// VRML 2.0

std::string vrmlCube() {
    std::string out =
        "#VRML V2.0 utf8\n# a unit cube\nShape {\n  geometry IndexedFaceSet {\n"
        "    coord Coordinate {\n      point [\n";
    for (const Vec3& p : kCubePoints)
        out += "        " + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + ",\n";
    out += "      ]\n    }\n    coordIndex [\n";
    for (const auto& q : kCubeQuads)
        out += "      " + std::to_string(q[0]) + ", " + std::to_string(q[1]) + ", " +
               std::to_string(q[2]) + ", " + std::to_string(q[3]) + ", -1,\n";
    return out + "    ]\n  }\n}\n";
}

TEST_F(FacetReadersTest, VrmlCubeWithLinesOfFaces) {
    PolygonSoup soup = read("cube.wrl", vrmlCube());
    EXPECT_EQ(soup.format, "VRML 2.0");
    expectSoup(soup, kCubePoints, kCubeQuads);
    EXPECT_EQ(soup.polygonPlace[0], 18);
    EXPECT_EQ(soup.polygonPlace[5], 23);
}

TEST_F(FacetReadersTest, VrmlNestedTransformsApplyInVrmlOrder) {
    PolygonSoup soup = read(
        "nested.WRL",
        "#VRML V2.0 utf8\n"
        "Transform { translation 10 0 0  rotation 0 0 1 1.5707963267948966\n"
        "  children [\n"
        "    Transform { translation 0 2 0 scale 2 2 2 children [\n"
        "      Shape { geometry IndexedFaceSet { coord Coordinate { point [ 1 0 0, 0 1 0, 0 0 1 ] "
        "}\n"
        "              coordIndex [ 0 1 2 -1 ] } }\n"
        "    ] }\n"
        "  ]\n"
        "}\n"
        "Transform { center 1 0 0 rotation 0 0 1 1.5707963267948966 children\n"
        "  Shape { geometry IndexedFaceSet { coord Coordinate { point [ 2 0 0, 3 0 0, 2 1 0 ] }\n"
        "          coordIndex [ 0 1 2 ] } } }\n"
        "Transform { scaleOrientation 0 0 1 1.5707963267948966 scale 2 1 1 children [\n"
        "  Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 1 0, 1 0 0, 0 0 1 ] }\n"
        "          coordIndex [ 0 1 2 ] } } ] }\n");
    // Inner: x -> 2x + (0,2,0); outer: a quarter turn about z, (x,y,z) -> (-y,x,z), then +10 x.
    // Second: about the center (1,0,0). Third: scaled by 2 along the turned x axis, that is y.
    expectSoup(soup,
               {{8, 2, 0},
                {6, 0, 0},
                {8, 0, 2},
                {1, 1, 0},
                {1, 2, 0},
                {0, 1, 0},
                {0, 2, 0},
                {1, 0, 0},
                {0, 0, 1}},
               {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}});
    EXPECT_EQ(soup.polygonPlace[0], 6);
    EXPECT_EQ(soup.polygonPlace[1], 12);
}

std::string vrmlDefUseScene() {
    return "#VRML V2.0 utf8\n"
           "PROTO Thing [ field SFFloat size 1 ] { Group { children [] } }\n"
           "WorldInfo { title \"braces } and [ in a string \\\" and # too\" }\n"
           "Viewpoint { position 0 0 10 orientation 0 1 0 0 description \"view\" }\n"
           "NavigationInfo { type [ \"EXAMINE\", \"ANY\" ] headlight TRUE }\n"
           "Thing { size 2 }  # an instance of the PROTO, skipped\n"
           "DEF box Transform { children [\n"
           "  Shape {\n"
           "    appearance Appearance { material Material { diffuseColor 1 0 0 } }\n"
           "    geometry IndexedFaceSet {\n"
           "      solid FALSE creaseAngle 0.5 ccw TRUE\n"
           "      coord DEF pts Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }\n"
           "      normal Normal { vector [ 0 0 1 ] }\n"
           "      texCoord DEF tc TextureCoordinate { point [ 0 0, 1 0 ] }\n"
           "      coordIndex [ 0 1 2 3 -1 ]\n"
           "      texCoordIndex [ 0 1 1 0 -1 ]\n"
           "    }\n"
           "  }\n"
           "  Shape { geometry Box { size 1 1 1 } }\n"
           "  Shape { geometry IndexedFaceSet { coord USE pts coordIndex [ 0 2 3 ] } }\n"
           "] }\n"
           "Transform { translation 0 0 5 children USE box }\n"
           "ROUTE a.b TO c.d\n";
}

TEST_F(FacetReadersTest, VrmlDefUseAndSkippedNodes) {
    PolygonSoup soup = read("scene.wrl", vrmlDefUseScene());
    // The box twice (the second 5 up), each with a quad and a triangle on the shared points.
    ASSERT_EQ(soup.polygonCount(), 4u);
    EXPECT_EQ(polygon(soup, 0).size(), 4u);
    EXPECT_EQ(polygon(soup, 1).size(), 3u);
    EXPECT_EQ(soup.points.size(), 16u);
    const Vec3 last = soup.points[static_cast<size_t>(polygon(soup, 3)[0])];
    EXPECT_LT((last - Vec3(0, 0, 5)).norm(), 1e-12);
    EXPECT_EQ(soup.polygonPlace[0], 15);
    EXPECT_EQ(soup.polygonPlace[3], 20);
}

TEST_F(FacetReadersTest, VrmlErrorsNameTheLine) {
    expectError("a.wrl",
                "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet {\n coord Coordinate { point [ 0 "
                "0 0 ] }\n"
                " coordIndex [ 0 0 1 ] } }\n",
                {"line 4", "coordIndex 1 is out of range", "1 points"});
    expectError("b.wrl", "#VRML V2.0 utf8\nGroup { children [\n Shape {\n",
                {"line 3", "unterminated \"{\""});
    expectError("b2.wrl", "#VRML V2.0 utf8\nGroup { children [\n Shape { }\n",
                {"line 2", "unterminated \"[\""});
    expectError("c.wrl", "#VRML V2.0 utf8\nViewpoint { description \"x }\n",
                {"line 2", "unterminated string"});
    expectError("d.wrl", "#VRML V1.0 ascii\nSeparator { }\n",
                {"line 1", "VRML 1.0 is not supported"});
    expectError("e.wrl", "#VRML V2.0 utf8\nShape { geometry USE nothing }\n",
                {"line 2", "USE \"nothing\" names no DEF"});
    expectError("f.wrl",
                "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate {\n point [ 0 "
                "0 nan ] } } }\n",
                {"line 3", "\"nan\" is not a finite number"});
    expectError("g.wrl", "#VRML V2.0 utf8\nWorldInfo { info [ \"a\" } ]\n",
                {"line 2", "\"}\" closes the \"[\""});
    expectError("h.wrl", "#VRML V2.0 utf8\nGroup { }\n", {"no faces"});
}

TEST_F(FacetReadersTest, VrmlUseExplosionIsRefused) {
    std::string text =
        "#VRML V2.0 utf8\nDEF g0 Shape { geometry IndexedFaceSet { coord Coordinate { point "
        "[ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 2 ] } }\n";
    for (int k = 1; k <= 40; ++k)
        text += "DEF g" + std::to_string(k) + " Group { children [ USE g" + std::to_string(k - 1) +
                " USE g" + std::to_string(k - 1) + " ] }\n";
    expectError("boom.wrl", text, {"with every USE copied, would have more than"});
    std::string deep = "#VRML V2.0 utf8\n";
    for (int k = 0; k < 100000; ++k) deep += "Group { children [ ";
    expectError("deep.wrl", deep, {"nested more than"});
}

// ---------------------------------------------------------------------------------------------
// DXF, written at test time by ezdxf (scripts/setup installs python3-ezdxf): a missing ezdxf
// fails the test rather than skipping it.

class DxfTest : public FacetReadersTest {
protected:
    // Runs `body` (Python, with `doc`, `msp`, `pts` and `quads` defined) and saves to `name`.
    std::string writeWithEzdxf(const std::string& name, const std::string& body) const {
        std::string script =
            "import sys\nimport ezdxf\ndoc = ezdxf.new('R2010')\nmsp = doc.modelspace()\npts = [";
        for (const Vec3& p : kCubePoints)
            script += "(" + num(p.x()) + "," + num(p.y()) + "," + num(p.z()) + "),";
        script += "]\nquads = [";
        for (const auto& q : kCubeQuads)
            script += "(" + std::to_string(q[0]) + "," + std::to_string(q[1]) + "," +
                      std::to_string(q[2]) + "," + std::to_string(q[3]) + "),";
        script += "]\n" + body + "\ndoc.saveas(sys.argv[1])\n";
        const std::string scriptPath = write(name + ".py", script);
        const std::string command = "/usr/bin/python3 " + scriptPath + " " + path(name) + " 2>&1";
        EXPECT_EQ(std::system(command.c_str()), 0)
            << "ezdxf could not write " << name << " (is python3-ezdxf installed? scripts/setup)";
        return path(name);
    }

    static std::vector<std::vector<Vec3>> cubeQuadPoints() {
        std::vector<std::vector<Vec3>> out;
        for (const auto& q : kCubeQuads)
            out.push_back(
                {kCubePoints[q[0]], kCubePoints[q[1]], kCubePoints[q[2]], kCubePoints[q[3]]});
        return out;
    }

    // The 1-based line of the group code 0 before the first `type` entity of ENTITIES.
    long firstEntityLine(const std::string& file, const std::string& type) const {
        std::ifstream in(file);
        std::string line;
        bool entities = false;
        for (long n = 1; std::getline(in, line); ++n) {
            while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
            entities = entities || line == "ENTITIES";
            if (entities && line == type) return n - 1;
        }
        return -1;
    }

    // Faces ezdxf wrote beside `file`, one a line, 4 corners (a triangle repeats its third).
    static std::vector<std::vector<Vec3>> expectedFaces(const std::string& file) {
        std::vector<std::vector<Vec3>> expected;
        std::ifstream in(file + ".expected");
        for (std::string line; std::getline(in, line);) {
            std::istringstream values(line);
            std::vector<Vec3> face(4);
            for (Vec3& p : face) values >> p.x() >> p.y() >> p.z();
            if (face[3] == face[2]) face.pop_back();
            expected.push_back(face);
        }
        return expected;
    }

    static void expectFaces(const PolygonSoup& soup,
                            const std::vector<std::vector<Vec3>>& expected) {
        const std::vector<std::vector<Vec3>> read = polygonPoints(soup);
        ASSERT_EQ(read.size(), expected.size());
        for (size_t k = 0; k < read.size(); ++k) {
            ASSERT_EQ(read[k].size(), expected[k].size()) << "face " << k;
            for (size_t c = 0; c < read[k].size(); ++c)
                EXPECT_LT((read[k][c] - expected[k][c]).norm(), 1e-9)
                    << "face " << k << " corner " << c;
        }
    }

    // How many polyface coordinate vertices (flags 64 | 128) the file holds.
    static size_t coordinateVertices(const std::string& file) {
        std::ifstream in(file);
        const std::string text((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
        size_t n = 0;
        for (size_t at = text.find("\n 70\n192\n"); at != std::string::npos;
             at = text.find("\n 70\n192\n", at + 1))
            ++n;
        return n;
    }
};

TEST_F(DxfTest, CubeOf3dFacesWithTrianglesWhenTheFourthCornerRepeats) {
    const std::string file =
        writeWithEzdxf("faces.dxf",
                       "for q in quads:\n    msp.add_3dface([pts[i] for i in q])\n"
                       "msp.add_3dface([pts[0], pts[1], pts[2]])\n"
                       "blk = doc.blocks.new(name='B')\nblk.add_3dface([pts[0], pts[1], pts[5]])\n"
                       "doc.layout('Layout1').add_3dface([(9, 9, 9), (8, 9, 9), (8, 8, 9)])\n"
                       "msp.add_blockref('B', (5, 5, 5))\nmsp.add_line((0, 0, 0), (1, 1, 1))\n");
    PolygonSoup soup = readPolygonSoup(file);
    EXPECT_EQ(soup.format, "DXF");
    std::vector<std::vector<Vec3>> expected = cubeQuadPoints();
    expected.push_back({kCubePoints[0], kCubePoints[1], kCubePoints[2]});
    expected.push_back({{5, 5, 5}, {6, 5, 5}, {6, 5, 6}});  // the block's face where inserted
    EXPECT_EQ(polygonPoints(soup), expected);
    EXPECT_EQ(soup.points.size(), 30u);
    EXPECT_EQ(soup.polygonPlace[0], firstEntityLine(file, "3DFACE"));
    EXPECT_GT(soup.polygonPlace[1], soup.polygonPlace[0]);
}

TEST_F(DxfTest, PolyfaceCubeFromAppendFace) {
    const std::string file = writeWithEzdxf(
        "polyface.dxf",
        "pf = msp.add_polyface()\nfor q in quads:\n    pf.append_face([pts[i] for i in q])\n"
        "pf2 = msp.add_polyface()\nfor q in quads:\n    pf2.append_face([pts[i] for i in q])\n"
        "pf2.optimize()\n");
    PolygonSoup soup = readPolygonSoup(file);
    ASSERT_EQ(soup.polygonCount(), 12u);
    std::vector<std::vector<Vec3>> expected = cubeQuadPoints();
    std::vector<std::vector<Vec3>> both = expected;
    both.insert(both.end(), expected.begin(), expected.end());
    EXPECT_EQ(polygonPoints(soup), both);
    // As written: one point per coordinate VERTEX (ezdxf shares equal corners of a polyface).
    EXPECT_EQ(soup.points.size(), coordinateVertices(file));
    EXPECT_GE(soup.points.size(), 16u);
    EXPECT_GT(soup.polygonPlace[0], firstEntityLine(file, "POLYLINE"));
}

TEST_F(DxfTest, MeshEntityCube) {
    const std::string file = writeWithEzdxf("mesh.dxf",
                                            "m = msp.add_mesh()\nwith m.edit_data() as d:\n"
                                            "    d.vertices = pts\n    d.faces = quads\n");
    PolygonSoup soup = readPolygonSoup(file);
    expectSoup(soup, kCubePoints, kCubeQuads);
}

// ezdxf expands the INSERTs itself (virtual_entities, multi_insert) and writes the faces it
// gets beside the drawing: the reader must place every block where ezdxf does.
TEST_F(DxfTest, InsertsPlaceBlocksWhereEzdxfDoes) {
    const std::string file = writeWithEzdxf(
        "insert.dxf",
        "blk = doc.blocks.new(name='CUBE', base_point=(0.5, 0.5, 0))\n"
        "for q in quads:\n    blk.add_3dface([pts[i] for i in q])\n"
        "two = doc.blocks.new(name='TWO')\n"
        "two.add_blockref('CUBE', (3, 0, 0), dxfattribs={'rotation': 90})\n"
        "two.add_3dface([(0, 0, 0), (1, 0, 0), (0, 1, 0)])\n"
        "msp.add_blockref('CUBE', (10, 0, 0), dxfattribs={'xscale': 2, 'yscale': 1, 'zscale': 0.5, "
        "'rotation': 30})\n"
        "msp.add_blockref('CUBE', (0, 5, 0), dxfattribs={'extrusion': (0.3, 0.4, 0.866)})\n"
        "grid = msp.add_blockref('CUBE', (0, 0, 7), dxfattribs={'rotation': 45})\n"
        "grid.grid(size=(2, 3), spacing=(4, 5))\n"
        "msp.add_blockref('TWO', (0, 0, -4), dxfattribs={'xscale': 1.5, 'yscale': 1.5, 'zscale': "
        "1.5})\n"
        "def faces(e):\n"
        "    if e.dxftype() == '3DFACE':\n"
        "        yield [e.dxf.vtx0, e.dxf.vtx1, e.dxf.vtx2, e.dxf.vtx3]\n"
        "    elif e.dxftype() == 'INSERT':\n"
        "        for one in (e.multi_insert() if e.mcount > 1 else [e]):\n"
        "            for v in one.virtual_entities():\n"
        "                yield from faces(v)\n"
        "with open(sys.argv[1] + '.expected', 'w') as out:\n"
        "    for e in msp:\n"
        "        for f in faces(e):\n"
        "            out.write(' '.join(repr(c) for p in f for c in p) + '\\n')\n");
    const std::vector<std::vector<Vec3>> expected = expectedFaces(file);
    ASSERT_EQ(expected.size(), 6u + 6u + 6u * 6u + 7u);  // a grid of 2 x 3, a block in a block
    expectFaces(readPolygonSoup(file), expected);
}

// ezdxf's MeshBuilder.from_polyface gives the faces of an open polygon mesh.
TEST_F(DxfTest, PolygonMeshGridsLikeEzdxf) {
    const std::string file =
        writeWithEzdxf("grid.dxf",
                       "grid = msp.add_polymesh(size=(3, 4))\n"
                       "closed = msp.add_polymesh(size=(3, 4))\nclosed.close(False, True)  # in N\n"
                       "for mesh in (grid, closed):\n"
                       "    for m in range(3):\n"
                       "        for n in range(4):\n"
                       "            mesh.set_mesh_vertex((m, n), (n, m, 0.25 * m * n))\n"
                       "from ezdxf.render import MeshBuilder\n"
                       "with open(sys.argv[1] + '.expected', 'w') as out:\n"
                       "    for f in MeshBuilder.from_polyface(grid).faces_as_vertices():\n"
                       "        out.write(' '.join(repr(c) for p in f for c in p) + '\\n')\n");
    const PolygonSoup soup = readPolygonSoup(file);
    ASSERT_EQ(soup.polygonCount(), 6u + 8u);  // the second wraps around in N: 2 x 4 quads
    EXPECT_EQ(soup.points.size(), 24u);
    PolygonSoup first = soup;
    first.offsets.resize(7);
    first.polygonPlace.resize(6);
    expectFaces(first, expectedFaces(file));
    // The last quad of the closed mesh joins column 3 to column 0: (1,3) (1,0) (2,0) (2,3).
    EXPECT_EQ(polygon(soup, 13), (std::vector<int>{12 + 7, 12 + 4, 12 + 8, 12 + 11}));
}

TEST_F(DxfTest, BadInsertsFail) {
    const std::string blocks =
        "  0\nSECTION\n  2\nBLOCKS\n  0\nBLOCK\n  2\nA\n  0\nINSERT\n  2\nA\n"
        "  0\nENDBLK\n  0\nENDSEC\n";
    const std::string face = "  0\n3DFACE\n 10\n0\n 11\n1\n 22\n1\n";
    expectError("self.dxf",
                blocks + "  0\nSECTION\n  2\nENTITIES\n  0\nINSERT\n  2\nA\n" + face +
                    "  0\nENDSEC\n  0\nEOF\n",
                {"line 9", "the block \"A\" inserts itself"});
    expectError("unknown.dxf",
                "  0\nSECTION\n  2\nENTITIES\n" + face + "  0\nINSERT\n  2\nB\n  0\nENDSEC\n",
                {"line 13", "INSERT of the block \"B\", which BLOCKS does not define"});
    // 12 nested blocks of 10 x 10 copies each: 10^24 faces.
    std::string nested =
        "  0\nSECTION\n  2\nBLOCKS\n  0\nBLOCK\n  2\nB0\n" + face + "  0\nENDBLK\n";
    for (int k = 1; k <= 12; ++k) {
        nested += "  0\nBLOCK\n  2\nB" + std::to_string(k) + "\n  0\nINSERT\n  2\nB" +
                  std::to_string(k - 1) + "\n 70\n10\n 71\n10\n  0\nENDBLK\n";
    }
    expectError("boom.dxf",
                nested +
                    "  0\nENDSEC\n  0\nSECTION\n  2\nENTITIES\n  0\nINSERT\n  2\nB12\n"
                    "  0\nENDSEC\n",
                {"with every INSERT expanded, would hold more than"});
}

TEST_F(DxfTest, BinaryAndBadDxfFail) {
    expectError("bin.dxf", std::string("AutoCAD Binary DXF\r\n\x1a\0\0\0", 25),
                {"binary DXF is not supported"});
    const std::string head = "  0\nSECTION\n  2\nENTITIES\n  0\n3DFACE\n 10\n";
    expectError("nan.dxf", head + "nan\n  0\nENDSEC\n  0\nEOF\n",
                {"line 8", "coordinate \"nan\" (group 10) is not a finite"});
    expectError("code.dxf", head + "0\nten\nx\n", {"line 9", "expected a group code", "\"ten\""});
    expectError("open.dxf", head + "0\n", {"line 1", "the ENTITIES section has no ENDSEC"});
    const std::string polyface =
        "  0\nSECTION\n  2\nENTITIES\n  0\nPOLYLINE\n 70\n64\n"
        "  0\nVERTEX\n 10\n0\n 20\n0\n 30\n0\n 70\n192\n  0\nVERTEX\n 10\n1\n 20\n0\n 30\n0\n "
        "70\n192\n"
        "  0\nVERTEX\n 10\n0\n 20\n1\n 30\n0\n 70\n192\n"
        "  0\nVERTEX\n 70\n128\n 71\n1\n 72\n-2\n 73\n";
    PolygonSoup soup = read("ok.dxf", polyface + "3\n  0\nSEQEND\n  0\nENDSEC\n  0\nEOF\n");
    expectSoup(soup, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
    EXPECT_EQ(soup.polygonPlace[0], 39);
    expectError("range.dxf", polyface + "4\n  0\nSEQEND\n  0\nENDSEC\n  0\nEOF\n",
                {"line 39", "refers to vertex 4 but the polyface mesh has 3 vertices"});
    expectError("seq.dxf", polyface + "3\n  0\nENDSEC\n  0\nEOF\n",
                {"line 5", "the POLYLINE has no SEQEND"});
    expectError("mesh.dxf",
                "  0\nSECTION\n  2\nENTITIES\n  0\nMESH\n 92\n1000000000\n 10\n0\n  0\nENDSEC\n",
                {"line 7", "MESH vertex count 1000000000 is more than its groups hold"});
    expectError(
        "grid.dxf",
        "  0\nSECTION\n  2\nENTITIES\n  0\nPOLYLINE\n 70\n16\n 71\n4294967296\n 72\n"
        "4294967296\n  0\nSEQEND\n  0\nENDSEC\n",
        {"line 5", "a polygon mesh of 4294967296 x 4294967296 vertices (groups 71, 72) has 0"});
    expectError("empty.dxf", "  0\nSECTION\n  2\nENTITIES\n  0\nENDSEC\n  0\nEOF\n", {"no faces"});
}

// ---------------------------------------------------------------------------------------------
// Every format

TEST_F(FacetReadersTest, EmptyMissingAndUnknownFilesFail) {
    for (const char* name : {"e.stl", "e.obj", "e.off", "e.ply", "e.wrl", "e.dxf"})
        expectError(name, "", {"cannot read \"" + path(name) + "\": the file is empty"});
    expectError("m.3ds", "x",
                {"unknown faceted format extension \".3ds\"", ".stl .obj .off .ply .wrl .dxf"});
    expectError("noext", "x", {"no file extension"});
    try {
        readPolygonSoup(path("missing.obj"));
        ADD_FAILURE() << "no error for a missing file";
    } catch (const MeshIoError& e) {
        EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
            << e.what();
    }
}

// Deterministic damage to a good file: a cut, a few bytes changed, a line deleted or repeated.
std::string mutate(const std::string& good, std::mt19937& random) {
    std::string bad = good;
    switch (random() % 4) {
        case 0:
            bad.resize(random() % good.size());
            break;
        case 1:
            for (int k = 0; k < 1 + static_cast<int>(random() % 4); ++k)
                bad[random() % bad.size()] = static_cast<char>(random() % 256);
            break;
        case 2:
        case 3: {
            std::vector<size_t> starts{0};
            for (size_t i = 0; i + 1 < good.size(); ++i)
                if (good[i] == '\n') starts.push_back(i + 1);
            const size_t line = random() % starts.size();
            const size_t end = line + 1 < starts.size() ? starts[line + 1] : good.size();
            const std::string text = good.substr(starts[line], end - starts[line]);
            if (random() % 4 == 2)
                bad.erase(starts[line], end - starts[line]);
            else
                bad.insert(starts[line], text);
            break;
        }
    }
    return bad;
}

// A small DXF of every kind of facet entity, blocks and inserts, for the mutation test.
std::string smallDxf() {
    auto groups = [](std::initializer_list<std::pair<int, const char*>> list) {
        std::string out;
        for (const auto& [code, value] : list) out += std::to_string(code) + "\n" + value + "\n";
        return out;
    };
    return groups({{0, "SECTION"}, {2, "BLOCKS"}, {0, "BLOCK"},   {2, "T"},        {10, "1"},
                   {20, "0"},      {30, "0"},     {0, "3DFACE"},  {10, "0"},       {20, "0"},
                   {30, "0"},      {11, "1"},     {21, "0"},      {31, "0"},       {12, "1"},
                   {22, "1"},      {32, "0"},     {13, "1"},      {23, "1"},       {33, "0"},
                   {0, "ENDBLK"},  {0, "ENDSEC"}, {0, "SECTION"}, {2, "ENTITIES"}, {0, "INSERT"},
                   {2, "T"},       {10, "5"},     {20, "0"},      {30, "0"},       {41, "2"},
                   {50, "30"},     {70, "2"},     {71, "2"},      {44, "3"},       {45, "3"},
                   {210, "0"},     {220, "0.6"},  {230, "0.8"},   {0, "POLYLINE"}, {70, "64"},
                   {0, "VERTEX"},  {10, "0"},     {20, "0"},      {30, "0"},       {70, "192"},
                   {0, "VERTEX"},  {10, "1"},     {20, "0"},      {30, "0"},       {70, "192"},
                   {0, "VERTEX"},  {10, "0"},     {20, "1"},      {30, "0"},       {70, "192"},
                   {0, "VERTEX"},  {70, "128"},   {71, "1"},      {72, "-2"},      {73, "3"},
                   {74, "0"},      {0, "SEQEND"}, {0, "MESH"},    {92, "3"},       {10, "0"},
                   {20, "0"},      {30, "1"},     {10, "1"},      {20, "0"},       {30, "1"},
                   {10, "0"},      {20, "1"},     {30, "1"},      {93, "4"},       {90, "3"},
                   {90, "0"},      {90, "1"},     {90, "2"},      {0, "ENDSEC"},   {0, "EOF"}});
}

class FacetMutationTest : public DxfTest {};

TEST_F(FacetMutationTest, DamagedFilesGiveAValidSoupOrAMeshIoError) {
    std::vector<std::pair<std::string, std::string>> good = {
        {"a.stl", stlBinary(cubeFacets())},
        {"b.stl", stlBinary(cubeFacets(), "solid binary")},
        {"c.stl", stlAscii(cubeFacets())},
        {"d.obj", cubeObj()},
        {"e.off", cubeOff("COFF")},
        {"f.ply", cubePlyAscii()},
        {"g.ply", cubePlyBinary(false, false, true)},
        {"h.ply", cubePlyBinary(true, true, false)},
        {"i.wrl", vrmlCube()},
        {"k.wrl", vrmlDefUseScene()},
        {"l.dxf", smallDxf()},
    };
    const std::string dxf = writeWithEzdxf(
        "src.dxf",
        "for q in quads:\n    msp.add_3dface([pts[i] for i in q])\n"
        "pf = msp.add_polyface()\nfor q in quads:\n    pf.append_face([pts[i] for i in q])\n"
        "m = msp.add_mesh()\nwith m.edit_data() as d:\n    d.vertices = pts\n    d.faces = "
        "quads\n");
    std::ifstream in(dxf, std::ios::binary);
    good.emplace_back("j.dxf", std::string((std::istreambuf_iterator<char>(in)),
                                           std::istreambuf_iterator<char>()));
    std::mt19937 random(20261217);
    for (const auto& [name, bytes] : good) {
        ASSERT_NO_THROW(read(name, bytes)) << name;
        int valid = 0, errors = 0;
        for (int round = 0; round < 300; ++round) {
            const std::string bad = mutate(bytes, random);
            try {
                PolygonSoup soup = read("bad_" + name, bad);
                expectValid(soup);
                ++valid;
            } catch (const MeshIoError&) {
                ++errors;
            } catch (const std::exception& e) {
                ADD_FAILURE() << name << " round " << round << ": " << typeid(e).name() << ": "
                              << e.what();
            }
        }
        EXPECT_GT(errors, 0) << name;  // damage is noticed
        std::cout << name << ": " << valid << " read, " << errors << " refused\n";
    }
}

// ---------------------------------------------------------------------------------------------
// Speed: a million triangles

double secondsToRead(const std::string& file, size_t polygons) {
    const auto start = std::chrono::steady_clock::now();
    PolygonSoup soup = readPolygonSoup(file);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(soup.polygonCount(), polygons);
    return seconds;
}

TEST_F(FacetReadersTest, AMillionTrianglesReadQuickly) {
#if defined(__SANITIZE_ADDRESS__)  // g++ -fsanitize=address (the asan-ubsan preset)
    // Instrumented code is 5-50x slower: the bounds below would measure the sanitizers.
    GTEST_SKIP() << "a speed test, meaningless in a sanitizer build";
#endif
    constexpr int kSide = 708;  // 2 x 707 x 707 = 999698 triangles
    std::string obj, ply = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                           std::to_string(kSide * kSide) +
                           "\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face " +
                           std::to_string(2 * (kSide - 1) * (kSide - 1)) +
                           "\nproperty list uchar int vertex_indices\nend_header\n";
    std::vector<std::vector<Vec3>> none;
    std::string stl = stlBinary(none);
    for (int j = 0; j < kSide; ++j) {
        for (int i = 0; i < kSide; ++i) {
            obj += "v " + std::to_string(i) + " " + std::to_string(j) + " 0.125\n";
            for (float x : {static_cast<float>(i), static_cast<float>(j), 0.125f})
                append<float>(ply, x);
        }
    }
    uint32_t triangles = 0;
    for (int j = 0; j + 1 < kSide; ++j) {
        for (int i = 0; i + 1 < kSide; ++i) {
            const int a = j * kSide + i, b = a + 1, c = a + kSide + 1, d = a + kSide;
            for (const std::array<int, 3>& t :
                 {std::array<int, 3>{a, b, c}, std::array<int, 3>{a, c, d}}) {
                obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
                       std::to_string(t[2] + 1) + "\n";
                append<uint8_t>(ply, 3);
                for (int k : t) append<int32_t>(ply, k);
                for (int k = 0; k < 3; ++k) append<float>(stl, 0.0f);
                for (int k : t)
                    for (float x :
                         {static_cast<float>(k % kSide), static_cast<float>(k / kSide), 0.125f})
                        append<float>(stl, x);
                append<uint16_t>(stl, 0);
                ++triangles;
            }
        }
    }
    std::memcpy(&stl[80], &triangles, 4);
    const double stlSeconds = secondsToRead(write("big.stl", stl), triangles);
    const double plySeconds = secondsToRead(write("big.ply", ply), triangles);
    const double objSeconds = secondsToRead(write("big.obj", obj), triangles);
    std::cout << triangles << " triangles: binary STL " << stlSeconds << " s, binary PLY "
              << plySeconds << " s, ASCII OBJ " << objSeconds << " s (" << obj.size() / 1000000
              << " MB)\n";
    // Generous bounds for a loaded machine; a per-token allocation or a quadratic step fails them.
    EXPECT_LT(stlSeconds, 2.0);
    EXPECT_LT(plySeconds, 2.0);
    EXPECT_LT(objSeconds, 6.0);
}

}  // namespace
}  // namespace shellforge
