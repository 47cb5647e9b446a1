#pragma once
// Small text helpers shared by the solver-deck writers (inp_writer.cpp, bdf_writer.cpp).
#include <string>
#include <string_view>
#include <vector>

#include "io/fe_model.h"

namespace shellforge::deck_text {

// One line of text: a name must not break the line structure of any format.
inline std::string singleLine(std::string_view s) {
    std::string out(s);
    for (char& c : out) {
        if (c == '\n' || c == '\r' || c == '\t' || c == '\0') c = ' ';
    }
    return out;
}

// Element indices ordered by group, stable (index order inside a group): the writers list
// elements group by group whatever order the model keeps them in (feModelFromMesh keeps
// triangle order, so element numbers stay triangle index + 1).
inline std::vector<int> elementsByGroup(const FeModel& model, std::vector<size_t>& groupStart) {
    groupStart.assign(model.groups.size() + 1, 0);
    for (const FeElement& e : model.elements) ++groupStart[static_cast<size_t>(e.group) + 1];
    for (size_t i = 1; i < groupStart.size(); ++i) groupStart[i] += groupStart[i - 1];
    std::vector<int> order(model.elements.size());
    std::vector<size_t> next(groupStart.begin(), groupStart.end() - 1);
    for (size_t e = 0; e < model.elements.size(); ++e)
        order[next[static_cast<size_t>(model.elements[e].group)]++] = static_cast<int>(e);
    return order;
}

}  // namespace shellforge::deck_text
