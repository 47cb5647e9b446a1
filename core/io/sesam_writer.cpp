// Sesam Input Interface File (.FEM) from an FeModel.
//
// Source of every layout below: "Sesam Input Interface File, File Description", DNV Sesam
// report 89-7012 rev. 9 (1 Nov 1996), cited as SIF with its page numbers; TDLOAD and the
// YIELD field of MISOSEL are later than that revision and follow DNV's own reader/writer
// library ExtFEMIO (include/fem/cards_loads.h, cards_mat.h).
//
// Record layout (SIF 2-1): fixed records of 72 characters, an 8-character identifier
// (columns 1-8, left-justified) and four 16-character data fields (4E16.8). A data record
// with more than four items goes on in the following lines, whose identifier field is blank.
// Text lines (DATE, TD* names) are read in A-format, 72 characters, the first 8 blank.
// Every number, integers included, is written in exponent form with a decimal point and the
// most digits that fit in 15 characters, behind one blank: an E16.8 input field without a
// decimal point has its last 8 digits read as the fraction, and the blank keeps readers that
// split on blanks (FEDEM's, adapy's) reading the same numbers as the column-exact FORTRAN read.
// That is 10 significant digits (9 with a minus sign or a three-digit exponent, 8 with both),
// so integers up to 10 digits are exact.
//
// Numbering (SIF 6-65, 6-80, 6-56): internal node and element numbers run 1..N in FeModel
// order, and the records of GNODE, GCOORD, GELMNT1 and GELREF1 follow that order. External
// numbers are the same. Materials are 1..M in FeModel order, thicknesses and eccentricities
// 1..K in order of first use, sets 1..S (groups, then supports), load cases 1..C.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/fe_writers.h"
#include "io/internal/number_field.h"

namespace shellforge {
namespace {

constexpr std::size_t kFieldWidth = 16;
constexpr std::size_t kNumberWidth = kFieldWidth - 1;  // the blank ahead of every number
constexpr std::size_t kFieldsPerLine = 4;
constexpr std::size_t kNameLength = 64;                // NCNAM <= 64 (SIF 4-7)
constexpr std::size_t kMaxSetFields = 1024;            // GSETMEMB NFIELD <= 1024 (SIF 6-84)
constexpr std::size_t kSetHeaderFields = 5;            // NFIELD ISREF INDEX ISTYPE ISORIG

// The file text, line by line: numeric data records wrapped four fields a line, text lines
// behind an 8-blank identifier field.
class SifText {
public:
    explicit SifText(std::size_t reserveBytes) { text_.reserve(reserveBytes); }

    void record(std::string_view name, std::span<const double> fields) {
        text_.append(name);
        text_.append(8 - name.size(), ' ');
        for (std::size_t i = 0; i < fields.size(); ++i) {
            if (i > 0 && i % kFieldsPerLine == 0) text_.append("\n        ");
            number(fields[i]);
        }
        text_.push_back('\n');
    }
    void record(std::string_view name, std::initializer_list<double> fields) {
        record(name, std::span<const double>(fields.begin(), fields.size()));
    }
    void textLine(std::string_view text) {
        text_.append(8, ' ');
        text_.append(text);
        text_.push_back('\n');
    }
    std::string take() { return std::move(text_); }

private:
    void number(double v) {
        char buffer[32];
        const std::size_t n = number_field::formatExponentWithin(v, kNumberWidth, buffer);
        text_.append(kFieldWidth - n, ' ');
        text_.append(buffer, n);
    }

    std::string text_;
};

// A name as a text record holds it: printable ASCII (SIF 2-1: an ASCII file), no leading
// blank (a line with a blank in column 9 reads as numbers to some readers), at most 64
// characters; `fallback` if nothing is left.
std::string textName(std::string_view name, const std::string& fallback) {
    std::string out;
    for (char c : name) {
        const auto u = static_cast<unsigned char>(c);
        if (out.empty() && u == ' ') continue;
        out.push_back(u < 0x20 || u >= 0x7f ? '_' : c);
        if (out.size() == kNameLength) break;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out.empty() ? fallback : out;
}

// TDSETNAM, TDLOAD, TDMATER (SIF 4-5, 4-7): NFIELD=4, the number, CODNAM = NLNAM*100 + NCNAM
// (one name record of NCNAM characters), CODTXT = 0 (no description), then the name line.
void nameRecord(SifText& out, std::string_view record, int number, const std::string& name) {
    out.record(record, {4.0, double(number), 100.0 + double(name.size()), 0.0});
    out.textLine(name);
}

// IDENT SLEVEL SELTYP SELMOD (SIF 4-3): a first-level superelement (its elements are level 0),
// superelement 1, a 3-dimensional model. DATE TYPE SUBTYPE NRECS NBYTE (SIF 4-2): text about
// this superelement, NRECS lines of up to 72 significant bytes, the first 8 blank.
void writeHeader(SifText& out, const FeModel& model) {
    out.record("IDENT", {1.0, 1.0, 3.0});
    const auto today = std::chrono::year_month_day(
        std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now()));
    char date[32];
    std::snprintf(date, sizeof date, "DATE:     %04d-%02u-%02u", int(today.year()),
                  unsigned(today.month()), unsigned(today.day()));
    const std::array<std::string, 3> lines = {
        std::string(date), "PROGRAM:  ShellForge",
        "TITLE:    " + textName(model.title, "shellforge").substr(0, kNameLength - 10)};
    out.record("DATE", {1.0, 0.0, double(lines.size()), 72.0});
    for (const std::string& line : lines) out.textLine(line);
}

// TDMATER MATNO name; MISOSEL MATNO YOUNG POISS RHO / DAMP ALPHA DUMMY YIELD (SIF 6-115,
// ExtFEMIO for DUMMY and YIELD, which the 1996 revision has not: written only with a yield).
void writeMaterials(SifText& out, const FeModel& model) {
    for (std::size_t m = 0; m < model.materials.size(); ++m) {
        const FeMaterial& mat = model.materials[m];
        const int matno = int(m) + 1;
        nameRecord(out, "TDMATER", matno, textName(mat.name, "MAT" + std::to_string(matno)));
        std::vector<double> fields = {double(matno), mat.youngsModulus, mat.poissonRatio,
                                      mat.density.value_or(0.0), 0.0, 0.0};
        if (mat.yieldStress) fields.insert(fields.end(), {0.0, *mat.yieldStress});
        out.record("MISOSEL", fields);
    }
}

// Sesam's local node order (SIF chapter 5) as indices into FeElement::nodes (corners, then
// mid-sides of edges 01, 12, 20 / 01, 12, 23, 30). FTRS (fig. 5-23) and FQUS (fig. 5-21): the
// corners counter-clockwise. SCTS (fig. 5-25, and its line loads "1, 4 and 2", "2, 5 and 3",
// "1, 6 and 3"): corners 1-3 then mid-sides 4-6, the same order. SCQS (fig. 5-27, line loads
// "1, 2 and 3", "3, 4 and 5", "5, 6 and 7", "1, 8 and 7"): around the perimeter, corner,
// mid-side, corner, ... All four: local z by the right-hand rule of that order (SIF 5-48,
// 5-54), so the converted order keeps the FeModel normal.
std::span<const int> sesamNodeOrder(ElementShape shape) {
    static constexpr int kLinear[] = {0, 1, 2, 3, 4, 5};
    static constexpr int kQuad8[] = {0, 4, 1, 5, 2, 6, 3, 7};
    if (shape == ElementShape::Quad8) return kQuad8;
    return std::span<const int>(kLinear, std::size_t(nodeCount(shape)));
}

// ELTYP (SIF 5-41..5-53): 24 FQUS, 25 FTRS, 26 SCTS, 28 SCQS.
int sesamElementType(ElementShape shape) {
    switch (shape) {
        case ElementShape::Tri3: return 25;
        case ElementShape::Quad4: return 24;
        case ElementShape::Tri6: return 26;
        case ElementShape::Quad8: return 28;
    }
    return 0;
}

// The numbers GELREF1 refers to, decided before anything is written.
struct ElementData {
    std::vector<int> geono;                    // per group, 0 without a thickness
    std::vector<double> thicknesses;           // GEONO - 1 -> TH
    std::vector<int> eccno;                    // per element, 0 without an offset
    std::vector<std::array<double, 3>> eccentricities;  // ECCNO - 1 -> vector
};

Vec3 unitNormal(const FeModel& model, const FeElement& e) {
    const auto p = [&](int k) -> const Vec3& { return model.nodes[std::size_t(e.nodes[std::size_t(k)])]; };
    const Vec3 n = cornerCount(e.shape) == 3 ? Vec3((p(1) - p(0)).cross(p(2) - p(0)))
                                             : Vec3((p(2) - p(0)).cross(p(3) - p(1)));
    const double length = n.norm();
    return length > 0.0 ? Vec3(n / length) : Vec3::Zero();
}

// GECCEN's vector "points from the global node towards the local element node" (SIF 6-61):
// the nodes lie on the reference surface, the element's own nodes on its mid-surface, which is
// `offset` behind the reference surface along the normal, so the vector is -offset * normal
// (one per element: the normal of its corners). Equal vectors share one record.
ElementData elementData(const FeModel& model) {
    ElementData data;
    std::map<double, int> thicknessNumber;
    for (const FeGroup& group : model.groups) {
        int geono = 0;
        if (group.thickness) {
            auto [it, added] = thicknessNumber.emplace(*group.thickness, int(data.thicknesses.size()) + 1);
            if (added) data.thicknesses.push_back(*group.thickness);
            geono = it->second;
        }
        data.geono.push_back(geono);
    }
    std::map<std::array<double, 3>, int> eccentricityNumber;
    data.eccno.assign(model.elements.size(), 0);
    for (std::size_t i = 0; i < model.elements.size(); ++i) {
        const FeElement& e = model.elements[i];
        const double offset = model.groups[std::size_t(e.group)].offset;
        if (offset == 0.0) continue;
        const Vec3 n = unitNormal(model, e);
        if (n.isZero()) continue;
        const Vec3 v = -offset * n;
        const std::array<double, 3> key = {v.x(), v.y(), v.z()};
        auto [it, added] = eccentricityNumber.emplace(key, int(data.eccentricities.size()) + 1);
        if (added) data.eccentricities.push_back(key);
        data.eccno[i] = it->second;
    }
    return data;
}

// GELTH GEONO TH NINT (SIF 6-70), NINT 5 as GeniE writes it (thin shells take their own);
// GECCEN ECCNO EX EY EZ (SIF 6-61).
void writeProperties(SifText& out, const ElementData& data) {
    for (std::size_t k = 0; k < data.thicknesses.size(); ++k)
        out.record("GELTH", {double(k + 1), data.thicknesses[k], 5.0});
    for (std::size_t k = 0; k < data.eccentricities.size(); ++k) {
        const auto& v = data.eccentricities[k];
        out.record("GECCEN", {double(k + 1), v[0], v[1], v[2]});
    }
}

// GNODE NODEX NODENO NDOF ODOF (SIF 6-80): shell nodes, NDOF 6, ODOF 123456 (SIF 5-91);
// GCOORD NODENO X Y Z (SIF 6-56).
void writeNodes(SifText& out, const FeModel& model) {
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
        const double n = double(i + 1);
        const Vec3& p = model.nodes[i];
        out.record("GNODE", {n, n, 6.0, 123456.0});
        out.record("GCOORD", {n, p.x(), p.y(), p.z()});
    }
}

// GELMNT1 ELNOX ELNO ELTYP ELTYAD NODIN(1..N) (SIF 6-65), ELTYAD 0 (no membrane or beam
// option applies to shells). GELREF1 ELNO MATNO ADDNO INTNO / MINTNO STRANO STRENO STREPONO /
// GEONO FIXNO ECCNO TRANSNO (SIF 6-66): one thickness and eccentricity for all nodes of the
// element (> 0, or 0 for none), no fixation, transformation 0: a shell's local axes come from
// its node order.
void writeElements(SifText& out, const FeModel& model, const ElementData& data) {
    std::vector<double> fields;
    for (std::size_t i = 0; i < model.elements.size(); ++i) {
        const FeElement& e = model.elements[i];
        const double elno = double(i + 1);
        fields = {elno, elno, double(sesamElementType(e.shape)), 0.0};
        for (int k : sesamNodeOrder(e.shape)) fields.push_back(double(e.nodes[std::size_t(k)] + 1));
        out.record("GELMNT1", fields);
    }
    for (std::size_t i = 0; i < model.elements.size(); ++i) {
        const FeGroup& group = model.groups[std::size_t(model.elements[i].group)];
        const double matno = group.material ? double(*group.material + 1) : 0.0;
        const double geono = double(data.geono[std::size_t(model.elements[i].group)]);
        out.record("GELREF1", {double(i + 1), matno, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, geono, 0.0,
                               double(data.eccno[i]), 0.0});
    }
}

// TDSETNAM + GSETMEMB NFIELD ISREF INDEX ISTYPE / ISORIG IRMEMB(1..) (SIF 4-7, 6-84): NFIELD
// counts every field of the record, at most 1024, so a larger set goes on in records INDEX 2,
// 3, ...; ISTYPE 1 nodes, 2 elements; ISORIG 3 a surface, 0 undefined. Members are internal
// numbers.
void writeSet(SifText& out, int isref, const std::string& name, int istype, int isorig,
              const std::vector<int>& members) {
    nameRecord(out, "TDSETNAM", isref, name);
    constexpr std::size_t kPerRecord = kMaxSetFields - kSetHeaderFields;
    std::vector<double> fields;
    std::size_t start = 0;
    int index = 1;
    do {
        const std::size_t count = std::min(kPerRecord, members.size() - start);
        fields = {double(count + kSetHeaderFields), double(isref), double(index), double(istype),
                  double(isorig)};
        for (std::size_t k = start; k < start + count; ++k) fields.push_back(double(members[k]));
        out.record("GSETMEMB", fields);
        start += count;
        ++index;
    } while (start < members.size());
}

void writeSets(SifText& out, const FeModel& model) {
    int isref = 0;
    std::vector<std::vector<int>> groupElements(model.groups.size());
    for (std::size_t i = 0; i < model.elements.size(); ++i)
        groupElements[std::size_t(model.elements[i].group)].push_back(int(i) + 1);
    for (std::size_t g = 0; g < model.groups.size(); ++g) {
        ++isref;
        writeSet(out, isref, textName(model.groups[g].name, "SET" + std::to_string(isref)), 2, 3,
                 groupElements[g]);
    }
    for (const FeSupport& support : model.supports) {
        ++isref;
        std::vector<int> nodes;
        for (int n : support.nodes) nodes.push_back(n + 1);
        writeSet(out, isref, textName(support.name, "SET" + std::to_string(isref)), 1, 0, nodes);
    }
}

// BNBCD NODENO NDOF FIX1..FIX6 (SIF 6-30): 1 fixed at zero, 0 free; a node in several supports
// is held in every dof any of them holds. Nodes in increasing order, none held in nothing.
void writeBoundaryConditions(SifText& out, const FeModel& model) {
    std::vector<std::array<bool, 6>> held(model.nodes.size(), std::array<bool, 6>{});
    for (const FeSupport& support : model.supports)
        for (int n : support.nodes)
            for (std::size_t k = 0; k < 6; ++k) held[std::size_t(n)][k] |= support.dofs[k];
    for (std::size_t i = 0; i < held.size(); ++i) {
        const auto& h = held[i];
        if (std::none_of(h.begin(), h.end(), [](bool b) { return b; })) continue;
        out.record("BNBCD", {double(i + 1), 6.0, double(h[0]), double(h[1]), double(h[2]),
                             double(h[3]), double(h[4]), double(h[5])});
    }
}

// BEUSLO LLC LOTYP COMPLX LAYER / ELNO NDOF INTNO SIDE / RLOAD(1..NDOF) (SIF 6-21): LOTYP 1
// normal pressure, conservative; no phase; LAYER 0; NDOF the element's node count, one
// intensity per node; INTNO 0 (the program's own integration); SIDE 2 the mid-plane (where
// FQUS and FTRS always take it, SIF 5-43, 5-46). Sign: "for shell elements, a positive value
// means normal pressure in the local z-direction" (SIF 6-22), local z being the right-hand
// normal of the node order (SIF 5-48) -- FeElementPressure's own convention, since the node
// order keeps the normal: RLOAD = value, unchanged.
void writePressure(SifText& out, const FeModel& model, int llc, const FeElementPressure& p) {
    const int n = nodeCount(model.elements[std::size_t(p.element)].shape);
    std::vector<double> fields = {double(llc), 1.0, 0.0, 0.0, double(p.element + 1), double(n), 0.0, 2.0};
    fields.insert(fields.end(), std::size_t(n), p.value);
    out.record("BEUSLO", fields);
}

// TDLOAD NFIELD ILREF CODNAM CODTXT + name (ExtFEMIO cards_loads.h, laid out as TDSETNAM).
// BGRAV LLC OPT 0 0 / GX GY GZ (SIF 6-26): one constant of gravity per load case, so the
// case's gravity loads are summed (exact: the load is linear in it); OPT 0 (beams only).
// BNLOAD LLC LOTYP COMPLX 0 / NODENO NDOF RLOAD(1..6) (SIF 6-35): LOTYP 0 (undecided,
// "usually not of interest to linear programs"), no phase, forces in global x y z, no moments.
void writeLoadCase(SifText& out, const FeModel& model, int llc, const FeLoadCase& lc) {
    nameRecord(out, "TDLOAD", llc, textName(lc.name, "LOAD" + std::to_string(llc)));
    Vec3 gravity = Vec3::Zero();
    bool hasGravity = false;
    for (const FeLoad& load : lc.loads) {
        if (load.kind != FeLoadKind::Gravity) continue;
        gravity += load.acceleration;
        hasGravity = true;
    }
    if (hasGravity)
        out.record("BGRAV", {double(llc), 0.0, 0.0, 0.0, gravity.x(), gravity.y(), gravity.z()});
    for (const FeLoad& load : lc.loads) {
        for (const FeElementPressure& p : load.pressures) writePressure(out, model, llc, p);
        for (const FeNodalForce& f : load.forces)
            out.record("BNLOAD", {double(llc), 0.0, 0.0, 0.0, double(f.node + 1), 6.0, f.force.x(),
                                  f.force.y(), f.force.z(), 0.0, 0.0, 0.0});
    }
}

}  // namespace

std::string sesamFemText(const FeModel& model) {
    // About two 72-character lines per node and three per element.
    SifText out(160 * model.nodes.size() + 250 * model.elements.size() + 4096);
    writeHeader(out, model);
    writeMaterials(out, model);
    const ElementData data = elementData(model);
    writeProperties(out, data);
    writeNodes(out, model);
    writeElements(out, model, data);
    writeSets(out, model);
    writeBoundaryConditions(out, model);
    for (std::size_t c = 0; c < model.cases.size(); ++c)
        writeLoadCase(out, model, int(c) + 1, model.cases[c]);
    out.record("IEND", {0.0});  // CONT 0: the end of the superelement and of the file (SIF 4-4)
    return out.take();
}

}  // namespace shellforge
