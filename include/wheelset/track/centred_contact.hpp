// wheelset/track/centred_contact.hpp — the contact of the centred wheelset (y = ψ = ϑ = 0),
// found by a global search of the wheel–rail gap (a dense scan, then NLopt DIRECT-L and a local
// polish), which defines the paper's nominal quantities r, d, h and the local profile functions
// c_w(χ), c_r(γ) of eq. (1); and the symmetric contact geometry they give (symmetric_geometry()).
//
// Side frame as in track/track.hpp. Units: SI (metres, radians).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <nlopt.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "wheelset/contact/geometry.hpp"
#include "wheelset/error.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/track/track.hpp"

namespace wheelset {

// A local minimum of the centred wheel–rail gap.
struct GapMinimum {
  double lateral = 0.0;  // q [m]
  double gap = 0.0;      // [m] above the global minimum (0 for the contact itself)
};

// The contact of the centred wheelset and what it defines (paper, eq. 1 and the notes).
struct CentredContact {
  double rolling_radius = 0.0;        // r [m]: r0 + F(s) at the contact
  double semi_gauge = 0.0;            // d [m]: lateral distance of the contact from the centre line
  double conicity = 0.0;              // h = c_w'(0) = c_r'(0)
  double contact_angle = 0.0;         // atan(h) [rad]
  double wheel_s = 0.0;               // contact on the wheel, s from the taping line [m]
  double rail_y = 0.0, rail_z = 0.0;  // contact on the rail head, rail coordinates [m]
  double axle_height = 0.0;           // axle centre above the top of rail [m]
  std::array<double, 5> wheel_c{};    // c_w^(n)(0), n = 0..4 (c_w(0) = 0)
  std::array<double, 5> rail_c{};     // c_r^(n)(0), n = 0..4
  double slope_mismatch = 0.0;        // |c_w'(0) − c_r'(0)|: 0 for a smooth tangent contact
  double global_search_disagreement = 0.0;  // |q_NLopt − q_scan| [m]
  std::vector<GapMinimum> other_minima;     // competing contacts, nearest in gap first
  std::vector<std::string> warnings;

  LocalProfile wheel_local;  // c_w(χ) = F(s_c) − F(s_c + χ)
  LocalProfile rail_local;   // c_r(γ) = Z(d + γ) − Z(d)
};

struct CentredContactOptions {
  double scan_step = 1e-5;                  // [m] dense scan for every local minimum of the gap
  double imminent_jump_gap = 1e-5;          // [m] warn when a competing minimum is this close
  double curvature_window = 5e-4;           // [m] curvature-variation check window (±)
  double curvature_variation_limit = 0.25;  // relative change of c2 in the window that warns
};

CentredContact find_centred_contact(const Track& track, const CentredContactOptions& options = {});

// The symmetric contact geometry of the paper (both sides alike) from the centred contact of real
// profiles.
inline ContactGeometry symmetric_geometry(const CentredContact& c) {
  return {
      c.rolling_radius, c.semi_gauge, {c.wheel_local, c.wheel_local}, {c.rail_local, c.rail_local}};
}

namespace detail {
// g(q) = −R(q) − Z_rail(q): the wheel's lowest line above the rail for an axle at Z = 0, up to
// a constant; its global minimum is the centred contact.
struct CentredGap {
  const Track& track;
  double operator()(double q, int order = 0) const {
    return -track.wheel_radius(q, order) - track.rail().derivative(q, order);
  }
};

inline double nlopt_gap(unsigned, const double* x, double* grad, void* data) {
  const auto& gap = *static_cast<const CentredGap*>(data);
  if (grad != nullptr) grad[0] = gap(x[0], 1);
  return gap(x[0]);
}

// Newton on g'(q) = 0 inside [lo, hi], from q.
inline double polish_minimum(const CentredGap& gap, double q, double lo, double hi) {
  for (int it = 0; it < 50; ++it) {
    const double g1 = gap(q, 1), g2 = gap(q, 2);
    double next = g2 > 0 ? q - g1 / g2 : q - std::copysign(1e-6, g1);
    next = std::clamp(next, lo, hi);
    if (std::abs(next - q) < 1e-15) return next;
    q = next;
  }
  return q;
}
}  // namespace detail

inline CentredContact find_centred_contact(const Track& track,
                                           const CentredContactOptions& options) {
  const auto [lo, hi] = track.overlap();
  if (!(hi - lo > 1e-3))
    throw InputError(
        track.wheel_profile().name(), 0,
        "wheel and rail do not overlap laterally (wheel from " +
            std::to_string((track.taping_line() + track.wheel_profile().lower()) * 1e3) + " to " +
            std::to_string((track.taping_line() + track.wheel_profile().upper()) * 1e3) +
            " mm, rail head from " + std::to_string(track.rail().lower() * 1e3) + " to " +
            std::to_string(track.rail().upper() * 1e3) +
            " mm from the track centre): check gauge and flange-back spacing");
  const detail::CentredGap gap{track};

  // 1. Dense scan: every local minimum wider than the scan step.
  const int n = std::max(20, static_cast<int>(std::ceil((hi - lo) / options.scan_step)));
  std::vector<double> qs(static_cast<std::size_t>(n) + 1), gs(qs.size());
  for (int i = 0; i <= n; ++i) {
    qs[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / n;
    gs[static_cast<std::size_t>(i)] = gap(qs[static_cast<std::size_t>(i)]);
  }
  std::vector<GapMinimum> minima;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const bool left_ok = i == 0 || gs[i] <= gs[i - 1];
    const bool right_ok = i + 1 == qs.size() || gs[i] < gs[i + 1];
    if (!(left_ok && right_ok)) continue;
    const double a = qs[i == 0 ? 0 : i - 1], b = qs[std::min(i + 1, qs.size() - 1)];
    const double q = detail::polish_minimum(gap, qs[i], a, b);
    minima.push_back({q, gap(q)});
  }

  // 2. NLopt: derivative-free global search (DIRECT-L), then a local gradient polish.
  double q_global = 0.5 * (lo + hi);
  {
    nlopt::opt global(nlopt::GN_DIRECT_L, 1);
    global.set_lower_bounds(std::vector<double>{lo});
    global.set_upper_bounds(std::vector<double>{hi});
    global.set_min_objective(detail::nlopt_gap, const_cast<detail::CentredGap*>(&gap));
    global.set_maxeval(4000);
    global.set_xtol_abs(1e-9);
    std::vector<double> x{q_global};
    double value = 0.0;
    try {
      global.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
    }
    nlopt::opt local(nlopt::LD_MMA, 1);
    local.set_lower_bounds(std::vector<double>{lo});
    local.set_upper_bounds(std::vector<double>{hi});
    local.set_min_objective(detail::nlopt_gap, const_cast<detail::CentredGap*>(&gap));
    local.set_xtol_abs(1e-13);
    local.set_maxeval(500);
    try {
      local.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
    }
    q_global = detail::polish_minimum(gap, x[0], lo, hi);
  }
  const double g_global = gap(q_global);
  if (minima.empty() || g_global < std::min_element(
                                       minima.begin(), minima.end(),
                                       [](auto& a, auto& b) {
                                         return a.gap < b.gap;
                                       })->gap -
                                       1e-12)
    minima.push_back({q_global, g_global});
  std::sort(minima.begin(), minima.end(), [](auto& a, auto& b) { return a.gap < b.gap; });
  // Merge minima closer than 0.05 mm (the same valley seen twice).
  std::vector<GapMinimum> distinct;
  for (const auto& m : minima) {
    bool seen = false;
    for (const auto& d : distinct) seen = seen || std::abs(d.lateral - m.lateral) < 5e-5;
    if (!seen) distinct.push_back(m);
  }
  const GapMinimum best = distinct.front();

  CentredContact out;
  out.global_search_disagreement = std::abs(q_global - best.lateral);
  const double qc = best.lateral;
  const double edge = 2e-4;
  if (qc - lo < edge || hi - qc < edge)
    throw InputError(track.wheel_profile().name(), 0,
                     "the smallest wheel-rail gap lies at the end of the profiles' common range "
                     "(q = " +
                         std::to_string(qc * 1e3) +
                         " mm): the profiles do not reach the contact zone; extend the wheel or "
                         "rail profile, or check gauge, flange-back spacing and inclination");
  for (std::size_t i = 1; i < distinct.size(); ++i)
    out.other_minima.push_back({distinct[i].lateral, distinct[i].gap - best.gap});

  const double s = qc - track.taping_line();
  out.semi_gauge = qc;
  out.rolling_radius = track.wheel_radius(qc);
  out.wheel_s = s;
  const double zc = track.rail().value(qc);
  const auto rail_point = track.to_rail_coordinates(qc, zc);
  out.rail_y = rail_point[0];
  out.rail_z = rail_point[1];
  out.axle_height = zc + out.rolling_radius;
  out.wheel_local = LocalProfile(track.wheel_profile(), s, -1.0);
  out.rail_local = LocalProfile(track.rail(), qc, 1.0);
  for (int k = 0; k <= kMaxProfileDerivative; ++k) {
    out.wheel_c[static_cast<std::size_t>(k)] = out.wheel_local.derivative(0.0, k);
    out.rail_c[static_cast<std::size_t>(k)] = out.rail_local.derivative(0.0, k);
  }
  out.conicity = 0.5 * (out.wheel_c[1] + out.rail_c[1]);
  out.contact_angle = std::atan(out.conicity);
  out.slope_mismatch = std::abs(out.wheel_c[1] - out.rail_c[1]);

  std::ostringstream msg;
  if (!out.other_minima.empty() && out.other_minima.front().gap < options.imminent_jump_gap) {
    const auto& m = out.other_minima.front();
    msg.str("");
    msg << "imminent contact jump: a second contact candidate at wheel s = "
        << (m.lateral - track.taping_line()) * 1e3 << " mm is only " << m.gap * 1e6
        << " um from touching; small displacements move the contact there";
    out.warnings.push_back(msg.str());
  }
  if (out.slope_mismatch > 1e-6) {
    msg.str("");
    msg << "wheel and rail slopes differ by " << out.slope_mismatch
        << " at the contact: the contact sits on a kink of a profile";
    out.warnings.push_back(msg.str());
  }
  for (const auto& [name, local] :
       {std::pair{"wheel", &out.wheel_local}, std::pair{"rail", &out.rail_local}}) {
    const double c2 = local->derivative(0.0, 2);
    double worst = 0.0;
    for (int i = -10; i <= 10; ++i)
      worst =
          std::max(worst, std::abs(local->derivative(options.curvature_window * i / 10, 2) - c2));
    if (worst > options.curvature_variation_limit * std::abs(c2) + 1e-3) {
      msg.str("");
      msg << "the " << name << " curvature changes by " << worst << " 1/m within +-"
          << options.curvature_window * 1e3
          << " mm of the contact (a junction of the profile definition?): its 3rd and 4th "
             "derivatives there are not representative";
      out.warnings.push_back(msg.str());
    }
  }
  return out;
}

}  // namespace wheelset
