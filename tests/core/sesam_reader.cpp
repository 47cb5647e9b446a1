// The strict Sesam FEM reader of the tests (sesam_reader.h). Layout facts and the pages they
// come from (SIF = Sesam Input Interface File, File Description, 89-7012 rev. 9):
//   2-1   72-character records; identifier columns 1-8; four 16-character fields (4E16.8);
//         more than four items go on in following records with a blank identifier.
//   4-2   DATE TYPE SUBTYPE NRECS NBYTE, then NRECS text records, the first 8 bytes blank.
//   4-7   TDSETNAM NFIELD ISREF CODNAM CODTXT, then NLNAM name and NLTXT text records,
//         CODNAM = NLNAM*100 + NCNAM (NCNAM <= 64); TDLOAD and TDMATER alike.
//   6-56  GCOORD, 6-80 GNODE, 6-65 GELMNT1, 6-66 GELREF1: in internal-number order, 1..N.
//   6-84  GSETMEMB NFIELD ISREF INDEX ISTYPE ISORIG members..., NFIELD <= 1024, INDEX 1, 2, ...
#include "sesam_reader.h"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <regex>
#include <set>
#include <tuple>

namespace shellforge::test {
namespace {

constexpr std::size_t kLineLength = 72;
constexpr std::size_t kIdentifier = 8;
constexpr std::size_t kField = 16;

struct Line {
    int number = 0;
    std::string text;
};

struct Record {
    std::string name;
    int line = 0;
    std::vector<double> fields;
    std::vector<int> fieldLines;  // the line each field is on
    std::vector<std::string> texts;
};

[[noreturn]] void fail(int line, const std::string& what) {
    throw SesamError("line " + std::to_string(line) + ": " + what);
}

// Identifiers this reader knows; true for those followed by text records.
const std::map<std::string, bool>& knownRecords() {
    static const std::map<std::string, bool> known = {
        {"IDENT", false},  {"DATE", true},     {"TDMATER", true},  {"MISOSEL", false},
        {"GELTH", false},  {"GECCEN", false},  {"GNODE", false},   {"GCOORD", false},
        {"GELMNT1", false}, {"GELREF1", false}, {"TDSETNAM", true}, {"GSETMEMB", false},
        {"BNBCD", false},  {"TDLOAD", true},   {"BGRAV", false},   {"BEUSLO", false},
        {"BNLOAD", false}, {"IEND", false}};
    return known;
}

std::vector<Line> splitLines(const std::string& text) {
    if (text.empty() || text.back() != '\n') fail(0, "the file does not end with a line break");
    std::vector<Line> lines;
    std::size_t start = 0;
    for (int number = 1; start < text.size(); ++number) {
        const std::size_t end = text.find('\n', start);
        Line line{number, text.substr(start, end - start)};
        if (line.text.size() > kLineLength)
            fail(number, "has " + std::to_string(line.text.size()) + " characters, more than 72");
        if (line.text.empty()) fail(number, "is empty");
        for (char c : line.text)
            if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)
                fail(number, "has a character that is not printable ASCII");
        lines.push_back(std::move(line));
        start = end + 1;
    }
    return lines;
}

// One 16-character field: blanks, then a number in exponent form with a decimal point, ending
// in the field's last column.
double parseField(const std::string& field, int line, std::vector<std::string>& texts) {
    static const std::regex form(R"( +-?[0-9]\.[0-9]+E[+-][0-9]{2,3})");
    if (!std::regex_match(field, form))
        fail(line, "field \"" + field + "\" is not a blank-led exponent-form number of 16 characters");
    texts.push_back(field);
    return std::strtod(field.c_str(), nullptr);
}

// The numeric fields of a line from column 9: one to four whole fields.
std::size_t parseNumbers(const Line& line, Record& record, std::vector<std::string>& texts) {
    const std::size_t rest = line.text.size() - std::min(line.text.size(), kIdentifier);
    if (rest == 0 || rest % kField != 0)
        fail(line.number, "data columns 9-" + std::to_string(line.text.size()) + " are not whole 16-character fields");
    for (std::size_t at = kIdentifier; at < line.text.size(); at += kField) {
        record.fields.push_back(parseField(line.text.substr(at, kField), line.number, texts));
        record.fieldLines.push_back(line.number);
    }
    return rest / kField;
}

std::string identifierOf(const Line& line) {
    std::string head = line.text.substr(0, std::min(line.text.size(), kIdentifier));
    const std::size_t end = head.find(' ');
    const std::string name = head.substr(0, end);
    if (end != std::string::npos && head.find_first_not_of(' ', end) != std::string::npos)
        fail(line.number, "identifier field \"" + head + "\" has a blank inside");
    if (knownRecords().count(name) == 0) fail(line.number, "unknown record \"" + name + "\"");
    return name;
}

// How many text records follow a text record's numbers.
std::size_t textLineCount(const Record& r) {
    if (r.fields.size() != 4) fail(r.line, r.name + " has " + std::to_string(r.fields.size()) + " fields, not 4");
    if (r.name == "DATE") return std::size_t(r.fields[2]);
    return std::size_t(r.fields[2]) / 100 + std::size_t(r.fields[3]) / 100;
}

std::vector<Record> splitRecords(const std::vector<Line>& lines, SesamFile& file) {
    std::vector<Record> records;
    for (std::size_t i = 0; i < lines.size();) {
        const Line& head = lines[i];
        if (head.text[0] == ' ') fail(head.number, "a continuation line where a record should begin");
        Record r{identifierOf(head), head.number, {}, {}, {}};
        std::size_t onLine = parseNumbers(head, r, file.fieldTexts);
        ++i;
        if (knownRecords().at(r.name)) {
            for (std::size_t k = textLineCount(r); k > 0; --k, ++i) {
                if (i == lines.size()) fail(head.number, r.name + " announces more text lines than the file has");
                const std::string& t = lines[i].text;
                if (t.size() <= kIdentifier || t.compare(0, kIdentifier, std::string(kIdentifier, ' ')) != 0 ||
                    t[kIdentifier] == ' ')
                    fail(lines[i].number, "a text line must have 8 blanks, then text from column 9");
                r.texts.push_back(t.substr(kIdentifier));
            }
        } else {
            while (i < lines.size() && lines[i].text[0] == ' ') {
                if (lines[i].text.compare(0, kIdentifier, std::string(kIdentifier, ' ')) != 0)
                    fail(lines[i].number, "a continuation line must leave columns 1-8 blank");
                if (onLine != 4) fail(lines[i].number, "continues a line that had " + std::to_string(onLine) + " fields, not 4");
                onLine = parseNumbers(lines[i], r, file.fieldTexts);
                ++i;
            }
        }
        file.recordOrder.push_back(r.name);
        records.push_back(std::move(r));
    }
    return records;
}

int asInt(const Record& r, std::size_t k) {
    const double v = r.fields.at(k);
    if (v != std::floor(v) || std::abs(v) > double(std::numeric_limits<int>::max()))
        fail(r.fieldLines[k], r.name + " field " + std::to_string(k + 1) + " is not an integer");
    return int(v);
}

void expectFields(const Record& r, std::size_t n) {
    if (r.fields.size() != n)
        fail(r.line, r.name + " has " + std::to_string(r.fields.size()) + " fields, expected " + std::to_string(n));
}

void expectValue(const Record& r, std::size_t k, int value) {
    if (asInt(r, k) != value)
        fail(r.fieldLines[k], r.name + " field " + std::to_string(k + 1) + " is " + std::to_string(asInt(r, k)) +
                         ", expected " + std::to_string(value));
}

// A name record's name: NLNAM 1, NCNAM characters exactly, no description (CODTXT 0).
std::string nameOf(const Record& r) {
    expectValue(r, 0, 4);
    const int codnam = asInt(r, 2);
    if (codnam / 100 != 1 || codnam % 100 > 64) fail(r.line, r.name + " CODNAM " + std::to_string(codnam) + " is not 1xx, xx <= 64");
    expectValue(r, 3, 0);
    if (r.texts.at(0).size() != std::size_t(codnam % 100))
        fail(r.line, r.name + " name \"" + r.texts[0] + "\" is not " + std::to_string(codnam % 100) + " characters");
    return r.texts[0];
}

int nodeCountOfType(int type) {
    switch (type) {
        case 24: return 4;  // FQUS
        case 25: return 3;  // FTRS
        case 26: return 6;  // SCTS
        case 28: return 8;  // SCQS
        default: return 0;
    }
}

// A number to resolve once the whole file is read (the sequence of data types is arbitrary,
// SIF 2-2).
struct Reference {
    int line;
    std::string what;  // "node", "element", "material", "thickness", "eccentricity"
    int number;
};

class Interpreter {
public:
    explicit Interpreter(SesamFile& file) : file_(file) {}

    void run(const std::vector<Record>& records) {
        if (records.empty() || records.front().name != "IDENT") fail(1, "the file does not begin with IDENT");
        if (records.back().name != "IEND") fail(records.back().line, "the file does not end with IEND");
        const std::map<std::string, std::function<void(const Record&)>> handlers = {
            {"IDENT", [&](const Record& r) { ident(r); }},       {"DATE", [&](const Record& r) { date(r); }},
            {"TDMATER", [&](const Record& r) { tdmater(r); }},   {"MISOSEL", [&](const Record& r) { misosel(r); }},
            {"GELTH", [&](const Record& r) { gelth(r); }},       {"GECCEN", [&](const Record& r) { geccen(r); }},
            {"GNODE", [&](const Record& r) { gnode(r); }},       {"GCOORD", [&](const Record& r) { gcoord(r); }},
            {"GELMNT1", [&](const Record& r) { gelmnt1(r); }},   {"GELREF1", [&](const Record& r) { gelref1(r); }},
            {"TDSETNAM", [&](const Record& r) { tdsetnam(r); }}, {"GSETMEMB", [&](const Record& r) { gsetmemb(r); }},
            {"BNBCD", [&](const Record& r) { bnbcd(r); }},       {"TDLOAD", [&](const Record& r) { tdload(r); }},
            {"BGRAV", [&](const Record& r) { bgrav(r); }},       {"BEUSLO", [&](const Record& r) { beuslo(r); }},
            {"BNLOAD", [&](const Record& r) { bnload(r); }},     {"IEND", [&](const Record& r) { iend(r, records); }}};
        for (const Record& r : records) handlers.at(r.name)(r);
        resolve(records.back().line);
    }

private:
    void ident(const Record& r) {
        expectFields(r, 3);
        if (identSeen_) fail(r.line, "a second IDENT");
        identSeen_ = true;
        file_.ident = {asInt(r, 0), asInt(r, 1), asInt(r, 2)};
    }
    void date(const Record& r) {
        expectValue(r, 0, 1);
        expectValue(r, 1, 0);
        if (asInt(r, 3) < 1 || asInt(r, 3) > 72) fail(r.line, "DATE NBYTE is not in 1..72");
        for (const std::string& t : r.texts)
            if (t.size() + kIdentifier > std::size_t(asInt(r, 3))) fail(r.line, "DATE text longer than NBYTE");
        file_.dateLines = r.texts;
    }
    void iend(const Record& r, const std::vector<Record>& records) {
        expectFields(r, 1);
        expectValue(r, 0, 0);
        if (&r != &records.back()) fail(r.line, "IEND before the end of the file");
    }
    void tdmater(const Record& r) {
        const int matno = positive(r, 1, "MATNO");
        if (materialNames_.count(matno)) fail(r.line, "a second TDMATER for material " + std::to_string(matno));
        materialNames_[matno] = {r.line, nameOf(r)};
    }
    void misosel(const Record& r) {
        if (r.fields.size() != 6 && r.fields.size() != 8) fail(r.line, "MISOSEL has neither 6 nor 8 fields");
        const int matno = positive(r, 0, "MATNO");
        if (file_.materials.count(matno)) fail(r.line, "a second MISOSEL for material " + std::to_string(matno));
        SesamMaterial& m = file_.materials[matno];
        m.young = r.fields[1], m.poisson = r.fields[2], m.density = r.fields[3];
        m.damping = r.fields[4], m.alpha = r.fields[5];
        if (r.fields.size() == 8) m.yield = r.fields[7];
    }
    void gelth(const Record& r) {
        expectFields(r, 3);
        const int geono = positive(r, 0, "GEONO");
        if (file_.thicknesses.count(geono)) fail(r.line, "a second GELTH " + std::to_string(geono));
        if (!(r.fields[1] > 0.0)) fail(r.line, "GELTH thickness is not positive");
        file_.thicknesses[geono] = r.fields[1];
    }
    void geccen(const Record& r) {
        expectFields(r, 4);
        const int eccno = positive(r, 0, "ECCNO");
        if (file_.eccentricities.count(eccno)) fail(r.line, "a second GECCEN " + std::to_string(eccno));
        file_.eccentricities[eccno] = {r.fields[1], r.fields[2], r.fields[3]};
    }
    void gnode(const Record& r) {
        expectFields(r, 4);
        positive(r, 0, "NODEX");
        expectValue(r, 1, ++gnodes_);  // NODENO 1, 2, ... in order
        expectValue(r, 2, 6);
        expectValue(r, 3, 123456);
    }
    void gcoord(const Record& r) {
        expectFields(r, 4);
        expectValue(r, 0, int(file_.nodes.size()) + 1);
        file_.nodes.push_back({r.fields[1], r.fields[2], r.fields[3]});
    }
    void gelmnt1(const Record& r) {
        if (r.fields.size() < 4) fail(r.line, "GELMNT1 has fewer than 4 fields");
        positive(r, 0, "ELNOX");
        expectValue(r, 1, int(file_.elements.size()) + 1);
        SesamElement e;
        e.type = asInt(r, 2);
        const int n = nodeCountOfType(e.type);
        if (n == 0) fail(r.line, "element type " + std::to_string(e.type) + " is not a shell type 24, 25, 26 or 28");
        expectFields(r, 4 + std::size_t(n));
        expectValue(r, 3, 0);
        std::set<int> distinct;
        for (std::size_t k = 4; k < r.fields.size(); ++k) {
            e.nodes.push_back(asInt(r, k));
            refs_.push_back({r.fieldLines[k], "node", e.nodes.back()});
            if (!distinct.insert(e.nodes.back()).second) fail(r.line, "element repeats a node");
        }
        file_.elements.push_back(e);
    }
    void gelref1(const Record& r) {
        expectFields(r, 12);  // no per-node lists: every OPT field is >= 0
        const int elno = ++gelrefs_;
        expectValue(r, 0, elno);
        if (elno > int(file_.elements.size())) fail(r.line, "GELREF1 for element " + std::to_string(elno) + " before its GELMNT1");
        for (std::size_t k : {2u, 3u, 4u, 5u, 6u, 7u, 9u, 11u}) expectValue(r, k, 0);
        SesamElement& e = file_.elements[std::size_t(elno - 1)];
        e.material = asInt(r, 1), e.geometry = asInt(r, 8), e.eccentricity = asInt(r, 10);
        if (e.material) refs_.push_back({r.fieldLines[1], "material", e.material});
        if (e.geometry) refs_.push_back({r.fieldLines[8], "thickness", e.geometry});
        if (e.eccentricity) refs_.push_back({r.fieldLines[10], "eccentricity", e.eccentricity});
        if (e.material < 0 || e.geometry < 0 || e.eccentricity < 0) fail(r.line, "a negative reference");
    }
    void tdsetnam(const Record& r) {
        const int isref = positive(r, 1, "ISREF");
        if (file_.sets.count(isref)) fail(r.line, "a second TDSETNAM " + std::to_string(isref));
        file_.sets[isref].name = nameOf(r);
        setLines_[isref] = r.line;
    }
    void gsetmemb(const Record& r) {
        if (r.fields.size() < 5 || r.fields.size() > 1024) fail(r.line, "GSETMEMB has not 5..1024 fields");
        expectValue(r, 0, int(r.fields.size()));
        const int isref = asInt(r, 1);
        if (!file_.sets.count(isref)) fail(r.line, "GSETMEMB of set " + std::to_string(isref) + " before its TDSETNAM");
        SesamSet& s = file_.sets[isref];
        expectValue(r, 2, ++s.records);
        const int type = asInt(r, 3);
        if ((type != 1 && type != 2) || (s.records > 1 && type != s.type)) fail(r.line, "GSETMEMB ISTYPE is not 1 or 2, or changes");
        s.type = type, s.origin = asInt(r, 4);
        for (std::size_t k = 5; k < r.fields.size(); ++k) {
            s.members.push_back(asInt(r, k));
            refs_.push_back({r.fieldLines[k], type == 1 ? "node" : "element", s.members.back()});
        }
        if (std::set<int>(s.members.begin(), s.members.end()).size() != s.members.size())
            fail(r.line, "set " + s.name + " names a member twice");
    }
    void bnbcd(const Record& r) {
        expectFields(r, 8);
        const int node = positive(r, 0, "NODENO");
        expectValue(r, 1, 6);
        if (file_.fixations.count(node)) fail(r.line, "a second BNBCD for node " + std::to_string(node));
        std::array<int, 6> fix{};
        for (std::size_t k = 0; k < 6; ++k) {
            fix[k] = asInt(r, 2 + k);
            if (fix[k] != 0 && fix[k] != 1) fail(r.line, "BNBCD fix code is not 0 or 1");
        }
        file_.fixations[node] = fix;
        refs_.push_back({r.fieldLines[0], "node", node});
    }
    void tdload(const Record& r) {
        const int llc = positive(r, 1, "ILREF");
        if (file_.loadCases.count(llc)) fail(r.line, "a second TDLOAD " + std::to_string(llc));
        file_.loadCases[llc].name = nameOf(r);
    }
    SesamLoadCase& loadCase(const Record& r) {
        const int llc = asInt(r, 0);
        if (!file_.loadCases.count(llc)) fail(r.line, r.name + " in load case " + std::to_string(llc) + " before its TDLOAD");
        return file_.loadCases[llc];
    }
    void bgrav(const Record& r) {
        expectFields(r, 7);
        SesamLoadCase& lc = loadCase(r);
        for (std::size_t k : {1u, 2u, 3u}) expectValue(r, k, 0);
        if (lc.gravity) fail(r.line, "a second BGRAV in one load case");
        lc.gravity = std::array<double, 3>{r.fields[4], r.fields[5], r.fields[6]};
    }
    void bnload(const Record& r) {
        expectFields(r, 12);
        SesamLoadCase& lc = loadCase(r);
        for (std::size_t k : {1u, 2u, 3u}) expectValue(r, k, 0);
        SesamNodalLoad load{positive(r, 4, "NODENO"), {}};
        expectValue(r, 5, 6);
        for (std::size_t k = 0; k < 6; ++k) load.values[k] = r.fields[6 + k];
        lc.nodalLoads.push_back(load);
        refs_.push_back({r.fieldLines[4], "node", load.node});
    }
    void beuslo(const Record& r) {
        if (r.fields.size() < 9) fail(r.line, "BEUSLO has fewer than 9 fields");
        SesamLoadCase& lc = loadCase(r);
        expectValue(r, 1, 1);  // normal pressure
        expectValue(r, 2, 0);  // no phase
        expectValue(r, 3, 0);  // layer
        SesamSurfaceLoad load{positive(r, 4, "ELNO"), asInt(r, 7), {}};
        expectFields(r, 8 + std::size_t(asInt(r, 5)));
        expectValue(r, 6, 0);
        if (load.side < 1 || load.side > 3) fail(r.line, "BEUSLO SIDE is not 1, 2 or 3");
        load.values.assign(r.fields.begin() + 8, r.fields.end());
        lc.surfaceLoads.push_back(load);
        refs_.push_back({r.fieldLines[4], "element", load.element});
        surfaceLoadLines_.push_back({r.line, load.element, int(load.values.size())});
    }

    int positive(const Record& r, std::size_t k, const std::string& what) {
        const int v = asInt(r, k);
        if (v < 1) fail(r.fieldLines[k], r.name + " " + what + " " + std::to_string(v) + " is not positive");
        return v;
    }

    void resolve(int lastLine) {
        if (gnodes_ != int(file_.nodes.size())) fail(lastLine, "GNODE and GCOORD counts differ");
        if (gelrefs_ != int(file_.elements.size())) fail(lastLine, "GELMNT1 and GELREF1 counts differ");
        for (const Reference& ref : refs_) {
            const bool ok = ref.what == "node"        ? ref.number >= 1 && ref.number <= int(file_.nodes.size())
                            : ref.what == "element"   ? ref.number >= 1 && ref.number <= int(file_.elements.size())
                            : ref.what == "material"  ? file_.materials.count(ref.number) > 0
                            : ref.what == "thickness" ? file_.thicknesses.count(ref.number) > 0
                                                      : file_.eccentricities.count(ref.number) > 0;
            if (!ok) fail(ref.line, "refers to " + ref.what + " " + std::to_string(ref.number) + ", which the file does not define");
        }
        for (const auto& [line, element, ndof] : surfaceLoadLines_)
            if (ndof != nodeCountOfType(file_.elements[std::size_t(element - 1)].type))
                fail(line, "BEUSLO NDOF differs from the element's node count");
        for (const auto& [matno, named] : materialNames_) {
            if (!file_.materials.count(matno)) fail(named.first, "TDMATER names material " + std::to_string(matno) + ", which has no MISOSEL");
            file_.materials[matno].name = named.second;
        }
        resolveNumbering(lastLine);
    }
    // Set and load case numbers are 1..NSET and 1..NLOAD (SIF 4-7); every set has members records.
    void resolveNumbering(int lastLine) {
        int expected = 0;
        for (const auto& [isref, s] : file_.sets) {
            if (isref != ++expected) fail(setLines_[isref], "set numbers are not 1..NSET");
            if (s.records == 0) fail(setLines_[isref], "TDSETNAM without GSETMEMB");
        }
        expected = 0;
        for (const auto& entry : file_.loadCases)
            if (entry.first != ++expected) fail(lastLine, "load case numbers are not 1..NLOAD");
    }

    SesamFile& file_;
    bool identSeen_ = false;
    int gnodes_ = 0, gelrefs_ = 0;
    std::vector<Reference> refs_;
    std::vector<std::tuple<int, int, int>> surfaceLoadLines_;  // line, element, NDOF
    std::map<int, std::pair<int, std::string>> materialNames_;  // MATNO -> line, name
    std::map<int, int> setLines_;
};

}  // namespace

SesamFile readSesamFem(const std::string& text) {
    SesamFile file;
    const std::vector<Record> records = splitRecords(splitLines(text), file);
    Interpreter(file).run(records);
    return file;
}

}  // namespace shellforge::test
