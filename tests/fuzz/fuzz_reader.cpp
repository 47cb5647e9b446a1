// libFuzzer target for the readers of one file format, chosen at compile time: FUZZ_EXTENSION
// is the extension that picks the format (".stl", ".obj", ...); FUZZ_MESH_READER feeds the
// bytes to readMeshFromBytes (io/mesh_io.h: OBJ, STL, MSH) and FUZZ_SOUP_READER to
// readPolygonSoupFromBytes (io/facet_readers.h: STL, OBJ, OFF, PLY, VRML, DXF); OBJ and STL
// have both. A MeshIoError is the clean outcome; any other exception, a crash or a sanitizer
// report is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "io/facet_readers.h"
#include "io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    const std::string path = std::string("fuzz") + FUZZ_EXTENSION;
    auto readCleanly = [&](auto read) {
        try {
            (void)read(path, bytes);
        } catch (const shellforge::MeshIoError&) {
            // A malformed file, refused with a message.
        } catch (const std::exception& e) {
            std::fprintf(stderr, "fuzz reader %s: not a MeshIoError: %s\n", FUZZ_EXTENSION, e.what());
            std::abort();
        }
    };
#ifdef FUZZ_MESH_READER
    readCleanly(shellforge::readMeshFromBytes);
#endif
#ifdef FUZZ_SOUP_READER
    readCleanly(shellforge::readPolygonSoupFromBytes);
#endif
    return 0;
}
