#pragma once
// The per-format readers behind readPolygonSoup (io/facet_readers.h), one file each, and the
// small helpers they share for filling a PolygonSoup. Each takes the whole file's bytes and
// throws MeshIoError through `places`; readPolygonSoup checks the result's invariants.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "io/internal/text_scan.h"
#include "io/polygon_soup.h"

namespace shellforge::soup_readers {

PolygonSoup readStl(const text_scan::Places& places, std::string_view data);
PolygonSoup readObj(const text_scan::Places& places, std::string_view data);
PolygonSoup readOff(const text_scan::Places& places, std::string_view data);
PolygonSoup readPly(const text_scan::Places& places, std::string_view data);
PolygonSoup readVrml(const text_scan::Places& places, std::string_view data);
PolygonSoup readDxf(const text_scan::Places& places, std::string_view data);

// Corner and point indices are ints: more than this many is refused before it overflows.
constexpr std::size_t kMaxIndex = static_cast<std::size_t>(std::numeric_limits<int>::max()) - 1;

// Ends the polygon whose corners were appended since the last one, started at `place`.
inline void closePolygon(const text_scan::Places& places, PolygonSoup& soup, long place) {
    if (soup.corners.size() > kMaxIndex)
        throw MeshIoError(places.file("more polygon corners than one soup can index"));
    soup.offsets.push_back(static_cast<int>(soup.corners.size()));
    soup.polygonPlace.push_back(place);
}

}  // namespace shellforge::soup_readers
