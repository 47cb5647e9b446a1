#pragma once
// Numbers for fixed-width fields: the shortest text that reads back as the same double if it
// fits in `width` characters, else the value rounded to the most significant digits that fit
// (at least 1). Shared by the deck writers (INP 20, BDF large field 16, Sesam 16 characters).
#include <algorithm>
#include <charconv>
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

// Exponent form for FORTRAN Ew.d fields (Sesam's 4E16.8): "d.dddE+XX", upper-case E, always a
// decimal point -- an Ew.d input field without one has its last d digits read as the fraction
// ("1E+00" read by E16.8 is 1e-8) -- and the most fraction digits that fit in `width` (at least
// one), so it reads back as the same double whenever its shortest form would fit, and every
// field has the conventional look (" 1.000000000E+00"; DNV's own reader takes integer fields
// only with 8 or 9 fraction digits). -0 is written as 0. Returns the length (<= width for any
// finite value when width >= 9: "-1.0E-308").
inline std::size_t formatExponentWithin(double v, std::size_t width, char* out) {
    constexpr std::size_t kRoom = 32;
    if (v == 0.0) v = 0.0;  // drops the sign of -0
    std::to_chars_result result{out, std::errc{}};
    for (int fraction = 16; fraction >= 1; --fraction) {
        result = std::to_chars(out, out + kRoom, v, std::chars_format::scientific, fraction);
        if (static_cast<std::size_t>(result.ptr - out) <= width) break;
    }
    std::replace(out, result.ptr, 'e', 'E');
    return static_cast<std::size_t>(result.ptr - out);
}

inline std::string exponentWithin(double v, std::size_t width) {
    char buffer[32];
    return std::string(buffer, formatExponentWithin(v, width, buffer));
}

}  // namespace shellforge::number_field
