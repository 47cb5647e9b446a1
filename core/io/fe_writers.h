#pragma once
// Solver decks from an FeModel (io/fe_model.h): Abaqus/CalculiX INP, Nastran BDF and the Sesam
// Input Interface File (.FEM). With supports or load cases (FeModel::hasAnalysis) the INP is a
// complete deck (materials, sections, boundary conditions, one *STEP per load case); without,
// the mesh with its element sets, as before.
#include <optional>
#include <string>

#include "io/fe_model.h"
#include "io/mesh_io.h"

namespace shellforge {

enum class DeckFormat { Inp, Bdf, Fem };

// Format from the extension (.inp .bdf .fem, case-insensitive); nullopt for any other.
std::optional<DeckFormat> deckFormatFromPath(const std::string& path);

// Checks `model` (finite coordinates, node indices in range, element groups in range, group
// materials in range, positive thicknesses, support and load references in range; with an
// analysis also a material with E > 0 and a thickness for every group with elements, and a
// density somewhere for gravity) and throws MeshIoError ("cannot write PATH: what") on the
// first defect, naming the group, material, support or load case.
void validateFeModel(const std::string& path, const FeModel& model);

// The file texts. Preconditions: validateFeModel passed. Every number fits its format's field
// (20 characters in INP, 16 in BDF large field, 16 in Sesam FEM), rounded to the most
// significant digits that fit.
std::string inpDeckText(const FeModel& model);
std::string bdfText(const FeModel& model);
std::string sesamFemText(const FeModel& model);

// Validates, formats by the extension of `path` and writes atomically (writeFileAtomically).
// Throws MeshIoError naming `path` (unknown extension, a defect, the system's reason).
void writeFeModel(const std::string& path, const FeModel& model);

// The mesh-only FE model of an indexed mesh: its nodes, one Tri3 element per triangle in
// triangle order, its groups (material names become FeMaterials without properties: E = 0).
FeModel feModelFromMesh(const IndexedMesh& mesh, const std::string& title);

}  // namespace shellforge
