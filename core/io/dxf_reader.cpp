#include "io/internal/soup_readers.h"

namespace shellforge::soup_readers {

PolygonSoup readDxf(const text_scan::Places& places, std::string_view) {
    throw MeshIoError(places.file("not yet"));
}

}  // namespace shellforge::soup_readers
