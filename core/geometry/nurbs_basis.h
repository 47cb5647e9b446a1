#pragma once
// B-spline basis machinery shared by NURBS curves and surfaces (internal to core/geometry).
// Conventions follow Piegl & Tiller, "The NURBS Book": for degree p and n + 1 control points the
// knot vector u_0..u_{n+p+1} has n + p + 2 entries and the valid parameter range is
// [u_p, u_{n+1}]. The degree + 1 basis functions that are non-zero on span i are
// N_{i-p}, ..., N_i, returned in that order.
#include <string>
#include <vector>

#include "geometry/types.h"

namespace shellforge::nurbs {

// Span index i with knots[i] <= x < knots[i+1] and degree <= i <= n (n = last control index,
// n = knots.size() - degree - 2). x is clamped to [knots[degree], knots[n+1]]; at the upper
// end (and for NaN at the lower end) the last non-empty span is returned, so the result always
// satisfies knots[i] < knots[i+1]. Requires knots that passed validateKnots(). Binary
// search: O(log knots). Never throws.
int findSpan(int degree, const std::vector<double>& knots, double x);

// The degree + 1 basis functions N_{span-degree..span, degree} non-zero on a span and their
// first derivatives, by the Cox-de Boor triangle (NURBS Book A2.2, A2.3). The triangle's
// denominators are knot differences, the same at every x of a span, so their reciprocals are
// kept per span: evaluating divides nothing (surfaces are evaluated millions of times while
// meshing). Built once from knots that passed validateKnots(): O(spans degree^2) memory.
class SpanBasis {
public:
    SpanBasis() = default;
    SpanBasis(int degree, const std::vector<double>& knots);
    // span as findSpan(); N (and dN unless null) receive the degree + 1 values (derivatives
    // d/dx), x clamped to the span (the basis is polynomial only there). O(degree^2); allocates
    // (and may throw std::bad_alloc) only above degree 31.
    void evaluate(double x, int& span, double* N, double* dN) const;

private:
    int m_degree = 0;
    std::vector<double> m_knots;
    // Per span from `degree`, degree (degree + 1) / 2 reciprocals, level j = 1..degree, r < j:
    // 1 / (knots[span + r + 1] - knots[span + 1 - j + r]).
    std::vector<double> m_reciprocals;
};

// Throws GeometryError("<what>: ...") unless degree >= 1, controlCount > degree,
// knots.size() == controlCount + degree + 1, all knots finite and non-decreasing, the range
// [knots[degree], knots[controlCount]] non-empty and no knot strictly inside the range has a
// multiplicity above degree (that would make the geometry discontinuous).
void validateKnots(int degree, int controlCount, const std::vector<double>& knots,
                   const std::string& what);

}  // namespace shellforge::nurbs
