#pragma once
// The extension a file's format is chosen by, shared by the mesh writers and the deck writers.
#include <string>

namespace shellforge::file_extension {

// ".msh" of "out/Model.MSH": from the last dot after the last slash, lower-cased; "" if none.
inline std::string lowerExtension(const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    const std::size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
    std::string ext = path.substr(dot);
    for (char& c : ext) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
    return ext;
}

}  // namespace shellforge::file_extension
