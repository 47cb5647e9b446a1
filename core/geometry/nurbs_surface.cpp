// Tensor-product rational NURBS surface on the unit square. Evaluation works in homogeneous
// form A = sum N_i M_j w_ij P_ij, W = sum N_i M_j w_ij, S = A / W, and the derivatives follow
// from the quotient rule S_u = (A_u - S W_u) / W.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "geometry/format.h"
#include "geometry/nurbs_basis.h"
#include "geometry/surface.h"

namespace shellforge {

namespace {

std::string idx(size_t i, size_t j) {
    // A stream rather than "[" + std::string: GCC 12 warns falsely (-Wrestrict) on the latter.
    std::ostringstream os;
    os << "[" << i << "][" << j << "]";
    return os.str();
}

class NurbsSurface final : public Surface {
public:
    NurbsSurface(int p, int q, const std::vector<std::vector<Vec3>>& control,
                 const std::vector<std::vector<double>>& weights, std::vector<double> knotsU,
                 std::vector<double> knotsV)
        : p_(p), q_(q), nu_(static_cast<int>(control.size())),
          nv_(static_cast<int>(control.front().size())), ku_(std::move(knotsU)),
          kv_(std::move(knotsV)), bu_(p_, ku_), bv_(q_, kv_) {
        // Homogeneous control points (w P, w) in one flat array, row-major along u.
        hw_.reserve(static_cast<size_t>(nu_ * nv_));
        for (int i = 0; i < nu_; ++i)
            for (int j = 0; j < nv_; ++j) {
                const double w = weights[i][j];
                hw_.push_back(Eigen::Vector4d(w * control[i][j].x(), w * control[i][j].y(),
                                              w * control[i][j].z(), w));
            }
        u0_ = ku_[static_cast<size_t>(p_)];
        uScale_ = ku_[static_cast<size_t>(nu_)] - u0_;
        v0_ = kv_[static_cast<size_t>(q_)];
        vScale_ = kv_[static_cast<size_t>(nv_)] - v0_;
    }

    Vec3 point(double u, double v) const override {
        Eigen::Vector4d h = Eigen::Vector4d::Zero();
        Eval eu(p_ + 1), ev(q_ + 1);
        evalU(eu, u, false);
        evalV(ev, v, false);
        for (int a = 0; a <= p_; ++a) {
            Eigen::Vector4d row = Eigen::Vector4d::Zero();
            for (int b = 0; b <= q_; ++b) row += ev.N[b] * at(eu.span - p_ + a, ev.span - q_ + b);
            h += eu.N[a] * row;
        }
        return h.head<3>() / h[3];
    }

    void derivatives(double u, double v, Vec3& su, Vec3& sv) const override {
        Vec3 p;
        evaluate(u, v, p, su, sv);
    }

    void evaluate(double u, double v, Vec3& point, Vec3& su, Vec3& sv) const override {
        Eval eu(p_ + 1), ev(q_ + 1);
        evalU(eu, u, true);
        evalV(ev, v, true);
        Eigen::Vector4d h = Eigen::Vector4d::Zero(), hu = h, hv = h;
        for (int a = 0; a <= p_; ++a) {
            Eigen::Vector4d row = Eigen::Vector4d::Zero(), rowV = row;
            for (int b = 0; b <= q_; ++b) {
                const Eigen::Vector4d& c = at(eu.span - p_ + a, ev.span - q_ + b);
                row += ev.N[b] * c;
                rowV += ev.dN[b] * c;
            }
            h += eu.N[a] * row;
            hu += eu.dN[a] * row;
            hv += eu.N[a] * rowV;
        }
        const double inverse = 1.0 / h[3];
        const Vec3 s = h.head<3>() * inverse;
        // Chain rule: the knot range maps linearly onto [0,1].
        su = (hu.head<3>() - s * hu[3]) * (inverse * uScale_);
        sv = (hv.head<3>() - s * hv[3]) * (inverse * vScale_);
        point = s;
    }

    bool periodicU() const override { return periodicU_; }
    bool periodicV() const override { return periodicV_; }

    void detectPeriodicity(const std::vector<std::vector<Vec3>>& control,
                           const std::vector<std::vector<double>>& weights, double tolerance) {
        auto sameWeight = [](double a, double b) {
            return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
        };
        // Control rows coinciding is the cheap necessary test; sampling the boundary curves
        // confirms that the surface really closes (interior knots could still pull it apart
        // for unclamped knot vectors).
        constexpr int kSamples = 33;
        bool closedU = true;
        for (int j = 0; j < nv_ && closedU; ++j)
            closedU = (control[0][j] - control[nu_ - 1][j]).norm() <= tolerance &&
                      sameWeight(weights[0][j], weights[nu_ - 1][j]);
        for (int k = 0; k < kSamples && closedU; ++k) {
            const double t = double(k) / (kSamples - 1);
            closedU = (point(0.0, t) - point(1.0, t)).norm() <= tolerance;
        }
        bool closedV = true;
        for (int i = 0; i < nu_ && closedV; ++i)
            closedV = (control[i][0] - control[i][nv_ - 1]).norm() <= tolerance &&
                      sameWeight(weights[i][0], weights[i][nv_ - 1]);
        for (int k = 0; k < kSamples && closedV; ++k) {
            const double t = double(k) / (kSamples - 1);
            closedV = (point(t, 0.0) - point(t, 1.0)).norm() <= tolerance;
        }
        periodicU_ = closedU;
        periodicV_ = closedV;
    }

private:
    // Basis values of one direction. Surfaces are evaluated very often while meshing, so
    // degrees up to 15 keep their values on the stack.
    class Eval {
    public:
        int span = 0;
        double* N = nullptr;
        double* dN = nullptr;
        explicit Eval(int count) {
            if (count > kStack) {
                heap_.resize(2 * static_cast<size_t>(count));
                N = heap_.data();
                dN = N + count;
            } else {
                N = stack_.data();
                dN = N + kStack;
            }
        }
        Eval(const Eval&) = delete;
        Eval& operator=(const Eval&) = delete;

    private:
        static constexpr int kStack = 16;
        std::array<double, 2 * kStack> stack_;  // uninitialised on purpose: written before read
        std::vector<double> heap_;
    };
    static void evalDir(Eval& e, double t, const nurbs::SpanBasis& basis, double t0, double scale,
                        bool withDerivatives) {
        t = std::clamp(t, 0.0, 1.0);
        // The end knot itself so that t = 1 lands exactly on the last span's end.
        const double x = t >= 1.0 ? t0 + scale : t0 + t * scale;
        basis.evaluate(x, e.span, e.N, withDerivatives ? e.dN : nullptr);
    }
    void evalU(Eval& e, double u, bool d) const { evalDir(e, u, bu_, u0_, uScale_, d); }
    void evalV(Eval& e, double v, bool d) const { evalDir(e, v, bv_, v0_, vScale_, d); }
    const Eigen::Vector4d& at(int i, int j) const {
        return hw_[static_cast<size_t>(i * nv_ + j)];
    }

    int p_, q_, nu_, nv_;
    std::vector<double> ku_, kv_;
    nurbs::SpanBasis bu_, bv_;
    std::vector<Eigen::Vector4d> hw_;
    double u0_ = 0, uScale_ = 1, v0_ = 0, vScale_ = 1;
    bool periodicU_ = false, periodicV_ = false;
};

}  // namespace

std::unique_ptr<Surface> makeNurbsSurface(int degreeU, int degreeV,
                                          const std::vector<std::vector<Vec3>>& control,
                                          const std::vector<std::vector<double>>& weights,
                                          const std::vector<double>& knotsU,
                                          const std::vector<double>& knotsV, double tolerance) {
    const std::string what = "NURBS surface";
    auto fail = [&](const std::string& msg) { throw GeometryError(what + ": " + msg); };
    if (!std::isfinite(tolerance) || tolerance < 0.0)
        fail("tolerance must be finite and >= 0, got " + formatNumber(tolerance, 6));
    if (degreeU < 1) fail("degree in u must be at least 1, got " + std::to_string(degreeU));
    if (degreeV < 1) fail("degree in v must be at least 1, got " + std::to_string(degreeV));
    // The knot counts define the control net's shape; say so in terms of rows and columns,
    // which is what the user wrote.
    const long rowsExpected = static_cast<long>(knotsU.size()) - degreeU - 1;
    const long colsExpected = static_cast<long>(knotsV.size()) - degreeV - 1;
    if (rowsExpected <= degreeU)
        fail(std::to_string(knotsU.size()) + " u knots are too few for degree " +
             std::to_string(degreeU) + " (need at least " + std::to_string(2 * degreeU + 2) +
             ")");
    if (colsExpected <= degreeV)
        fail(std::to_string(knotsV.size()) + " v knots are too few for degree " +
             std::to_string(degreeV) + " (need at least " + std::to_string(2 * degreeV + 2) +
             ")");
    if (static_cast<long>(control.size()) != rowsExpected)
        fail("expected " + std::to_string(rowsExpected) + " control rows along u (" +
             std::to_string(knotsU.size()) + " u knots - degree " + std::to_string(degreeU) +
             " - 1), got " + std::to_string(control.size()));
    for (size_t i = 0; i < control.size(); ++i)
        if (static_cast<long>(control[i].size()) != colsExpected)
            fail("control row " + std::to_string(i) + " has " + std::to_string(control[i].size()) +
                 " points, expected " + std::to_string(colsExpected) + " (" +
                 std::to_string(knotsV.size()) + " v knots - degree " +
                 std::to_string(degreeV) + " - 1)");
    if (weights.size() != control.size())
        fail("weights have " + std::to_string(weights.size()) + " rows, control points " +
             std::to_string(control.size()));
    for (size_t i = 0; i < weights.size(); ++i) {
        if (weights[i].size() != control[i].size())
            fail("weight row " + std::to_string(i) + " has " + std::to_string(weights[i].size()) +
                 " entries, control row " + std::to_string(control[i].size()));
        for (size_t j = 0; j < weights[i].size(); ++j) {
            if (!std::isfinite(weights[i][j]) || !(weights[i][j] > 0.0))
                fail("weight " + idx(i, j) + " must be finite and > 0, got " +
                     formatNumber(weights[i][j], 6));
            if (!control[i][j].allFinite())
                fail("control point " + idx(i, j) + " must be finite");
        }
    }
    nurbs::validateKnots(degreeU, static_cast<int>(rowsExpected), knotsU, what + ", u knots");
    nurbs::validateKnots(degreeV, static_cast<int>(colsExpected), knotsV, what + ", v knots");

    auto s = std::make_unique<NurbsSurface>(degreeU, degreeV, control, weights, knotsU, knotsV);
    s->detectPeriodicity(control, weights, tolerance);
    return s;
}

}  // namespace shellforge
