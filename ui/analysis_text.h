#pragma once
// How the GUI names supports and loads of the analysis section (model tree, Properties,
// undo steps): in the model file's words.
#include <QString>
#include <array>
#include <optional>

#include "model/model.h"

namespace shellforge {

QString vectorText(const Vec3& v);
// "fixed", "pinned", "dofs 1 2 3", "symmetry".
QString supportKindText(const SupportSpec& support);
// "fixed, shell near (1, 0, 0)" or "symmetry, plane through (0, 0, 0) normal (1, 0, 0)"
// ("pinned, plane through ..." for a support held on a plane).
QString supportText(const SupportSpec& support);
// "1 2 3" for dofs 1-3 held; dofsFromText reads it back (spaces or commas between numbers).
// A word that is not a degree of freedom 1-6 gives nothing, and that word in *bad. None
// listed gives all false: the reader's message says what is wanted.
QString dofsText(const std::array<bool, 6>& dofs);
std::optional<std::array<bool, 6>> dofsFromText(const QString& text, QString* bad = nullptr);
// "pressure", "hydrostatic", "gravity", "force".
QString loadKindText(const LoadSpec& load);
// "100000 on shell near (1, 0, 2)", "water at z = 3, rho 1025, g 9.81", ...
QString loadText(const LoadSpec& load);

}  // namespace shellforge
