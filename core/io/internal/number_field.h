#pragma once
// Numbers for fixed-width fields: the shortest text that reads back as the same double if it
// fits in `width` characters, else the value rounded to the most significant digits that fit
// (at least 1). Shared by the deck writers (INP 20, BDF large field 16, Sesam 16 characters).
#include <algorithm>
#include <charconv>
#include <cstring>
#include <string>

namespace shellforge::number_field {

// Writes into `out` (at least 32 chars) and returns the length written (<= width when the
// value can be written in `width` characters at all: width >= 8 always suffices for finite values).
inline std::size_t formatWithin(double v, std::size_t width, char* out) {
    constexpr std::size_t kRoom = 32;
    auto result = std::to_chars(out, out + kRoom, v);
    for (int digits = 16; static_cast<std::size_t>(result.ptr - out) > width && digits > 1; --digits)
        result = std::to_chars(out, out + kRoom, v, std::chars_format::general, digits);
    return static_cast<std::size_t>(result.ptr - out);
}

inline std::string within(double v, std::size_t width) {
    char buffer[32];
    return std::string(buffer, formatWithin(v, width, buffer));
}

// Exponent form for FORTRAN Ew.d fields (Sesam's 4E16.8): "d.dddE+XX" with an upper-case E and
// always a decimal point -- an Ew.d input field without one has its last d digits read as the
// fraction ("1E+00" read by E16.8 is 1e-8). The shortest round-trip mantissa if it fits in
// `width`, else the most significant digits that fit; -0 is written as 0. Returns the length
// (<= width for any finite value when width >= 9: "-1.0E-308").
inline std::size_t formatExponentWithin(double v, std::size_t width, char* out) {
    constexpr std::size_t kRoom = 32;
    if (v == 0.0) v = 0.0;  // drops the sign of -0
    auto result = std::to_chars(out, out + kRoom, v, std::chars_format::scientific);
    char* e = std::find(out, result.ptr, 'e');
    if (std::find(out, e, '.') == e) {  // "1e+00": one significant digit, give it its ".0"
        std::memmove(e + 2, e, static_cast<std::size_t>(result.ptr - e));
        e[0] = '.';
        e[1] = '0';
        result.ptr += 2;
    }
    for (int fraction = 15; static_cast<std::size_t>(result.ptr - out) > width && fraction > 1; --fraction)
        result = std::to_chars(out, out + kRoom, v, std::chars_format::scientific, fraction);
    std::replace(out, result.ptr, 'e', 'E');
    return static_cast<std::size_t>(result.ptr - out);
}

inline std::string exponentWithin(double v, std::size_t width) {
    char buffer[32];
    return std::string(buffer, formatExponentWithin(v, width, buffer));
}

}  // namespace shellforge::number_field
