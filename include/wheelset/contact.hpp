// wheelset/contact.hpp — the exact contact of the wheelset for any pose (eqs. 1–4).
//
// Owns ContactGeometry (the paper's r, d and local profile functions c_w, c_r per side), the ten
// holonomic constraint equations g_i = 0 of eq. (4), ContactState and ContactSolver (Newton with
// the exact Jacobian from ceres::Jet, fixed-size Eigen types, no heap allocation per solve), and
// the global gap check that detects contact-point jumps (two-point contact).
//
// Unknowns X = (y, z, χ+, χ−, δ+, δ−, ξ+, ξ−, γ+, γ−) (the paper's order) for given yaw ψ and
// roll ϑ; x and the spin φ are absorbed into ξ and δ (R2(φ) turns δ into δ + φ). Side index 0 is
// the "+" side at +e2 (the left rail looking forward), 1 the "−" side. Names: the paper's ϑ
// ("pitch") is the railway roll angle, ψ the yaw; the API calls them roll and yaw.
//
// Per side σ = ±1 (eqs. 1–3): the wheel point in the centred position
//   p̃ = [a sin δ, σ(d + χ), a cos δ],  a = −r + c_w(χ),
// mapped by u(p) = R1(ϑ) R3(ψ) p + (0, y, z) (eq. 2), equals the rail point
//   f_r = [ξ, σ(d + γ), −r + c_r(γ)]                                           (3 equations)
// and the wheel normal n = R1 R3 [σ sin δ, −c_w'(χ), σ cos δ] (∝ ∂χ p̃ × ∂δ p̃) is orthogonal to
// the rail tangents e1 and [0, σ, c_r'(γ)]                                     (2 equations).
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "wheelset/profile.hpp"
#include "wheelset/scalar.hpp"
#include "wheelset/track.hpp"

namespace wheelset {

template <typename T>
using Vector10 = Eigen::Matrix<T, 10, 1>;

// Index of each unknown in X (paper's order).
enum ContactIndex : int {
  kLateral = 0,
  kVertical = 1,
  kChi = 2,    // + 0 or 1 for the side
  kDelta = 4,  // ...
  kXi = 6,
  kGamma = 8
};

// The paper's local geometry: nominal r, d and the local profile functions of each side.
struct ContactGeometry {
  double r = 0.46;  // nominal rolling radius [m]
  double d = 0.75;  // nominal semi-gauge (lateral position of the centred contact) [m]
  std::array<LocalProfile, 2> wheel;  // c_w(χ) per side (0: "+", 1: "−")
  std::array<LocalProfile, 2> rail;   // c_r(γ) per side

  // Symmetric geometry from the centred contact of real profiles.
  static ContactGeometry from_centred_contact(const CentredContact& c) {
    return {c.rolling_radius,
            c.semi_gauge,
            {c.wheel_local, c.wheel_local},
            {c.rail_local, c.rail_local}};
  }
  // The paper's own setting: local functions given directly (c(0) = 0, c'(0) = h on both).
  static ContactGeometry local(double r, double d, const ProfileCurve& wheel_c,
                               const ProfileCurve& rail_c) {
    const LocalProfile w(wheel_c, 0.0, 1.0), rl(rail_c, 0.0, 1.0);
    return {r, d, {w, w}, {rl, rl}};
  }
};

// The ten residuals of eqs. (3)–(4) for pose (ψ, ϑ, y, z) and contact coordinates, in any scalar.
template <typename T>
Vector10<T> contact_residual(const ContactGeometry& g, const T& psi, const T& theta,
                             const Vector10<T>& X) {
  Vector10<T> F;
  const T cp = cos(psi), sp = sin(psi), ct = cos(theta), st = sin(theta);
  for (int side = 0; side < 2; ++side) {
    const double sigma = side == 0 ? 1.0 : -1.0;
    const T& chi = X[kChi + side];
    const T& delta = X[kDelta + side];
    const T& xi = X[kXi + side];
    const T& gamma = X[kGamma + side];
    const LocalProfile& w = g.wheel[static_cast<std::size_t>(side)];
    const LocalProfile& rl = g.rail[static_cast<std::size_t>(side)];
    const T a = T(-g.r) + w.value(chi);
    const T cd = cos(delta), sd = sin(delta);
    // p̃ and R3 p̃, then R1.
    const T px = a * sd, py = T(sigma) * (T(g.d) + chi), pz = a * cd;
    const T qx = cp * px - sp * py, qy = sp * px + cp * py, qz = pz;
    const T wx = qx, wy = ct * qy - st * qz + X[kLateral], wz = st * qy + ct * qz + X[kVertical];
    const int row = 5 * side;
    F[row + 0] = wx - xi;
    F[row + 1] = wy - T(sigma) * (T(g.d) + gamma);
    F[row + 2] = wz - (T(-g.r) + rl.value(gamma));
    // Normal in the body frame [σ sin δ, −c_w', σ cos δ], rotated.
    const T nx0 = T(sigma) * sd, ny0 = -w.derivative(chi, 1), nz0 = T(sigma) * cd;
    const T mx = cp * nx0 - sp * ny0, my = sp * nx0 + cp * ny0, mz = nz0;
    const T ny = ct * my - st * mz, nz = st * my + ct * mz;
    F[row + 3] = mx;                                            // n · e1
    F[row + 4] = T(sigma) * ny + rl.derivative(gamma, 1) * nz;  // n · [0, σ, c_r']
  }
  return F;
}

enum class ContactStatus { kConverged, kNotConverged, kOffProfile, kSingular, kNotMinimum };

inline const char* to_string(ContactStatus s) {
  switch (s) {
    case ContactStatus::kConverged:
      return "converged";
    case ContactStatus::kNotConverged:
      return "Newton did not converge";
    case ContactStatus::kOffProfile:
      return "contact point outside the profile";
    case ContactStatus::kSingular:
      return "singular Jacobian";
    case ContactStatus::kNotMinimum:
      return "the point solves the contact equations but the gap is not a minimum there";
  }
  return "?";
}

// A solved (or failed) contact: the pose and both contact points.
struct ContactState {
  double yaw = 0.0;   // ψ [rad]
  double roll = 0.0;  // ϑ [rad] (the paper's "pitch")
  Vector10<double> X = Vector10<double>::Zero();
  ContactStatus status = ContactStatus::kConverged;
  int iterations = 0;
  double residual = 0.0;  // max |g_i| at the end [m, or dimensionless for the tangency rows]

  bool ok() const { return status == ContactStatus::kConverged; }
  double lateral() const { return X[kLateral]; }  // y, toward +e2
  double vertical() const { return X[kVertical]; }
  double chi(int side) const { return X[kChi + side]; }
  double delta(int side) const { return X[kDelta + side]; }
  double xi(int side) const { return X[kXi + side]; }
  double gamma(int side) const { return X[kGamma + side]; }
};

struct ContactSolverOptions {
  double tolerance = 1e-12;  // max |g_i| at convergence
  int max_iterations = 40;
};

// Newton solver for the ten contact equations. Holds only the geometry; solving allocates
// nothing (fixed-size Eigen types, Jets on the stack).
class ContactSolver {
 public:
  explicit ContactSolver(ContactGeometry geometry, ContactSolverOptions options = {})
      : g_(std::move(geometry)), options_(options) {}

  const ContactGeometry& geometry() const { return g_; }

  // The pose problem of the paper: given yaw ψ and roll ϑ, find X. `guess` warm-starts.
  ContactState solve(double yaw, double roll, const ContactState& guess = {}) const {
    ContactState s = guess;
    s.yaw = yaw;
    s.roll = roll;
    newton(s, /*lateral_given=*/false);
    return s;
  }

  // The contact-function problem: given lateral displacement y (toward +e2) and yaw, find the roll
  // ϑ, z and the contact coordinates (a rigid wheelset that rolls on both rails).
  ContactState solve_at_lateral(double lateral, double yaw, const ContactState& guess = {}) const {
    ContactState s = guess;
    s.yaw = yaw;
    s.X[kLateral] = lateral;
    newton(s, /*lateral_given=*/true);
    return s;
  }

  // Residual and Jacobian with respect to the unknowns (X, or X with y replaced by ϑ), derived
  // by hand from eqs. (1)–(4) (contact_jacobian_ad() gives the same by automatic
  // differentiation; the tests compare them).
  // With `curvature`, also gap_curvature() of both sides at s (from the same evaluations).
  void evaluate(const ContactState& s, bool lateral_given, Vector10<double>& F,
                Eigen::Matrix<double, 10, 10>& J,
                std::array<double, 2>* curvature = nullptr) const {
    J.setZero();
    const double cp = std::cos(s.yaw), sp = std::sin(s.yaw), ct = std::cos(s.roll),
                 st = std::sin(s.roll);
    for (int side = 0; side < 2; ++side) {
      const auto k = static_cast<std::size_t>(side);
      const double sg = side == 0 ? 1.0 : -1.0;
      double c[3], e[3];  // c_w, c_w', c_w'' at χ; c_r, c_r', c_r'' at γ
      g_.wheel[k].derivatives(s.chi(side), 3, c);
      g_.rail[k].derivatives(s.gamma(side), 3, e);
      const double cd = std::cos(s.delta(side)), sd = std::sin(s.delta(side));
      const double a = -g_.r + c[0];
      const double px = a * sd, py = sg * (g_.d + s.chi(side)), pz = a * cd;
      const double qx = cp * px - sp * py, qy = sp * px + cp * py, qz = pz;
      const double mx = cp * sg * sd + sp * c[1], my = sp * sg * sd - cp * c[1], mz = sg * cd;
      const double ny = ct * my - st * mz, nz = st * my + ct * mz;
      const int r = 5 * side;
      F[r + 0] = qx - s.xi(side);
      F[r + 1] = ct * qy - st * qz + s.lateral() - sg * (g_.d + s.gamma(side));
      F[r + 2] = st * qy + ct * qz + s.vertical() - (-g_.r + e[0]);
      F[r + 3] = mx;
      F[r + 4] = sg * ny + e[1] * nz;
      // ∂/∂χ
      const double px_c = c[1] * sd, pz_c = c[1] * cd;
      const double qx_c = cp * px_c - sp * sg, qy_c = sp * px_c + cp * sg;
      const int chi = kChi + side, del = kDelta + side, xi = kXi + side, gam = kGamma + side;
      J(r + 0, chi) = qx_c;
      J(r + 1, chi) = ct * qy_c - st * pz_c;
      J(r + 2, chi) = st * qy_c + ct * pz_c;
      J(r + 3, chi) = sp * c[2];
      J(r + 4, chi) = -cp * c[2] * (sg * ct + e[1] * st);
      // ∂/∂δ
      const double px_d = a * cd, pz_d = -a * sd;
      const double mx_d = cp * sg * cd, my_d = sp * sg * cd, mz_d = -sg * sd;
      J(r + 0, del) = cp * px_d;
      J(r + 1, del) = ct * sp * px_d - st * pz_d;
      J(r + 2, del) = st * sp * px_d + ct * pz_d;
      J(r + 3, del) = mx_d;
      J(r + 4, del) = sg * (ct * my_d - st * mz_d) + e[1] * (st * my_d + ct * mz_d);
      // ∂/∂ξ, ∂/∂γ
      J(r + 0, xi) = -1.0;
      J(r + 1, gam) = -sg;
      J(r + 2, gam) = -e[1];
      J(r + 4, gam) = e[2] * nz;
      // ∂/∂y (or ∂/∂ϑ when y is given), ∂/∂z
      if (lateral_given) {
        J(r + 1, kLateral) = -st * qy - ct * qz;
        J(r + 2, kLateral) = ct * qy - st * qz;
        J(r + 4, kLateral) = sg * (-st * my - ct * mz) + e[1] * (ct * my - st * mz);
      } else {
        J(r + 1, kLateral) = 1.0;
      }
      J(r + 2, kVertical) = 1.0;
      if (curvature) (*curvature)[k] = gap_curvature(c, e, sg, cp, sp, ct, st, cd, sd);
    }
  }

  // The same residual and Jacobian by automatic differentiation (ceres::Jet) of
  // contact_residual(): slower, independent of the hand derivation.
  void evaluate_ad(const ContactState& s, bool lateral_given, Vector10<double>& F,
                   Eigen::Matrix<double, 10, 10>& J) const {
    using Jet = ceres::Jet<double, 10>;
    Vector10<Jet> X;
    for (int i = 0; i < 10; ++i) X[i] = Jet(s.X[i], i);
    Jet theta(s.roll);
    if (lateral_given) {
      X[kLateral] = Jet(s.X[kLateral]);
      theta = Jet(s.roll, kLateral);  // ϑ takes the unknown slot of y
    }
    const Vector10<Jet> R = contact_residual(g_, Jet(s.yaw), theta, X);
    for (int i = 0; i < 10; ++i) {
      F[i] = R[i].a;
      J.row(i) = R[i].v.transpose();
    }
  }

  // Second derivative along the wheel profile (at fixed δ) of the vertical wheel–rail gap
  // G(χ) = z_w(χ) − (−r + c_r(σ y_w(χ) − d)) at the contact of `side`. A contact needs G'' > 0:
  // the equations (3)–(4) are also solved where the gap is a maximum (past a fold of the branch,
  // where the wheel would penetrate beside the contact point).
  double gap_curvature(const ContactState& s, int side) const {
    const auto k = static_cast<std::size_t>(side);
    const double sg = side == 0 ? 1.0 : -1.0;
    double c[3], e[3];
    g_.wheel[k].derivatives(s.chi(side), 3, c);
    g_.rail[k].derivatives(s.gamma(side), 3, e);
    return gap_curvature(c, e, sg, std::cos(s.yaw), std::sin(s.yaw), std::cos(s.roll),
                         std::sin(s.roll), std::cos(s.delta(side)), std::sin(s.delta(side)));
  }

  // True if every contact coordinate lies on its profile.
  bool on_profiles(const ContactState& s) const {
    for (int side = 0; side < 2; ++side) {
      const auto& w = g_.wheel[static_cast<std::size_t>(side)];
      const auto& rl = g_.rail[static_cast<std::size_t>(side)];
      if (!(s.chi(side) >= w.lower() && s.chi(side) <= w.upper())) return false;
      if (!(s.gamma(side) >= rl.lower() && s.gamma(side) <= rl.upper())) return false;
    }
    return true;
  }

 private:
  // gap_curvature() from the profile derivatives c (wheel at χ), e (rail at γ), the side's sign
  // and the cosines and sines of ψ, ϑ and δ.
  static double gap_curvature(const double* c, const double* e, double sg, double cp, double sp,
                              double ct, double st, double cd, double sd) {
    // First and second χ-derivatives of the wheel point's lateral and vertical world coordinates.
    const double wy1 = ct * (sp * c[1] * sd + cp * sg) - st * c[1] * cd;
    const double wy2 = ct * sp * c[2] * sd - st * c[2] * cd;
    const double wz2 = st * sp * c[2] * sd + ct * c[2] * cd;
    return wz2 - e[2] * wy1 * wy1 - e[1] * sg * wy2;
  }

  void newton(ContactState& s, bool lateral_given) const {
    Vector10<double> F;
    Eigen::Matrix<double, 10, 10> J;
    s.status = ContactStatus::kNotConverged;
    for (s.iterations = 0; s.iterations <= options_.max_iterations; ++s.iterations) {
      evaluate(s, lateral_given, F, J);
      s.residual = F.cwiseAbs().maxCoeff();
      if (!std::isfinite(s.residual)) break;
      if (s.residual < options_.tolerance) {
        s.status = !on_profiles(s) ? ContactStatus::kOffProfile
                   : (gap_curvature(s, 0) > 0 && gap_curvature(s, 1) > 0)
                       ? ContactStatus::kConverged
                       : ContactStatus::kNotMinimum;
        return;
      }
      const Eigen::PartialPivLU<Eigen::Matrix<double, 10, 10>> lu(J);
      const Vector10<double> step = lu.solve(F);
      if (!step.allFinite()) {
        s.status = ContactStatus::kSingular;
        return;
      }
      // Far from the solution, halve the step until the residual decreases; near it (where
      // Newton converges quadratically) take full steps.
      ContactState trial = s;
      double scale = 1.0;
      for (int k = 0; k < 12; ++k, scale *= 0.5) {
        apply(trial, s, step, scale, lateral_given);
        if (s.residual < 1e-6 || residual_norm(trial) < s.residual) break;
      }
      s = trial;
    }
  }

  double residual_norm(const ContactState& s) const {
    return contact_residual<double>(g_, s.yaw, s.roll, s.X).cwiseAbs().maxCoeff();
  }

  static void apply(ContactState& out, const ContactState& in, const Vector10<double>& step,
                    double scale, bool lateral_given) {
    out = in;
    out.X -= scale * step;
    if (lateral_given) {  // slot 0 holds ϑ
      out.X[kLateral] = in.X[kLateral];
      out.roll = in.roll - scale * step[kLateral];
    }
  }

  ContactGeometry g_;
  ContactSolverOptions options_;
};

// ---------------------------------------------------------------------------------------------
// Global check: does the wheel touch or penetrate its rail anywhere else?

// Vertical gap between wheel surface points of one side and the rail below them, for a fixed
// pose (its sines and cosines computed once): G(χ, δ) = z_wheel − (−r + c_r(σ y_wheel − d)).
// G = 0 at the contact point; G < 0 elsewhere means the wheel penetrates the rail there (the true
// contact has jumped).
class SideGap {
 public:
  SideGap(const ContactGeometry& g, const ContactState& s, int side)
      : g_(g),
        s_(s),
        side_(side),
        sigma_(side == 0 ? 1.0 : -1.0),
        cp_(std::cos(s.yaw)),
        sp_(std::sin(s.yaw)),
        ct_(std::cos(s.roll)),
        st_(std::sin(s.roll)) {}

  double operator()(double chi, double delta) const {
    const auto k = static_cast<std::size_t>(side_);
    const double a = -g_.r + g_.wheel[k].value(chi);
    const bool bottom = delta == 0.0;
    const double px = bottom ? 0.0 : a * std::sin(delta), pz = bottom ? a : a * std::cos(delta);
    const double py = sigma_ * (g_.d + chi);
    const double qy = sp_ * px + cp_ * py;
    const double wy = ct_ * qy - st_ * pz + s_.lateral(), wz = st_ * qy + ct_ * pz + s_.vertical();
    const LocalProfile& rail = g_.rail[k];
    const double gamma = sigma_ * wy - g_.d;
    if (!(gamma >= rail.lower() && gamma <= rail.upper()))
      return std::numeric_limits<double>::infinity();  // no rail below this point
    return wz - (-g_.r + rail.value(gamma));
  }

  // The smallest gap of the wheel circle χ over δ, and where: δ = 0 by symmetry when ψ = 0, else
  // the vertex of a parabola through three δ samples about `delta_guess`.
  std::pair<double, double> circle(double chi, double delta_guess) const {
    if (s_.yaw == 0.0) return {(*this)(chi, 0.0), 0.0};
    const double step = 0.02;
    const double gm = (*this)(chi, delta_guess - step), g0 = (*this)(chi, delta_guess),
                 gp = (*this)(chi, delta_guess + step);
    const double curvature = gp - 2 * g0 + gm;
    if (!(curvature > 0) || !std::isfinite(curvature)) return {g0, delta_guess};
    const double delta = delta_guess + step * 0.5 * (gm - gp) / curvature;
    return {(*this)(chi, delta), delta};
  }

 private:
  const ContactGeometry& g_;
  const ContactState& s_;
  int side_;
  double sigma_, cp_, sp_, ct_, st_;
};

inline double wheel_rail_gap(const ContactGeometry& g, const ContactState& s, int side, double chi,
                             double delta) {
  return SideGap(g, s, side)(chi, delta);
}

// A competing contact candidate on one side: the lowest other local minimum of the gap.
struct CompetingContact {
  bool found = false;
  double chi = 0.0, delta = 0.0;                         // where on the wheel (local coordinates)
  double gap = std::numeric_limits<double>::infinity();  // [m]; < 0: penetration
};

struct GlobalCheckOptions {
  double scan_step = 1e-3;    // [m] wheel scan; valleys narrower than this may be missed
  double exclusion = 1.5e-3;  // [m] minima this close to the contact are the contact itself
  // Candidates whose scan gap is below this are refined (golden section); the others keep the
  // scan value, an upper bound. A refined minimum lies at most ~g''·step²/8 (≈ 10 µm for the
  // sharpest flange arcs at a 1 mm step) below the scan, so nothing near contact is missed.
  double refine_below = 2e-4;  // [m]

  // The same check at a fine step with every minimum polished: for locating the target of a
  // jump, where it can be a shallow dent beside the contact's own valley.
  GlobalCheckOptions fine() const {
    GlobalCheckOptions f = *this;
    f.refine_below = std::numeric_limits<double>::infinity();
    f.scan_step = 5e-5;
    f.exclusion = 5e-4;
    return f;
  }
};

// The interval of wheel coordinates χ of `side` that lies above its rail in the pose of `s`:
// χ ≈ γ − σ y (small roll), widened by a margin that covers the roll and the yaw. Empty
// (lo ≥ hi) if the wheel is off the rail.
inline std::array<double, 2> wheel_above_rail(const ContactGeometry& g, const ContactState& s,
                                              int side) {
  const auto k = static_cast<std::size_t>(side);
  const double sigma = side == 0 ? 1.0 : -1.0, margin = 2e-3;
  return {std::max(g.wheel[k].lower(), g.rail[k].lower() - sigma * s.lateral() - margin),
          std::min(g.wheel[k].upper(), g.rail[k].upper() - sigma * s.lateral() + margin)};
}

// Scans the wheel profile of each side, where it lies above its rail, for competing contacts
// (two-point contact and jumps).
inline std::array<CompetingContact, 2> competing_contacts(const ContactGeometry& g,
                                                          const ContactState& s,
                                                          const GlobalCheckOptions& o = {}) {
  std::array<CompetingContact, 2> out{};
  for (int side = 0; side < 2; ++side) {
    const auto k = static_cast<std::size_t>(side);
    const SideGap gap(g, s, side);
    const auto [lo, hi] = wheel_above_rail(g, s, side);
    if (!(hi > lo)) continue;
    const int n = std::max(8, static_cast<int>((hi - lo) / o.scan_step));
    const double h = (hi - lo) / n, dguess = s.delta(side);
    double g_prev2 = std::numeric_limits<double>::infinity(), g_prev = g_prev2;
    for (int i = 0; i <= n + 1; ++i) {
      const double gi =
          i <= n ? gap.circle(lo + h * i, dguess).first : std::numeric_limits<double>::infinity();
      const double chi_prev = lo + h * (i - 1);
      // A local minimum of the scan at i − 1, away from the contact.
      if (i >= 1 && g_prev <= g_prev2 && g_prev < gi &&
          std::abs(chi_prev - s.chi(side)) > o.exclusion && g_prev < out[k].gap) {
        double chi_min = chi_prev, g_min = g_prev, delta = dguess;
        if (g_prev < o.refine_below) {  // golden section on [χ − h, χ + h]
          double a = std::max(lo, chi_prev - h), b = std::min(hi, chi_prev + h);
          const double ratio = 0.6180339887498949;
          for (int it = 0; it < 24; ++it) {  // 2h · 0.618^24 ≈ 5e-9 m
            const double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
            if (gap.circle(x1, dguess).first < gap.circle(x2, dguess).first)
              b = x2;
            else
              a = x1;
          }
          chi_min = 0.5 * (a + b);
          std::tie(g_min, delta) = gap.circle(chi_min, dguess);
        }
        if (g_min < out[k].gap) out[k] = {true, chi_min, delta, g_min};
      }
      g_prev2 = g_prev;
      g_prev = gi;
    }
  }
  return out;
}

// A start for Newton on the competing branch of `side`: the contact coordinates moved to the
// candidate point, the rail coordinates below it.
inline ContactState jump_guess(const ContactGeometry& g, const ContactState& s, int side,
                               const CompetingContact& c) {
  ContactState t = s;
  const double sigma = side == 0 ? 1.0 : -1.0;
  const double cp = std::cos(s.yaw), sp = std::sin(s.yaw), ct = std::cos(s.roll),
               st = std::sin(s.roll);
  const double a = -g.r + g.wheel[static_cast<std::size_t>(side)].value(c.chi);
  const double px = a * std::sin(c.delta), py = sigma * (g.d + c.chi), pz = a * std::cos(c.delta);
  const double qx = cp * px - sp * py, qy = sp * px + cp * py;
  t.X[kChi + side] = c.chi;
  t.X[kDelta + side] = c.delta;
  t.X[kXi + side] = qx;
  t.X[kGamma + side] = sigma * (ct * qy - st * pz + s.lateral()) - g.d;
  return t;
}

// Newton steps in the scalar type T from a converged double solution, with the Jacobian frozen
// at that solution: each step adds one correct order of derivatives of X with respect to the
// inputs carried by T (yaw and roll as Jets, nested for higher orders). Used for the Taylor
// coefficients of eq. (6) by implicit differentiation of eq. (4).
template <typename T>
Vector10<T> refine_contact(const ContactSolver& solver, const T& yaw, const T& roll,
                           const ContactState& converged, int steps) {
  Vector10<double> F;
  Eigen::Matrix<double, 10, 10> J;
  solver.evaluate(converged, false, F, J);
  const Eigen::PartialPivLU<Eigen::Matrix<double, 10, 10>> lu(J);
  Vector10<T> X;
  for (int i = 0; i < 10; ++i) X[i] = T(converged.X[i]);
  for (int k = 0; k < steps; ++k) {
    const Vector10<T> R = contact_residual(solver.geometry(), yaw, roll, X);
    // X ← X − J⁻¹ R, applied to every component of the scalar type.
    Vector10<T> correction;
    for (int i = 0; i < 10; ++i) correction[i] = T(0.0);
    const Eigen::Matrix<double, 10, 10> inverse = lu.inverse();
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) correction[i] += T(inverse(i, j)) * R[j];
    for (int i = 0; i < 10; ++i) X[i] -= correction[i];
  }
  return X;
}

}  // namespace wheelset
