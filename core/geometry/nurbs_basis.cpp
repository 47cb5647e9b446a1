#include "geometry/nurbs_basis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "geometry/format.h"

namespace shellforge::nurbs {

int findSpan(int degree, const std::vector<double>& knots, double x) {
    const int n = static_cast<int>(knots.size()) - degree - 2;
    const double lo = knots[static_cast<size_t>(degree)];
    const double hi = knots[static_cast<size_t>(n + 1)];
    if (x >= hi) {
        // The range is closed at the top: use the last span of positive length, skipping empty
        // spans that repeated end knots would create.
        int i = n;
        while (i > degree && !(knots[static_cast<size_t>(i)] < knots[static_cast<size_t>(i + 1)]))
            --i;
        return i;
    }
    if (!(x > lo)) x = lo;  // also catches NaN
    // First knot in [u_p, u_{n+1}] strictly greater than x; the span starts just before it.
    const auto first = knots.begin() + degree;
    const auto last = knots.begin() + n + 2;
    const auto it = std::upper_bound(first, last, x);
    return static_cast<int>(it - knots.begin()) - 1;
}

SpanBasis::SpanBasis(int degree, const std::vector<double>& knots) : m_degree(degree), m_knots(knots) {
    const int p = degree, perSpan = p * (p + 1) / 2;
    const int last = static_cast<int>(knots.size()) - p - 2;  // the last control index
    m_reciprocals.assign(static_cast<size_t>((last - p + 1) * perSpan), 0.0);
    for (int span = p; span <= last; ++span) {
        if (!(knots[static_cast<size_t>(span)] < knots[static_cast<size_t>(span + 1)])) continue;  // never found
        // Each difference spans [knots[span], knots[span + 1]], hence is positive.
        double* out = m_reciprocals.data() + static_cast<size_t>((span - p) * perSpan);
        for (int j = 1; j <= p; ++j)
            for (int r = 0; r < j; ++r)
                *out++ = 1.0 / (knots[static_cast<size_t>(span + r + 1)] - knots[static_cast<size_t>(span + 1 - j + r)]);
    }
}

void SpanBasis::evaluate(double x, int& span, double* N, double* dN) const {
    const int p = m_degree;
    span = findSpan(p, m_knots, x);
    const double a = m_knots[static_cast<size_t>(span)], b = m_knots[static_cast<size_t>(span + 1)];
    if (!(x >= a)) x = a;  // also catches NaN
    if (x > b) x = b;
    // left[j] = x - knots[span + 1 - j], right[j] = knots[span + j] - x; lower: degree p - 1.
    constexpr int kStack = 32;
    std::array<double, 3 * kStack> stack;  // uninitialised on purpose: written before read
    std::vector<double> heap;
    double* left = stack.data();
    if (p + 1 > kStack) {
        heap.resize(3 * static_cast<size_t>(p + 1));
        left = heap.data();
    }
    double* right = left + std::max(kStack, p + 1);
    double* lower = right + std::max(kStack, p + 1);
    const double* reciprocal = m_reciprocals.data() + static_cast<size_t>((span - p) * p * (p + 1) / 2);
    N[0] = 1.0;
    lower[0] = 1.0;
    for (int j = 1; j <= p; ++j) {
        left[j] = x - m_knots[static_cast<size_t>(span + 1 - j)];
        right[j] = m_knots[static_cast<size_t>(span + j)] - x;
        if (dN && j == p) std::copy(N, N + j, lower);
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            const double temp = N[r] * *reciprocal++;
            N[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        N[j] = saved;
    }
    if (!dN) return;
    // N'_{i,p} = p N_{i,p-1} / (u_{i+p} - u_i) - p N_{i+1,p-1} / (u_{i+p+1} - u_{i+1}): the
    // last level's denominators, whose reciprocals the triangle just used.
    reciprocal -= p;
    for (int k = 0; k <= p; ++k) {
        double d = 0.0;
        if (k >= 1) d += lower[k - 1] * reciprocal[k - 1];
        if (k <= p - 1) d -= lower[k] * reciprocal[k];
        dN[k] = p * d;
    }
}

void validateKnots(int degree, int controlCount, const std::vector<double>& knots,
                   const std::string& what) {
    auto fail = [&](const std::string& msg) { throw GeometryError(what + ": " + msg); };
    if (degree < 1) fail("degree must be at least 1, got " + std::to_string(degree));
    if (controlCount <= degree) {
        fail("degree " + std::to_string(degree) + " needs at least " + std::to_string(degree + 1) +
             " control points, got " + std::to_string(controlCount));
    }
    const size_t expected = static_cast<size_t>(controlCount) + static_cast<size_t>(degree) + 1;
    if (knots.size() != expected) {
        fail("expected " + std::to_string(expected) + " knots (control points " +
             std::to_string(controlCount) + " + degree " + std::to_string(degree) + " + 1), got " +
             std::to_string(knots.size()));
    }
    for (size_t i = 0; i < knots.size(); ++i) {
        if (!std::isfinite(knots[i])) fail("knot " + std::to_string(i) + " is not finite");
        if (i > 0 && knots[i] < knots[i - 1]) {
            fail("knots must be non-decreasing, but knot " + std::to_string(i) + " (" +
                 formatNumber(knots[i], 12) + ") is smaller than knot " + std::to_string(i - 1) + " (" +
                 formatNumber(knots[i - 1], 12) + ")");
        }
    }
    const double lo = knots[static_cast<size_t>(degree)];
    const double hi = knots[static_cast<size_t>(controlCount)];
    if (!(lo < hi)) {
        fail("the parameter range [knot " + std::to_string(degree) + ", knot " +
             std::to_string(controlCount) + "] = [" + formatNumber(lo, 12) + ", " + formatNumber(hi, 12) + "] is empty");
    }
    for (size_t i = 0; i < knots.size();) {
        size_t j = i;
        while (j < knots.size() && knots[j] == knots[i]) ++j;
        const int multiplicity = static_cast<int>(j - i);
        if (knots[i] > lo && knots[i] < hi && multiplicity > degree) {
            fail("interior knot " + formatNumber(knots[i], 12) + " has multiplicity " +
                 std::to_string(multiplicity) + ", more than the degree " + std::to_string(degree) +
                 " (the geometry would be discontinuous there)");
        }
        i = j;
    }
}

}  // namespace shellforge::nurbs
