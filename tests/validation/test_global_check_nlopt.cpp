// Validation of the global contact check (competing_contacts, a 1 mm scan with golden-section
// refinement) by an independent global optimiser: NLopt's DIRECT-L over the whole wheel surface
// (χ, δ) of each side, away from the contact point, then a local polish. On S1002/UIC60 poses
// across the lateral range (with and without yaw), NLopt finds no lower competing minimum than
// the scan.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlopt.hpp>

#include <algorithm>

#include "wheelset/contact/functions.hpp"
#include "wheelset/io/csv.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_global_check_nlopt {

namespace {

using namespace wheelset;

struct Problem {
  const ContactGeometry* g;
  const ContactState* s;
  Side side;
};

double objective(unsigned, const double* x, double*, void* data) {
  const auto& p = *static_cast<const Problem*>(data);
  const double gap = wheel_rail_gap(*p.g, *p.s, p.side, x[0], x[1]);
  return std::isfinite(gap) ? gap : 1.0;  // no rail below: far away
}

// The lowest gap anywhere on the wheel surface of `side` (DIRECT-L over (χ, δ), then BOBYQA);
// `where` receives χ.
double nlopt_min_gap(const ContactGeometry& g, const ContactState& s, Side side, double& where) {
  Problem p{&g, &s, side};
  const auto& w = g.wheel[index(side)];
  const std::vector<double> lower{w.lower(), s.delta(side) - 0.05},
      upper{w.upper(), s.delta(side) + 0.05};
  nlopt::opt global(nlopt::GN_DIRECT_L, 2);
  global.set_lower_bounds(lower);
  global.set_upper_bounds(upper);
  global.set_min_objective(objective, &p);
  global.set_maxeval(20000);
  std::vector<double> x{0.5 * (w.lower() + w.upper()), s.delta(side)};
  double value = 0;
  try {
    global.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
  }
  nlopt::opt local(nlopt::LN_BOBYQA, 2);
  local.set_lower_bounds(lower);
  local.set_upper_bounds(upper);
  local.set_min_objective(objective, &p);
  local.set_xtol_abs(1e-13);
  local.set_maxeval(4000);
  try {
    local.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
  }
  where = x[0];
  return value;
}

// Every state of a contact-function table (accepted after the scan-based global check) is free
// of penetration according to NLopt; and just past each jump, on the old branch, NLopt finds the
// penetration at the point the table jumped to.
TEST(GlobalCheck, NloptFindsNoPenetrationInTablesAndFindsItPastJumps) {
  const std::string dir = WHEELSET_PROFILE_DIR;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), TrackSetup{});
  const CentredContact centred = find_centred_contact(track);
  const ContactFunctions functions(track, centred);
  const auto& g = functions.solver().geometry();
  for (const double yaw : {0.0, 2e-3}) {
    const ContactFunctionTable t = functions.table(0.007, 1e-5, yaw);
    ASSERT_TRUE(t.stopped.empty()) << t.stopped;
    for (std::size_t k = 0; k < t.points.size(); k += 50) {
      for (const Side side : kBothSides) {
        double where = 0;
        const double gap = nlopt_min_gap(g, t.points[k].state, side, where);
        EXPECT_GT(gap, -1e-9) << "yaw " << yaw << " y " << t.points[k].lateral << " side "
                              << index(side);
      }
    }
    for (const auto& j : t.jumps) {
      if (j.lateral < 0) continue;
      const auto before = std::find_if(t.points.rbegin(), t.points.rend(),
                                       [&](const auto& p) { return p.lateral < j.lateral; });
      const ContactState past =
          functions.solver().solve_at_lateral(-(j.lateral + 3e-6), yaw, before->state);
      if (!past.ok()) continue;  // a fold: the old branch has ended
      double where = 0;
      const double gap = nlopt_min_gap(g, past, j.side, where);
      std::printf(
          "yaw %.3f jump at %.4f mm: NLopt on the old branch 3 um past: gap %.3g um at "
          "s = %.3f mm (table: to s = %.3f mm)\n",
          yaw, j.lateral * 1e3, gap * 1e6, (g.wheel[index(j.side)].origin() + where) * 1e3,
          j.to_wheel_s * 1e3);
      EXPECT_LT(gap, 0.0);
      EXPECT_NEAR(g.wheel[index(j.side)].origin() + where, j.to_wheel_s, 1e-4);
    }
  }
}

}  // namespace

}  // namespace test_global_check_nlopt
