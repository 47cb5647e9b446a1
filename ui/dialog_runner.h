#pragma once
// How the window runs its small modal dialogs: exec() for the user. Tests (and other
// non-interactive runs) get the real dialog, prefilled, and fill and accept it themselves, so
// what they check is what the user's dialog gives.
#include <QDialog>
#include <functional>

namespace shellforge {

// Returns QDialog::Accepted or QDialog::Rejected, as exec() does.
using DialogRunner = std::function<int(QDialog&)>;

}  // namespace shellforge
