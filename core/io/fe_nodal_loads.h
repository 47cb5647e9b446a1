#pragma once
// Element loads (pressures, gravity) turned into the nodal forces they are equivalent to, for
// decks whose solver must carry exactly the loads the report sums. CalculiX, for one, expands
// shells into solids along normals it averages at the nodes and applies *DLOAD and GRAV to
// those: on a faceted column the solid is cos(2.25 deg) thinner than the shell, and a
// platform's reactions then miss the report's loads by 3e-5. Nodal forces are applied as given.
#include "geometry/types.h"
#include "io/fe_model.h"

namespace shellforge {

// The element's vector area from its corners: area times the unit normal of the corner order
// (a quad's: half the cross product of its diagonals, exact for a bilinear quad). The one
// measure the report's totals and the nodal forces below both use.
Vec3 elementAreaVector(const FeModel& model, const FeElement& element);

// The share of a uniform load on element `shape` that each of its nodes takes (the consistent
// load vector of a straight-sided element; sums to 1): 1/3 per corner of Tri3, 1/4 of Quad4;
// 0 per corner and 1/3 per mid-side node of Tri6; -1/12 per corner and 1/3 per mid-side node of
// Quad8 (Zienkiewicz & Taylor, the serendipity element's consistent load).
const double* nodalShares(ElementShape shape);

// Every pressure and hydrostatic load of every case becomes nodal forces (pressure x area
// vector, shared among the element's nodes by nodalShares) and every gravity load the weight of
// each element with a density (rho x thickness x |area| x acceleration) shared the same way;
// forces already nodal stay. A load keeps its kind and total; its pressures are cleared and a
// gravity load's acceleration is zeroed (nothing is left for the solver to apply twice). The
// sum of a load's forces equals its total to rounding. O(elements x cases).
void lumpLoadsToNodes(FeModel& model);

}  // namespace shellforge
