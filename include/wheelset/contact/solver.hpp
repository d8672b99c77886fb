// wheelset/contact/solver.hpp — the exact contact of the wheelset for any pose: ContactState and
// ContactSolver (Newton on the ten equations of contact/equations.hpp with the hand-derived
// exact Jacobian, checked against ceres::Jet automatic differentiation; fixed-size Eigen types,
// no heap allocation per solve).
//
// Two problems: the paper's pose problem (given yaw ψ and roll ϑ, find X) and the contact-function
// problem (given lateral y and yaw, find ϑ, z and the contact points). A converged state is on
// both profiles and a minimum of the gap on both sides (ContactStatus says which test failed).
// Units: SI.
#pragma once

#include <ceres/jet.h>
#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "wheelset/contact/detail/pose_frame.hpp"
#include "wheelset/contact/equations.hpp"
#include "wheelset/contact/geometry.hpp"

namespace wheelset {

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
  double chi(Side side) const { return X[slot(kChi, side)]; }
  double delta(Side side) const { return X[slot(kDelta, side)]; }
  double xi(Side side) const { return X[slot(kXi, side)]; }
  double gamma(Side side) const { return X[slot(kGamma, side)]; }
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

  // The profile values and pose terms of one evaluation of the residual, from which jacobian()
  // forms J without evaluating the profiles again (the chord iteration of the integrator needs
  // J at about one residual in seven).
  struct Linearisation {
    double cp = 0.0, sp = 0.0, ct = 0.0, st = 0.0;  // cos, sin of ψ and ϑ
    // The ψ and ϑ they belong to: a residual at the same angle takes them from here (the chord
    // iteration keeps ψ, or ϑ, over its residuals).
    double yaw = std::numeric_limits<double>::quiet_NaN();
    double roll = std::numeric_limits<double>::quiet_NaN();
    struct Terms {
      double c[3], e[3];  // c_w, c_w', c_w'' at χ; c_r, c_r', c_r'' at γ
      double cd, sd, a;   // cos δ, sin δ, −r + c_w
      double qy, qz;      // the yawed wheel point's (y, z)
      double my, mz, nz;  // the yawed normal's (y, z), the rotated normal's z
    };
    std::array<Terms, 2> side{};
  };

  // Residual and Jacobian with respect to the unknowns (X, or X with y replaced by ϑ), derived
  // by hand from eqs. (1)–(4) (contact_jacobian_ad() gives the same by automatic
  // differentiation; the tests compare them).
  // With `curvature`, also gap_curvature() of both sides at s (from the same evaluations).
  void evaluate(const ContactState& s, bool lateral_given, Vector10<double>& F,
                Eigen::Matrix<double, 10, 10>& J,
                std::array<double, 2>* curvature = nullptr) const {
    Linearisation terms;
    residual(s, F, terms, curvature);
    jacobian(terms, lateral_given, J);
  }

  // The residual of eqs. (3)–(4) at s, and the terms of its Jacobian (jacobian()). The cosines
  // and sines of ψ and ϑ are taken from `terms` where its angles are those of s.
  void residual(const ContactState& s, Vector10<double>& F, Linearisation& terms,
                std::array<double, 2>* curvature = nullptr) const {
    if (!(s.yaw == terms.yaw)) {
      terms.cp = std::cos(s.yaw);
      terms.sp = std::sin(s.yaw);
      terms.yaw = s.yaw;
    }
    if (!(s.roll == terms.roll)) {
      terms.ct = std::cos(s.roll);
      terms.st = std::sin(s.roll);
      terms.roll = s.roll;
    }
    const detail::PoseFrame<double> pose(terms.cp, terms.sp, terms.ct, terms.st, s.lateral(),
                                         s.vertical());
    const double cp = pose.cp, sp = pose.sp, ct = pose.ct, st = pose.st;
    for (const Side side : kBothSides) {
      const std::size_t k = index(side);
      const double sg = lateral_sign(side);
      Linearisation::Terms& t = terms.side[k];
      double* c = t.c;  // c_w, c_w', c_w'' at χ
      double* e = t.e;  // c_r, c_r', c_r'' at γ
      g_.wheel[k].derivatives(s.chi(side), 3, c);
      g_.rail[k].derivatives(s.gamma(side), 3, e);
      const double cd = std::cos(s.delta(side)), sd = std::sin(s.delta(side));
      const double a = -g_.r + c[0];
      const double px = a * sd, py = sg * (g_.d + s.chi(side)), pz = a * cd;
      const auto w = pose.map(px, py, pz);  // the wheel point (eq. 2)
      // The normal [σ sin δ, −c_w', σ cos δ] rotated, and its yawed part (m) for the Jacobian.
      const auto n = pose.rotate(sg * sd, -c[1], sg * cd);
      const int r = residual_row(side);
      F[r + 0] = w[0] - s.xi(side);
      F[r + 1] = w[1] - sg * (g_.d + s.gamma(side));
      F[r + 2] = w[2] - (-g_.r + e[0]);
      F[r + 3] = n[0];
      F[r + 4] = sg * n[1] + e[1] * n[2];
      t.cd = cd;
      t.sd = sd;
      t.a = a;
      t.qy = sp * px + cp * py;
      t.qz = pz;
      t.my = sp * sg * sd - cp * c[1];
      t.mz = sg * cd;
      t.nz = n[2];
      if (curvature) (*curvature)[k] = gap_curvature(c, e, sg, cp, sp, ct, st, cd, sd);
    }
  }

  // The Jacobian of residual() from its terms.
  static void jacobian(const Linearisation& terms, bool lateral_given,
                       Eigen::Matrix<double, 10, 10>& J) {
    J.setZero();
    const double cp = terms.cp, sp = terms.sp, ct = terms.ct, st = terms.st;
    for (const Side side : kBothSides) {
      const Linearisation::Terms& t = terms.side[index(side)];
      const double sg = lateral_sign(side);
      const double* c = t.c;
      const double* e = t.e;
      const double cd = t.cd, sd = t.sd, a = t.a, qy = t.qy, qz = t.qz, my = t.my, mz = t.mz,
                   nz = t.nz;
      const int r = residual_row(side);
      // ∂/∂χ
      const double px_c = c[1] * sd, pz_c = c[1] * cd;
      const double qx_c = cp * px_c - sp * sg, qy_c = sp * px_c + cp * sg;
      const int chi = slot(kChi, side), del = slot(kDelta, side), xi = slot(kXi, side),
                gam = slot(kGamma, side);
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
  double gap_curvature(const ContactState& s, Side side) const {
    const std::size_t k = index(side);
    const double sg = lateral_sign(side);
    double c[3], e[3];
    g_.wheel[k].derivatives(s.chi(side), 3, c);
    g_.rail[k].derivatives(s.gamma(side), 3, e);
    return gap_curvature(c, e, sg, std::cos(s.yaw), std::sin(s.yaw), std::cos(s.roll),
                         std::sin(s.roll), std::cos(s.delta(side)), std::sin(s.delta(side)));
  }

  // True if every contact coordinate lies on its profile.
  bool on_profiles(const ContactState& s) const {
    for (const Side side : kBothSides) {
      const auto& w = g_.wheel[index(side)];
      const auto& rl = g_.rail[index(side)];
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
    Linearisation terms;  // kept: the iterations share ψ (and ϑ or y)
    s.status = ContactStatus::kNotConverged;
    for (s.iterations = 0; s.iterations <= options_.max_iterations; ++s.iterations) {
      residual(s, F, terms);
      jacobian(terms, lateral_given, J);
      s.residual = F.cwiseAbs().maxCoeff();
      if (!std::isfinite(s.residual)) break;
      if (s.residual < options_.tolerance) {
        s.status = !on_profiles(s) ? ContactStatus::kOffProfile
                   : (gap_curvature(s, Side::kLeft) > 0 && gap_curvature(s, Side::kRight) > 0)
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

}  // namespace wheelset
