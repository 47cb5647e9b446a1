// Rational B-spline curves of any degree.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "geometry/curve.h"
#include "geometry/format.h"
#include "geometry/internal/clamp.h"
#include "geometry/nurbs_basis.h"

namespace shellforge {

namespace {

using internal::clamp01;

// C(x) = sum N_i w_i P_i / sum N_i w_i with x = lo + t (hi - lo). Control points are stored
// homogeneous (w P, w) so value and derivative are one pass over the degree + 1 active terms.
class NurbsCurve final : public Curve {
public:
    NurbsCurve(int degree, const std::vector<Vec3>& control, const std::vector<double>& weights,
               std::vector<double> knots)
        : p_(degree), knots_(std::move(knots)), basis_(p_, knots_) {
        const int n = static_cast<int>(control.size());
        weighted_.resize(control.size());
        weights_ = weights;
        for (size_t i = 0; i < control.size(); ++i) weighted_[i] = weights[i] * control[i];
        lo_ = knots_[static_cast<size_t>(p_)];
        hi_ = knots_[static_cast<size_t>(n)];
        // Knots of multiplicity >= degree inside the range are where the curve is only C0.
        for (size_t i = static_cast<size_t>(p_) + 1; i < static_cast<size_t>(n);) {
            size_t j = i;
            while (j < static_cast<size_t>(n) && knots_[j] == knots_[i]) ++j;
            const double k = knots_[i];
            const int multiplicity = static_cast<int>(std::count(knots_.begin(), knots_.end(), k));
            if (k > lo_ && k < hi_ && multiplicity >= p_) {
                breaks_.push_back((k - lo_) / (hi_ - lo_));
            }
            i = j;
        }
        // Interior knots split the quadrature (|C'| is only piecewise smooth across them).
        for (size_t i = static_cast<size_t>(p_) + 1; i < static_cast<size_t>(n); ++i) {
            const double t = (knots_[i] - lo_) / (hi_ - lo_);
            if (t > 0.0 && t < 1.0 && (spans_.empty() || spans_.back() < t)) spans_.push_back(t);
        }
    }

    Vec3 point(double t) const override {
        Vec3 a;
        double w;
        evaluate(t, a, w, nullptr, nullptr);
        return a / w;
    }

    Vec3 derivative(double t) const override {
        Vec3 a, da;
        double w, dw;
        evaluate(t, a, w, &da, &dw);
        // Quotient rule: (A / W)' = (A' - C W') / W, times dx/dt of the parameter map.
        const Vec3 c = a / w;
        return (da - c * dw) / w * (hi_ - lo_);
    }

    double length(double t0, double t1) const override {
        t0 = clamp01(t0);
        t1 = clamp01(t1);
        if (t1 < t0) return -length(t1, t0);
        double sum = 0.0, a = t0;
        for (double k : spans_) {
            if (k <= a) continue;
            if (k >= t1) break;
            sum += Curve::length(a, k);
            a = k;
        }
        return sum + Curve::length(a, t1);
    }

    std::vector<double> breakPoints() const override { return breaks_; }

private:
    void evaluate(double t, Vec3& a, double& w, Vec3* da, double* dw) const {
        const double x = lo_ + clamp01(t) * (hi_ - lo_);
        int span = 0;
        // Degree-sized scratch on the stack for common degrees.
        double stackN[16], stackD[16];
        std::vector<double> heapN, heapD;
        double* N = stackN;
        double* dN = stackD;
        if (p_ + 1 > 16) {
            heapN.resize(static_cast<size_t>(p_) + 1);
            heapD.resize(static_cast<size_t>(p_) + 1);
            N = heapN.data();
            dN = heapD.data();
        }
        basis_.evaluate(x, span, N, da ? dN : nullptr);
        a.setZero();
        w = 0.0;
        if (da) {
            da->setZero();
            *dw = 0.0;
        }
        for (int k = 0; k <= p_; ++k) {
            const size_t i = static_cast<size_t>(span - p_ + k);
            a += N[k] * weighted_[i];
            w += N[k] * weights_[i];
            if (da) {
                *da += dN[k] * weighted_[i];
                *dw += dN[k] * weights_[i];
            }
        }
    }

    int p_;
    std::vector<double> knots_;
    nurbs::SpanBasis basis_;
    std::vector<Vec3> weighted_;
    std::vector<double> weights_;
    double lo_ = 0.0, hi_ = 1.0;
    std::vector<double> breaks_;
    std::vector<double> spans_;
};

}  // namespace

std::unique_ptr<Curve> makeNurbsCurve(int degree, const std::vector<Vec3>& control,
                                      const std::vector<double>& weights,
                                      const std::vector<double>& knots, double tolerance) {
    if (!std::isfinite(tolerance) || tolerance < 0.0) {
        throw GeometryError("tolerance must be a finite non-negative length, got " +
                            formatNumber(tolerance));
    }
    if (weights.size() != control.size()) {
        throw GeometryError("NURBS curve has " + std::to_string(control.size()) +
                            " control points but " + std::to_string(weights.size()) +
                            " weights (one weight per control point)");
    }
    nurbs::validateKnots(degree, static_cast<int>(control.size()), knots, "NURBS curve");
    for (size_t i = 0; i < control.size(); ++i) {
        if (!control[i].allFinite()) {
            throw GeometryError("NURBS control point " + std::to_string(i) + " is not finite");
        }
        if (!std::isfinite(weights[i]) || !(weights[i] > 0.0)) {
            throw GeometryError("NURBS weight " + std::to_string(i) +
                                " must be finite and > 0, got " + formatNumber(weights[i]));
        }
    }
    double extent = 0.0;
    for (const Vec3& p : control) extent = std::max(extent, (p - control[0]).norm());
    if (!(extent > tolerance)) {
        throw GeometryError("all NURBS control points coincide (within tolerance " +
                            formatNumber(tolerance) + "): the curve has no extent");
    }
    return std::make_unique<NurbsCurve>(degree, control, weights, knots);
}

}  // namespace shellforge
