#pragma once
// How the GUI names supports and loads of the analysis section (model tree, Properties,
// undo steps): in the model file's words.
#include <QString>

#include "model/model.h"

namespace shellforge {

QString vectorText(const Vec3& v);
// "fixed", "pinned", "dofs 1 2 3", "symmetry".
QString supportKindText(const SupportSpec& support);
// "fixed, shell near (1, 0, 0)" or "symmetry, plane through (0, 0, 0) normal (1, 0, 0)".
QString supportText(const SupportSpec& support);
// "pressure", "hydrostatic", "gravity", "force".
QString loadKindText(const LoadSpec& load);
// "100000 on shell near (1, 0, 2)", "water at z = 3, rho 1025, g 9.81", ...
QString loadText(const LoadSpec& load);

}  // namespace shellforge
