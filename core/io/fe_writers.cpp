// Placeholder on the analysis branch until the decks branch lands (its fe_writers.cpp replaces this).
#include "io/fe_writers.h"

namespace shellforge {

std::optional<DeckFormat> deckFormatFromPath(const std::string& path) {
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos) return std::nullopt;
    std::string ext = path.substr(dot);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".inp") return DeckFormat::Inp;
    if (ext == ".bdf") return DeckFormat::Bdf;
    if (ext == ".fem") return DeckFormat::Fem;
    return std::nullopt;
}

}  // namespace shellforge
