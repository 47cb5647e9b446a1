// PLY (Stanford polygon file): a text header naming elements and their typed properties, then
// the records, as text (one record a line) or binary in either byte order. Only the vertex
// element's x y z and the face element's vertex_indices (or vertex_index) list are kept.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "io/internal/soup_readers.h"
#include "io/internal/text_scan.h"

namespace shellforge::soup_readers {
namespace {

using text_scan::Lexer;
using text_scan::Places;

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct PlyTypeName {
    std::string_view name;
    PlyType type;
};
constexpr PlyTypeName kPlyTypes[] = {
    {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
    {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
    {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
    {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
    {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
    {"float64", PlyType::Float64}};

size_t sizeOf(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8:
            return 1;
        case PlyType::Int16:
        case PlyType::UInt16:
            return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32:
            return 4;
        case PlyType::Float64:
            return 8;
    }
    return 8;
}

bool isInteger(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

// What a property is for: a coordinate of the vertex element, the face element's corner list,
// or nothing (skipped).
enum class Role { X, Y, Z, Corners, Skipped };

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;
    bool isList = false;
    PlyType countType = PlyType::UInt8;
    Role role = Role::Skipped;
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    long line = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, LittleEndian, BigEndian };

struct PlyHeader {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
};

// ---------------------------------------------------------------------------------------------
// Header

PlyType parseType(const Lexer& lex, std::string_view token) {
    for (const PlyTypeName& t : kPlyTypes) {
        if (token == t.name) return t.type;
    }
    lex.fail("unknown PLY property type " + lex.describe(token) +
             " (char uchar short ushort int uint float double, or int8 .. float64)");
}

void readProperty(Lexer& lex, PlyElement& element) {
    PlyProperty property;
    std::string_view token = lex.nextOnLine();
    if (token == "list") {
        property.isList = true;
        property.countType = parseType(lex, lex.nextOnLine());
        if (!isInteger(property.countType)) lex.fail("a list count type must be an integer type");
        token = lex.nextOnLine();
    }
    property.type = parseType(lex, token);
    std::string_view name = lex.nextOnLine();
    if (name.empty()) lex.fail("expected a property name, found the end of the line");
    property.name = std::string(name);
    if (element.name == "vertex" && !property.isList) {
        if (name == "x") property.role = Role::X;
        if (name == "y") property.role = Role::Y;
        if (name == "z") property.role = Role::Z;
    }
    if (element.name == "face" && property.isList &&
        (name == "vertex_indices" || name == "vertex_index")) {
        if (!isInteger(property.type)) lex.fail("face vertex indices must have an integer type");
        property.role = Role::Corners;
    }
    element.properties.push_back(std::move(property));
}

PlyFormat readFormat(Lexer& lex) {
    std::string_view format = lex.nextOnLine();
    if (format == "ascii") return PlyFormat::Ascii;
    if (format == "binary_little_endian") return PlyFormat::LittleEndian;
    if (format == "binary_big_endian") return PlyFormat::BigEndian;
    lex.fail("unknown PLY format " + lex.describe(format) +
             " (ascii, binary_little_endian or binary_big_endian expected)");
}

// Each element has x y z (vertex) or its corner list (face) exactly once, or none of them.
void checkRoles(const Lexer& lex, const PlyHeader& header) {
    bool vertex = false, face = false;
    for (const PlyElement& e : header.elements) {
        int seen[5] = {0, 0, 0, 0, 0};
        for (const PlyProperty& p : e.properties) ++seen[static_cast<int>(p.role)];
        if (e.name == "vertex") {
            if (vertex) lex.fail("more than one \"vertex\" element");
            vertex = true;
            if (seen[0] != 1 || seen[1] != 1 || seen[2] != 1)
                lex.fail("the vertex element needs one x, one y and one z property");
        }
        if (e.name == "face") {
            if (face) lex.fail("more than one \"face\" element");
            face = true;
            if (seen[3] != 1) {
                lex.fail(
                    "the face element needs one list property named vertex_indices or "
                    "vertex_index");
            }
        }
    }
    if (!vertex) lex.fail("the header has no \"vertex\" element");
    if (!face) lex.fail("the header has no \"face\" element");
}

PlyHeader readHeader(Lexer& lex) {
    PlyHeader header;
    if (lex.nextOnLine() != "ply") lex.fail("expected \"ply\" on the first line");
    bool sawFormat = false;
    for (;;) {
        lex.skipLine();
        std::string_view keyword = lex.nextOnLine();
        if (keyword == "format") {
            header.format = readFormat(lex);
            std::string_view version = lex.nextOnLine();
            if (version != "1.0") lex.fail("unsupported PLY version " + lex.describe(version));
            sawFormat = true;
        } else if (keyword == "element") {
            PlyElement element;
            element.name = std::string(lex.nextOnLine());
            element.line = lex.line();
            long long count = lex.integerFrom(lex.nextOnLine(), "the element count");
            if (count < 0) lex.fail("negative element count " + std::to_string(count));
            element.count = static_cast<uint64_t>(count);
            header.elements.push_back(std::move(element));
        } else if (keyword == "property") {
            if (header.elements.empty()) lex.fail("a property before any element");
            readProperty(lex, header.elements.back());
        } else if (keyword == "end_header") {
            break;
        } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
            lex.fail("unknown PLY header keyword " + lex.describe(keyword));
        }
        if (lex.atEnd()) lex.fail("the header has no end_header line");
    }
    if (!sawFormat) lex.fail("the header has no format line");
    checkRoles(lex, header);
    lex.skipLine();
    return header;
}

// Smallest size of one record: fixed properties, list counts and a face's 3 corners (binary),
// 2 bytes a value (text: a digit and a separator). A count larger than the data allows fails
// here, before anything is reserved for it.
void checkCounts(const Places& places, const PlyHeader& header, uint64_t bodyBytes) {
    uint64_t needed = 0;
    for (const PlyElement& e : header.elements) {
        uint64_t record = 0;
        for (const PlyProperty& p : e.properties) {
            // A face's corner list holds 3 indices at least.
            const uint64_t values = p.role == Role::Corners ? 4 : 1;
            if (header.format == PlyFormat::Ascii)
                record += 2 * values;
            else
                record +=
                    p.isList ? sizeOf(p.countType) + (values - 1) * sizeOf(p.type) : sizeOf(p.type);
        }
        const uint64_t room = bodyBytes + 1 - std::min(needed, bodyBytes);
        if (record > 0 && e.count > room / record) {
            throw MeshIoError(places.line(
                e.line, "element \"" + e.name + "\" announces " + std::to_string(e.count) +
                            " records, more than the data can hold (" + std::to_string(bodyBytes) +
                            " bytes after the header, at least " + std::to_string(record) +
                            " bytes a record)"));
        }
        needed += e.count * record;
    }
}

// ---------------------------------------------------------------------------------------------
// Records

std::string recordName(const PlyElement& e, uint64_t i) {
    return "element \"" + e.name + "\" record " + std::to_string(i + 1) + " of " +
           std::to_string(e.count);
}

class AsciiRecords {
public:
    AsciiRecords(const Places& places, Lexer& lex, PolygonSoup& soup)
        : places_(places), lex_(lex), soup_(soup) {}

    void read(const PlyElement& e) {
        for (uint64_t i = 0; i < e.count && !e.properties.empty(); ++i) {
            std::string_view token = lex_.next();
            const long place = lex_.line();
            if (token.empty()) lex_.fail("file ends before " + recordName(e, i));
            Vec3 point;
            for (size_t k = 0; k < e.properties.size(); ++k) {
                if (k > 0) token = lex_.nextOnLine();
                readProperty(e, i, e.properties[k], token, point);
            }
            if (e.name == "vertex") soup_.points.push_back(point);
            if (e.name == "face") closePolygon(places_, soup_, place);
            token = lex_.nextOnLine();
            if (!token.empty()) {
                lex_.fail("expected the end of " + recordName(e, i) +
                          " (one record a line), found " + lex_.describe(token));
            }
        }
    }

private:
    // Messages are built only on failure: this runs once per value of the file.
    [[noreturn]] void failValue(const PlyElement& e, uint64_t i, const PlyProperty& p,
                                std::string_view what, std::string_view token) const {
        lex_.numberFrom(
            token, std::string(what) + " of property \"" + p.name + "\" of " + recordName(e, i));
        lex_.fail("expected an integer " + std::string(what) + " of property \"" + p.name +
                  "\" of " + recordName(e, i) + ", found " + lex_.describe(token));
    }

    void readProperty(const PlyElement& e, uint64_t i, const PlyProperty& p, std::string_view token,
                      Vec3& point) {
        double value;
        if (!p.isList) {
            if (text_scan::readNumber(token, value) != text_scan::NumberRead::Ok)
                failValue(e, i, p, "the value", token);
            if (p.role != Role::Skipped) point[static_cast<int>(p.role)] = value;
            return;
        }
        long long n;
        if (!text_scan::parseInt(token, n)) failValue(e, i, p, "the list count", token);
        if (n < 0 || static_cast<unsigned long long>(n) > lex_.remainingBytes() / 2 + 1)
            lex_.fail("list count " + std::to_string(n) + " of " + recordName(e, i) +
                      " is out of range");
        if (p.role == Role::Corners && n < 3)
            lex_.fail(recordName(e, i) + ": a face with " + std::to_string(n) +
                      " corners (3 or more expected)");
        for (long long k = 0; k < n; ++k) {
            std::string_view item = lex_.nextOnLine();
            if (p.role != Role::Corners) {
                if (text_scan::readNumber(item, value) != text_scan::NumberRead::Ok)
                    failValue(e, i, p, "a list item", item);
                continue;
            }
            long long index;
            if (!text_scan::parseInt(item, index)) failValue(e, i, p, "a vertex index", item);
            if (index < 0 || static_cast<unsigned long long>(index) > kMaxIndex)
                lex_.fail("vertex index " + std::to_string(index) + " of " + recordName(e, i) +
                          " is out of range");
            soup_.corners.push_back(static_cast<int>(index));
        }
    }

    const Places& places_;
    Lexer& lex_;
    PolygonSoup& soup_;
};

template <class Unsigned>
Unsigned swapBytes(Unsigned v) {
    Unsigned out = 0;
    for (size_t k = 0; k < sizeof(Unsigned); ++k) {
        out = static_cast<Unsigned>((out << 8) | (v & 0xff));
        v = static_cast<Unsigned>(v >> 8);
    }
    return out;
}

class BinaryRecords {
public:
    BinaryRecords(const Places& places, std::string_view data, size_t body, bool bigEndian,
                  PolygonSoup& soup)
        : places_(places),
          begin_(reinterpret_cast<const unsigned char*>(data.data())),
          p_(begin_ + body),
          end_(begin_ + data.size()),
          swap_(bigEndian != (std::endian::native == std::endian::big)),
          soup_(soup) {}

    void read(const PlyElement& e) {
        for (uint64_t i = 0; i < e.count && !e.properties.empty(); ++i) {
            const long place = static_cast<long>(p_ - begin_);
            Vec3 point;
            for (const PlyProperty& p : e.properties) readProperty(e, i, p, point);
            if (e.name == "vertex") soup_.points.push_back(point);
            if (e.name == "face") closePolygon(places_, soup_, place);
        }
    }

private:
    void need(size_t bytes, const PlyElement& e, uint64_t i, const PlyProperty& p) const {
        if (static_cast<size_t>(end_ - p_) >= bytes) return;
        throw MeshIoError(places_.byte(
            static_cast<uint64_t>(p_ - begin_),
            "file ends inside " + recordName(e, i) + " (property \"" + p.name + "\")"));
    }

    template <class T>
    T take() {
        using Bits = std::conditional_t<
            sizeof(T) == 1, uint8_t,
            std::conditional_t<sizeof(T) == 2, uint16_t,
                               std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
        Bits bits;
        std::memcpy(&bits, p_, sizeof bits);
        p_ += sizeof bits;
        if (swap_) bits = swapBytes(bits);
        return std::bit_cast<T>(bits);
    }

    double value(PlyType t) {
        switch (t) {
            case PlyType::Int8:
                return take<int8_t>();
            case PlyType::UInt8:
                return take<uint8_t>();
            case PlyType::Int16:
                return take<int16_t>();
            case PlyType::UInt16:
                return take<uint16_t>();
            case PlyType::Int32:
                return take<int32_t>();
            case PlyType::UInt32:
                return take<uint32_t>();
            case PlyType::Float32:
                return take<float>();
            case PlyType::Float64:
                return take<double>();
        }
        return 0;
    }

    void readProperty(const PlyElement& e, uint64_t i, const PlyProperty& p, Vec3& point) {
        const uint64_t at = static_cast<uint64_t>(p_ - begin_);
        if (!p.isList) {
            need(sizeOf(p.type), e, i, p);
            const double v = value(p.type);
            if (p.role == Role::Skipped) return;
            if (!std::isfinite(v)) {
                throw MeshIoError(places_.byte(at, "property \"" + p.name + "\" of " +
                                                       recordName(e, i) +
                                                       " is not a finite number"));
            }
            point[static_cast<int>(p.role)] = v;
            return;
        }
        need(sizeOf(p.countType), e, i, p);
        const double n = value(p.countType);
        const size_t item = sizeOf(p.type);
        if (n < 0 || n > static_cast<double>(end_ - p_) / static_cast<double>(item)) {
            throw MeshIoError(places_.byte(
                at, "list count " + std::to_string(static_cast<long long>(n)) + " of property \"" +
                        p.name + "\" of " + recordName(e, i) + " runs past the end of the file"));
        }
        if (p.role != Role::Corners) {
            p_ += static_cast<size_t>(n) * item;
            return;
        }
        if (n < 3)
            throw MeshIoError(places_.byte(at, recordName(e, i) + ": a face with " +
                                                   std::to_string(static_cast<int>(n)) +
                                                   " corners (3 or more expected)"));
        for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
            const double index = value(p.type);
            if (index < 0 || index > static_cast<double>(kMaxIndex)) {
                throw MeshIoError(places_.byte(
                    at, recordName(e, i) + ": vertex index " +
                            std::to_string(static_cast<long long>(index)) + " is out of range"));
            }
            soup_.corners.push_back(static_cast<int>(index));
        }
    }

    const Places& places_;
    const unsigned char* begin_;
    const unsigned char* p_;
    const unsigned char* end_;
    bool swap_;
    PolygonSoup& soup_;
};

// Faces may come before the vertices, so their indices are checked once everything is read.
void checkCorners(const Places& places, const PolygonSoup& soup) {
    for (size_t f = 0; f < soup.polygonCount(); ++f) {
        for (int c = soup.offsets[f]; c < soup.offsets[f + 1]; ++c) {
            if (static_cast<size_t>(soup.corners[c]) < soup.points.size()) continue;
            const std::string what = "face " + std::to_string(f + 1) + " refers to vertex " +
                                     std::to_string(soup.corners[c]) + " but the file has " +
                                     std::to_string(soup.points.size()) +
                                     " vertices (PLY indices start at 0)";
            const long place = soup.polygonPlace[f];
            throw MeshIoError(soup.placesAreBytes ? places.byte(static_cast<uint64_t>(place), what)
                                                  : places.line(place, what));
        }
    }
}

}  // namespace

PolygonSoup readPly(const Places& places, std::string_view data) {
    Lexer lex(places, data);
    const PlyHeader header = readHeader(lex);
    const size_t body = static_cast<size_t>(lex.position() - data.data());
    checkCounts(places, header, data.size() - body);
    PolygonSoup soup;
    for (const PlyElement& e : header.elements) {
        if (e.name == "vertex") soup.points.reserve(e.count);
        if (e.name == "face") {
            soup.offsets.reserve(e.count + 1);
            soup.polygonPlace.reserve(e.count);
            soup.corners.reserve(3 * e.count);
        }
    }
    if (header.format == PlyFormat::Ascii) {
        soup.format = "PLY ASCII";
        AsciiRecords records(places, lex, soup);
        for (const PlyElement& e : header.elements) records.read(e);
    } else {
        const bool big = header.format == PlyFormat::BigEndian;
        soup.format = big ? "PLY binary big endian" : "PLY binary little endian";
        soup.placesAreBytes = true;
        BinaryRecords records(places, data, body, big, soup);
        for (const PlyElement& e : header.elements) records.read(e);
    }
    if (soup.points.size() > kMaxIndex) throw MeshIoError(places.file("too many vertices"));
    checkCorners(places, soup);
    return soup;
}

}  // namespace shellforge::soup_readers
