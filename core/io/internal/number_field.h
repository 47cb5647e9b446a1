#pragma once
// Numbers for fixed-width fields: the shortest text that reads back as the same double if it
// fits in `width` characters, else the value rounded to the most significant digits that fit
// (at least 1). Shared by the deck writers (INP 20, BDF large field 16, Sesam 16 characters).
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

}  // namespace shellforge::number_field
