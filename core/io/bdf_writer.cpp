// Nastran bulk data (BDF) from an FeModel: executive and case control for SOL 101 with one
// SUBCASE per load case, then the bulk data. Numbers go in large-field cards (16 characters:
// GRID*, MAT1*, PSHELL*, PLOAD4*, FORCE*, GRAV*, LOAD*); element and SPC1 cards hold integers
// (and ZOFFS) and are small-field (8 characters), which is also the only element format
// meshio's reader takes. Every real has a decimal point, as Nastran requires.
//
// Conventions (Nastran Quick Reference): PLOAD4 on a shell acts along the element normal
// (right-hand rule of G1, G2, G3), as FeElementPressure does; ZOFFS is the offset from the grid
// points to the element's mid-surface along the normal, so ZOFFS = -FeGroup::offset.
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "io/fe_writers.h"
#include "io/internal/deck_text.h"

namespace shellforge {
namespace {

// The most digits of v that fit in `width` characters, with the decimal point Nastran needs in
// every real and an upper-case E.
std::string real(double v, size_t width) {
    std::string text;
    for (int digits = 17; digits >= 1; --digits) {
        char buffer[40];
        auto result = digits == 17 ? std::to_chars(buffer, buffer + sizeof buffer, v)
                                   : std::to_chars(buffer, buffer + sizeof buffer, v,
                                                   std::chars_format::general, digits);
        text.assign(buffer, result.ptr);
        size_t e = text.find('e');
        if (e != std::string::npos) text[e] = 'E';
        if (text.find('.') == std::string::npos)
            text.insert(e == std::string::npos ? text.size() : e, 1, '.');
        // "0.25" -> ".25": Nastran reads it, and the field holds one more digit.
        const size_t zero = text[0] == '-' ? 1 : 0;
        if (text.compare(zero, 2, "0.") == 0 && text.size() > zero + 2) text.erase(zero, 1);
        if (text.size() <= width) break;
    }
    return text;
}

std::string integer(long long v) { return std::to_string(v); }

// Fixed-format cards: field 1 the name, then `perLine` fields of `width` characters, then a
// continuation marker in columns 73-80 that the next line repeats in its columns 1-8.
class Cards {
public:
    void comment(std::string_view text) {
        std::string line = "$ " + deck_text::singleLine(text);
        if (line.size() > 80) line.resize(80);  // some readers take no longer lines
        out_ += line + '\n';
    }
    void line(std::string_view text) {
        out_ += text;
        out_ += '\n';
    }
    void small(std::string_view name, std::vector<std::string> fields) {
        card(name, std::move(fields), 8, '+');
    }
    void large(std::string_view name, std::vector<std::string> fields) {
        card(std::string(name) + '*', std::move(fields), 16, '*');
    }
    std::string take() { return std::move(out_); }

private:
    void card(std::string_view name, std::vector<std::string> fields, size_t width, char mark) {
        while (!fields.empty() && fields.back().empty()) fields.pop_back();
        const size_t perLine = 64 / width;
        std::string head(name);
        for (size_t k = 0; k == 0 || k < fields.size(); k += perLine) {
            pad(head, 8);
            for (size_t j = k; j < k + perLine && j < fields.size(); ++j) {
                head += fields[j];
                if (j + 1 < fields.size()) pad(head, 8 + width * (j - k + 1));
            }
            if (k + perLine < fields.size()) {
                std::string marker = mark + toBase36(++continuations_);
                pad(head, 72);
                out_ += head + marker + '\n';
                head = marker;
            } else {
                out_ += head + '\n';
            }
        }
    }
    static void pad(std::string& s, size_t to) {
        if (s.size() < to) s.resize(to, ' ');
    }
    static std::string toBase36(unsigned long n) {
        std::string s;
        do {
            s.insert(s.begin(), "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ"[n % 36]);
            n /= 36;
        } while (n);
        return s;
    }

    std::string out_;
    unsigned long continuations_ = 0;
};

// Loads that write no card (no forces, no acceleration) get no load set: Nastran refuses a LOAD
// that refers to a set with no cards, and a LOAD with nothing to combine.
bool writesCards(const FeLoad& load) {
    return !load.pressures.empty() || !load.forces.empty() ||
           (load.kind == FeLoadKind::Gravity && load.acceleration.norm() > 0);
}

bool writesCards(const FeLoadCase& c) {
    for (const FeLoad& load : c.loads) {
        if (writesCards(load)) return true;
    }
    return false;
}

bool writesSpc(const FeSupport& s) {
    bool any = false;
    for (bool held : s.dofs) any = any || held;
    return any && !s.nodes.empty();
}

bool hasSection(const FeModel& model, const FeGroup& g) {
    return g.material && g.thickness &&
           model.materials[static_cast<size_t>(*g.material)].youngsModulus > 0;
}

void writeCaseControl(Cards& cards, const FeModel& model) {
    std::string title = deck_text::singleLine(model.title);
    if (title.size() > 64) title.resize(64);
    cards.line("SOL 101");
    cards.line("CEND");
    cards.line("TITLE = " + title);
    cards.line("ECHO = NONE");
    bool anySpc = false;
    for (const FeSupport& s : model.supports) anySpc = anySpc || writesSpc(s);
    if (anySpc) cards.line("SPC = 1");
    cards.line("DISPLACEMENT = ALL");
    cards.line("STRESS = ALL");
    cards.line("SPCFORCES = ALL");
    for (size_t c = 0; c < model.cases.size(); ++c) {
        std::string label = deck_text::singleLine(model.cases[c].name);
        if (label.size() > 56) label.resize(56);
        cards.line("SUBCASE " + integer(static_cast<long long>(c + 1)));
        cards.line("  LABEL = " + label);
        if (writesCards(model.cases[c]))
            cards.line("  LOAD = " + integer(static_cast<long long>(c + 1)));
    }
}

void writeProperties(Cards& cards, const FeModel& model) {
    for (size_t i = 0; i < model.materials.size(); ++i) {
        const FeMaterial& m = model.materials[i];
        cards.comment("material " + m.name);
        if (!(m.youngsModulus > 0)) {
            cards.comment("  properties to be defined by the analyst");
            continue;
        }
        const std::string yield = m.yieldStress ? real(*m.yieldStress, 16) : "";
        // G blank: Nastran derives it from E and NU; the yield stress goes in the stress limits.
        cards.large("MAT1", {integer(static_cast<long long>(i + 1)), real(m.youngsModulus, 16), "",
                             real(m.poissonRatio, 16), m.density ? real(*m.density, 16) : "", "",
                             "", "", yield, yield});
    }
    for (size_t g = 0; g < model.groups.size(); ++g) {
        const FeGroup& group = model.groups[g];
        cards.comment("group " + group.name);
        if (!hasSection(model, group)) {
            cards.comment("  no shell section (material or thickness missing)");
            continue;
        }
        const std::string mid = integer(*group.material + 1);
        cards.large("PSHELL", {integer(static_cast<long long>(g + 1)), mid,
                               real(*group.thickness, 16), mid, "", mid});
    }
}

void writeElements(Cards& cards, const FeModel& model, const std::vector<int>& order) {
    for (int index : order) {
        const FeElement& e = model.elements[static_cast<size_t>(index)];
        const double offset = model.groups[static_cast<size_t>(e.group)].offset;
        std::vector<std::string> f{integer(index + 1), integer(e.group + 1)};
        for (int n = 0; n < nodeCount(e.shape); ++n)
            f.push_back(integer(e.nodes[static_cast<size_t>(n)] + 1));
        const std::string zoffs = offset != 0.0 ? real(-offset, 8) : "";
        switch (e.shape) {
            case ElementShape::Tri3:
                f.insert(f.end(), {"", zoffs});  // THETA, ZOFFS
                cards.small("CTRIA3", f);
                break;
            case ElementShape::Quad4:
                f.insert(f.end(), {"", zoffs});
                cards.small("CQUAD4", f);
                break;
            case ElementShape::Tri6:
                f.insert(f.end(), {"", zoffs});  // continuation: THETA, ZOFFS, T1..T3
                cards.small("CTRIA6", f);
                break;
            case ElementShape::Quad8:
                f.insert(f.end(), {"", "", "", "", "", zoffs});  // after G8: T1..T4, THETA, ZOFFS
                cards.small("CQUAD8", f);
                break;
        }
    }
}

void writeSupports(Cards& cards, const FeModel& model) {
    for (const FeSupport& s : model.supports) {
        if (!writesSpc(s)) continue;
        std::string dofs;
        for (int k = 0; k < 6; ++k) {
            if (s.dofs[static_cast<size_t>(k)]) dofs += static_cast<char>('1' + k);
        }
        cards.comment("support " + s.name);
        std::vector<std::string> f{"1",
                                   dofs};  // every support in SPC set 1, chosen above the subcases
        for (int n : s.nodes) f.push_back(integer(n + 1));
        cards.small("SPC1", f);
    }
}

// Each load is its own load set; LOAD combines a case's sets with scale 1.
void writeLoads(Cards& cards, const FeModel& model) {
    long long nextSet = static_cast<long long>(model.cases.size()) + 1;
    for (size_t c = 0; c < model.cases.size(); ++c) {
        const FeLoadCase& lc = model.cases[c];
        if (!writesCards(lc)) continue;
        cards.comment("load case " + lc.name);
        std::vector<std::string> combination{integer(static_cast<long long>(c + 1)), "1."};
        for (const FeLoad& load : lc.loads) {
            if (!writesCards(load)) continue;
            const std::string sid = integer(nextSet++);
            combination.insert(combination.end(), {"1.", sid});
            for (const FeElementPressure& p : load.pressures)
                cards.large("PLOAD4", {sid, integer(p.element + 1), real(p.value, 16)});
            for (const FeNodalForce& f : load.forces)
                cards.large("FORCE", {sid, integer(f.node + 1), "", "1.", real(f.force.x(), 16),
                                      real(f.force.y(), 16), real(f.force.z(), 16)});
            const double a = load.acceleration.norm();
            if (load.kind == FeLoadKind::Gravity && a > 0) {
                cards.large("GRAV", {sid, "", real(a, 16), real(load.acceleration.x() / a, 16),
                                     real(load.acceleration.y() / a, 16),
                                     real(load.acceleration.z() / a, 16)});
            }
        }
        cards.large("LOAD", combination);
    }
}

}  // namespace

std::string bdfText(const FeModel& model) {
    std::vector<size_t> groupStart;
    const std::vector<int> order = deck_text::elementsByGroup(model, groupStart);
    Cards cards;
    cards.comment(model.title);
    cards.comment("written by ShellForge");
    if (model.hasAnalysis()) writeCaseControl(cards, model);
    cards.line("BEGIN BULK");
    writeProperties(cards, model);
    for (size_t v = 0; v < model.nodes.size(); ++v) {
        const Vec3& p = model.nodes[v];
        cards.large("GRID", {integer(static_cast<long long>(v + 1)), "", real(p.x(), 16),
                             real(p.y(), 16), real(p.z(), 16)});
    }
    writeElements(cards, model, order);
    writeSupports(cards, model);
    writeLoads(cards, model);
    cards.line("ENDDATA");
    return cards.take();
}

}  // namespace shellforge
