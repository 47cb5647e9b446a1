#pragma once
// Reading untrusted mesh files: the whole file into memory, numbers with std::from_chars,
// whitespace-separated tokens with line numbers, and messages that name the file and the place.
// Shared by readMesh (mesh_readers.cpp) and readPolygonSoup (facet_readers.cpp and the per-format
// readers beside it). Tokens are string_views into the file: no allocation per token.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

#include "io/mesh_io.h"

namespace shellforge::text_scan {

// How messages name the file and the place. readMesh keeps its historical "a.obj:4: what";
// readPolygonSoup writes "cannot read "a.obj": line 4: what" and "... byte 684: what".
class Places {
public:
    enum class Style { PathColon, CannotRead };

    Places(const std::string& path, Style style) : path_(path), style_(style) {}

    const std::string& path() const { return path_; }

    // About the whole file (no place).
    std::string file(const std::string& what) const {
        return style_ == Style::PathColon ? path_ + ": " + what
                                          : "cannot read \"" + path_ + "\": " + what;
    }
    std::string line(long line, const std::string& what) const {
        return style_ == Style::PathColon ? path_ + ":" + std::to_string(line) + ": " + what
                                          : file("line " + std::to_string(line) + ": " + what);
    }
    std::string byte(uint64_t offset, const std::string& what) const {
        return file("byte " + std::to_string(offset) + ": " + what);
    }
    // The file could not be opened or read; `reason` is the system's.
    std::string system(const char* verb, const std::string& reason) const {
        return style_ == Style::PathColon ? std::string(verb) + " " + path_ + ": " + reason
                                          : file(reason);
    }

private:
    const std::string& path_;
    Style style_;
};

inline std::string readWholeFile(const Places& places) {
    std::FILE* file = std::fopen(places.path().c_str(), "rb");
    if (!file) throw MeshIoError(places.system("cannot open", std::strerror(errno)));
    std::string data;
    // Read in chunks until EOF rather than trusting the size reported up front, which is wrong
    // for pipes and for files that change while being read.
    constexpr size_t kChunk = size_t{1} << 20;
    size_t used = 0;
    for (;;) {
        data.resize(used + kChunk);
        size_t got = std::fread(data.data() + used, 1, kChunk, file);
        used += got;
        if (got < kChunk) break;
    }
    data.resize(used);
    bool failed = std::ferror(file);
    int error = errno;
    std::fclose(file);
    if (failed) throw MeshIoError(places.system("cannot read", std::strerror(error)));
    return data;
}

// A token as shown in a message: quoted, shortened, with unprintable bytes escaped, so that
// garbage input gives a readable one-line message.
inline std::string show(std::string_view token) {
    if (token.empty()) return "nothing";
    std::string out = "\"";
    size_t n = std::min<size_t>(token.size(), 40);
    for (size_t i = 0; i < n; ++i) {
        unsigned char c = static_cast<unsigned char>(token[i]);
        if (c >= 32 && c < 127) {
            out.push_back(static_cast<char>(c));
        } else {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
        }
    }
    if (token.size() > n) out += "...";
    return out + "\"";
}

enum class NumberRead { Ok, NotANumber, NotFinite };

// A whole token as a number: NotANumber if it is not one, NotFinite for "nan", "inf" and
// values beyond the type's range ("1e999").
template <class Number>
NumberRead readNumber(std::string_view s, Number& value) {
    if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);  // from_chars rejects '+'
    if (s.empty()) return NumberRead::NotANumber;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ptr != s.data() + s.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
        return NumberRead::NotANumber;
    if constexpr (std::is_floating_point_v<Number>) {
        if (ec == std::errc::result_out_of_range || !std::isfinite(value))
            return NumberRead::NotFinite;
    } else {
        if (ec == std::errc::result_out_of_range) return NumberRead::NotFinite;
    }
    return NumberRead::Ok;
}

inline bool parseDouble(std::string_view s, double& value) {
    return readNumber(s, value) == NumberRead::Ok;
}
inline bool parseFloat(std::string_view s, float& value) {
    return readNumber(s, value) == NumberRead::Ok;
}
inline bool parseInt(std::string_view s, long long& value) {
    return readNumber(s, value) == NumberRead::Ok;
}

inline bool equalsIgnoreCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}

inline uint32_t readLittleEndian32(const unsigned char* p) {
    return uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
}

// Whitespace-separated tokens with line numbers. next() crosses line ends (MSH, ASCII STL);
// nextOnLine() and skipLine() give the line structure OBJ and MSH element lists need. With a
// comment character set, everything from it to the end of the line is blank (OFF, PLY, VRML).
class Lexer {
public:
    Lexer(const Places& places, std::string_view text)
        : places_(places), p_(text.data()), end_(text.data() + text.size()) {}

    void setComment(char comment) { comment_ = comment; }

    std::string_view next() {
        for (;;) {
            while (p_ < end_ && isSpace(*p_)) {
                if (*p_ == '\n') ++line_;
                ++p_;
            }
            if (p_ < end_ && *p_ == comment_ && comment_ != 0) {
                skipComment();
                continue;
            }
            break;
        }
        // At the end of the file, errors point at the last token read, not at the empty line
        // after the final newline.
        if (p_ >= end_) return {};
        return take();
    }

    // A token as shown in a message; an empty one is the end of the line or of the file.
    std::string describe(std::string_view token) const {
        if (!token.empty()) return show(token);
        return p_ >= end_ ? "the end of the file" : "the end of the line";
    }

    std::string_view nextOnLine() {
        while (p_ < end_ && *p_ != '\n' && isSpace(*p_)) ++p_;
        if (p_ < end_ && *p_ == comment_ && comment_ != 0) skipComment();
        if (p_ < end_ && *p_ == '\n') {
            tokenLine_ = line_;
            return {};
        }
        return take();
    }

    // The rest of the current line without surrounding blanks; stays on the line.
    std::string_view restOfLine() {
        while (p_ < end_ && *p_ != '\n' && isSpace(*p_)) ++p_;
        const char* start = p_;
        while (p_ < end_ && *p_ != '\n') ++p_;
        const char* stop = p_;
        while (stop > start && isSpace(stop[-1])) --stop;
        tokenLine_ = line_;
        return {start, static_cast<size_t>(stop - start)};
    }

    void skipLine() {
        while (p_ < end_ && *p_ != '\n') ++p_;
        if (p_ < end_) {
            ++p_;
            ++line_;
        }
    }

    bool atEnd() const { return p_ >= end_; }
    size_t remainingBytes() const { return static_cast<size_t>(end_ - p_); }
    const char* position() const { return p_; }
    int line() const { return tokenLine_; }

    [[noreturn]] void fail(const std::string& what) const {
        throw MeshIoError(places_.line(tokenLine_, what));
    }

    double number(std::string_view what) { return numberFrom(next(), what); }

    // `token` (just read) as a finite double; fails naming `what` was expected.
    double numberFrom(std::string_view token, std::string_view what) const {
        double value;
        NumberRead read = readNumber(token, value);
        if (read == NumberRead::NotFinite)
            fail(std::string(what) + " " + show(token) + " is not a finite number");
        if (read != NumberRead::Ok)
            fail("expected " + std::string(what) + ", found " + describe(token));
        return value;
    }

    long long integer(std::string_view what) { return integerFrom(next(), what); }

    long long integerFrom(std::string_view token, std::string_view what) const {
        long long value;
        if (!parseInt(token, value))
            fail("expected " + std::string(what) + ", found " + describe(token));
        return value;
    }

    // A non-negative count; also bounded by what the remaining bytes could possibly hold, so
    // a garbage header cannot make the caller reserve terabytes.
    size_t count(std::string_view what) {
        long long value = integer(what);
        if (value < 0)
            fail(std::string(what) + " must not be negative, found " + std::to_string(value));
        if (static_cast<unsigned long long>(value) > remainingBytes() + 1) {
            fail(std::string(what) + " is " + std::to_string(value) +
                 " but the rest of the file is far too short for that");
        }
        return static_cast<size_t>(value);
    }

    void expect(std::string_view keyword) {
        std::string_view token = next();
        if (!equalsIgnoreCase(token, keyword))
            fail("expected \"" + std::string(keyword) + "\", found " + describe(token));
    }

    // A double-quoted string on the current line (MSH physical names may contain spaces).
    std::string quoted(std::string_view what) {
        while (p_ < end_ && *p_ != '\n' && isSpace(*p_)) ++p_;
        tokenLine_ = line_;
        if (p_ >= end_ || *p_ != '"') fail("expected " + std::string(what) + " in double quotes");
        const char* start = ++p_;
        while (p_ < end_ && *p_ != '"' && *p_ != '\n') ++p_;
        if (p_ >= end_ || *p_ != '"') fail("unterminated " + std::string(what));
        std::string value(start, p_);
        ++p_;
        return value;
    }

    static bool isSpace(char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
    }

private:
    void skipComment() {
        while (p_ < end_ && *p_ != '\n') ++p_;
    }

    std::string_view take() {
        tokenLine_ = line_;
        const char* start = p_;
        while (p_ < end_ && !isSpace(*p_) && !(*p_ == comment_ && comment_ != 0)) ++p_;
        return {start, static_cast<size_t>(p_ - start)};
    }

    const Places& places_;
    const char* p_;
    const char* end_;
    char comment_ = 0;
    int line_ = 1;
    int tokenLine_ = 1;
};

}  // namespace shellforge::text_scan
