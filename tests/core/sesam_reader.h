#pragma once
// A strict reader of the Sesam Input Interface File (.FEM) for the tests, written from the
// record layout of "Sesam Input Interface File, File Description" (DNV Sesam 89-7012 rev. 9,
// 1996) and not from the writer: 72-character lines, an 8-character identifier of known name,
// 16-character fields (a blank, then an exponent-form number with a decimal point),
// continuation lines behind a blank identifier carrying four fields each but the last, text
// lines as the numbers before them announce, internal node and element numbers 1..N without
// gaps in increasing order, and every reference (element nodes, materials, thicknesses,
// eccentricities, set members, boundary-condition nodes, load cases, loaded nodes and
// elements) resolved. It is stricter than the format where the writer promises more: only
// shell element types 24, 25, 26, 28, six dofs per node, fix codes 0 and 1, no phase shift,
// names before what they name. The first violation throws SesamError "line N: what".
#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace shellforge::test {

class SesamError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct SesamElement {
    int type = 0;            // ELTYP
    std::vector<int> nodes;  // internal node numbers, Sesam's local order
    int material = 0;        // GELREF1 MATNO, 0 none
    int geometry = 0;        // GEONO, 0 none
    int eccentricity = 0;    // ECCNO, 0 none
};

struct SesamMaterial {
    std::string name;  // TDMATER, empty without one
    double young = 0.0, poisson = 0.0, density = 0.0, damping = 0.0, alpha = 0.0;
    std::optional<double> yield;
};

struct SesamSet {
    std::string name;
    int type = 0;    // ISTYPE: 1 nodes, 2 elements
    int origin = 0;  // ISORIG
    int records = 0; // GSETMEMB records (INDEX 1..records)
    std::vector<int> members;
};

struct SesamNodalLoad {
    int node = 0;
    std::array<double, 6> values{};
};

struct SesamSurfaceLoad {
    int element = 0;
    int side = 0;
    std::vector<double> values;  // one intensity per node of the element
};

struct SesamLoadCase {
    std::string name;
    std::optional<std::array<double, 3>> gravity;
    std::vector<SesamNodalLoad> nodalLoads;
    std::vector<SesamSurfaceLoad> surfaceLoads;
};

struct SesamFile {
    std::array<int, 3> ident{};                   // SLEVEL SELTYP SELMOD
    std::vector<std::string> dateLines;           // DATE text, columns 9-72
    std::vector<std::array<double, 3>> nodes;     // internal node n at [n - 1]
    std::vector<SesamElement> elements;           // internal element e at [e - 1]
    std::map<int, double> thicknesses;            // GEONO -> TH
    std::map<int, std::array<double, 3>> eccentricities;  // ECCNO -> vector
    std::map<int, SesamMaterial> materials;       // MATNO -> material
    std::map<int, SesamSet> sets;                 // ISREF -> set
    std::map<int, std::array<int, 6>> fixations;  // BNBCD: node -> FIX codes
    std::map<int, SesamLoadCase> loadCases;       // LLC -> case
    std::vector<std::string> recordOrder;         // identifiers in file order
    std::vector<std::string> fieldTexts;          // every 16-character numeric field as written
};

SesamFile readSesamFem(const std::string& text);

}  // namespace shellforge::test
