// Tests of wheelset/contact_functions.hpp: symmetry, branch continuity, jumps located where two
// contacts touch at once (checked by an independent dense evaluation of the gap), no penetrating
// state, flange-contact flag, the classical first-order contact lead.
#include "wheelset/contact/functions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "wheelset/io/csv.hpp"
#include "wheelset/profile/standard.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_contact_functions {

namespace {

using namespace wheelset;

struct Pair {
  Track track;
  CentredContact centred;
};

Pair s1002_uic60(double inclination) {
  const std::string dir = WHEELSET_PROFILE_DIR;
  TrackSetup setup;
  setup.rail_inclination = 1.0 / inclination;
  Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
              ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), setup);
  CentredContact c = find_centred_contact(track);
  return {std::move(track), std::move(c)};
}

// The smallest gap of side `side` over the whole wheel on a 1 µm grid, away from `exclude_chi`.
double dense_min_gap(const ContactGeometry& g, const ContactState& s, Side side, double exclude_chi,
                     double& where) {
  double best = INFINITY;
  const auto& w = g.wheel[index(side)];
  for (double chi = w.lower(); chi <= w.upper(); chi += 1e-6) {
    if (std::abs(chi - exclude_chi) < 1e-3) continue;
    const double gap = wheel_rail_gap(g, s, side, chi, 0.0);
    if (gap < best) {
      best = gap;
      where = chi;
    }
  }
  return best;
}

class S1002Functions : public ::testing::TestWithParam<double> {};

TEST_P(S1002Functions, SymmetricContinuousAndJumpsWhereTwoContactsTouch) {
  const double n = GetParam();
  const Pair pair = s1002_uic60(n);
  // Both sides solved (no mirror image): their symmetry is the check.
  ContactFunctionOptions both_sides;
  both_sides.mirror = false;
  const ContactFunctions functions(pair.track, pair.centred, both_sides);
  const ContactFunctionTable t = functions.table(0.008, 1e-5);
  ASSERT_TRUE(t.stopped.empty()) << t.stopped;
  ASSERT_EQ(t.points.size(), 1601u);
  // Δr odd and the roll odd: point k and point N−1−k mirror each other.
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const auto& a = t.points[k];
    const auto& b = t.points[t.points.size() - 1 - k];
    EXPECT_NEAR(a.delta_r, -b.delta_r, 1e-11) << a.lateral;
    EXPECT_NEAR(a.roll, -b.roll, 1e-13 + 1e-9 * std::abs(a.roll)) << a.lateral;
    EXPECT_NEAR(a.wheel_s[0], b.wheel_s[1], 1e-10) << a.lateral;
    // No state in the table penetrates anywhere.
    EXPECT_GT(std::min(a.competing_gap[0], a.competing_gap[1]), -1e-10) << a.lateral;
    EXPECT_LT(a.residual, 1e-12);
  }
  // Jumps come in mirrored pairs.
  ASSERT_FALSE(t.jumps.empty());
  ASSERT_EQ(t.jumps.size() % 2, 0u);
  for (std::size_t j = 0; j < t.jumps.size(); ++j)
    EXPECT_NEAR(t.jumps[j].lateral, -t.jumps[t.jumps.size() - 1 - j].lateral, 2e-6);
  // Between jumps the contact slides continuously: the wheel contact moves by less than 1 mm per
  // 0.01 mm step (fast only at the flange root); across a jump it moves by 2.5 mm or more.
  for (std::size_t k = 1; k < t.points.size(); ++k) {
    bool jump_between = false;
    for (const auto& j : t.jumps)
      jump_between = jump_between || (j.lateral > t.points[k - 1].lateral - 1e-9 &&
                                      j.lateral < t.points[k].lateral + 1e-9);
    for (const Side side : kBothSides) {
      const double moved =
          std::abs(t.points[k].wheel_s[index(side)] - t.points[k - 1].wheel_s[index(side)]);
      if (!jump_between) {
        EXPECT_LT(moved, 1e-3) << "y = " << t.points[k].lateral;
      }
    }
  }
  // Each jump is located to 2 µm: on the old branch, an independent 1 µm scan of the whole wheel
  // finds no penetration 2 µm before the jump and a penetration 2 µm after it, near the
  // reported target point.
  const auto& g = functions.solver().geometry();
  for (const auto& j : t.jumps) {
    if (j.lateral < 0) continue;
    const auto before = std::find_if(t.points.rbegin(), t.points.rend(),
                                     [&](const auto& p) { return p.lateral < j.lateral; });
    ASSERT_NE(before, t.points.rend());
    const Side side = j.side;
    const ContactState a =
        functions.solver().solve_at_lateral(-(j.lateral - 2e-6), 0.0, before->state);
    const ContactState b = functions.solver().solve_at_lateral(-(j.lateral + 2e-6), 0.0, a);
    ASSERT_TRUE(a.ok()) << "the old branch must exist 2 um before the jump";
    double where_a = 0, where_b = 0;
    const double gap_a = dense_min_gap(g, a, side, a.chi(side), where_a);
    EXPECT_GT(gap_a, -1e-12);
    if (!b.ok()) {
      // A fold: the old branch ends within 2 µm after the reported jump.
      std::printf(
          "1:%g jump at y = %.4f mm (%s wheel): s %.3f -> %.3f mm; the old branch ends "
          "(fold); dense scan 2 um before: gap %.3g um\n",
          n, j.lateral * 1e3, to_string(side), j.from_wheel_s * 1e3, j.to_wheel_s * 1e3,
          gap_a * 1e6);
      continue;
    }
    const double gap_b = dense_min_gap(g, b, side, b.chi(side), where_b);
    std::printf(
        "1:%g jump at y = %.4f mm (%s wheel): s %.3f -> %.3f mm; dense scan on the old "
        "branch: gap %.3g um 2 um before, %.3g um 2 um after (at s = %.3f mm)\n",
        n, j.lateral * 1e3, to_string(side), j.from_wheel_s * 1e3, j.to_wheel_s * 1e3, gap_a * 1e6,
        gap_b * 1e6, (g.wheel[index(side)].origin() + where_b) * 1e3);
    EXPECT_LT(gap_b, 0.0);
    EXPECT_NEAR(g.wheel[index(side)].origin() + where_b, j.to_wheel_s, 5e-5);
  }
}

// The default table of a symmetric pair at zero yaw takes its side y < 0 as the mirror image of
// y > 0 (ContactFunctionOptions::mirror): the same table as both sides solved, to the solver's
// tolerance, and the same jumps to their bisection's resolution (1 µm each).
TEST_P(S1002Functions, MirroredSideEqualsTheSolvedOne) {
  const Pair pair = s1002_uic60(GetParam());
  ContactFunctionOptions both_sides;
  both_sides.mirror = false;
  const ContactFunctionTable solved =
      ContactFunctions(pair.track, pair.centred, both_sides).table(0.008, 1e-5);
  const ContactFunctionTable mirrored =
      ContactFunctions(pair.track, pair.centred).table(0.008, 1e-5);
  ASSERT_EQ(mirrored.points.size(), solved.points.size());
  for (std::size_t k = 0; k < solved.points.size(); ++k) {
    const auto& a = mirrored.points[k];
    const auto& b = solved.points[k];
    ASSERT_EQ(a.lateral, b.lateral);
    EXPECT_NEAR(a.delta_r, b.delta_r, 1e-12) << a.lateral;
    EXPECT_NEAR(a.roll, b.roll, 1e-11) << a.lateral;  // the solves converge to 1e-12
    EXPECT_NEAR(a.vertical, b.vertical, 1e-11) << a.lateral;
    EXPECT_NEAR(a.state.lateral(), b.state.lateral(), 1e-14) << a.lateral;
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(a.wheel_s[i], b.wheel_s[i], 1e-10) << a.lateral;
      EXPECT_NEAR(a.rail_y[i], b.rail_y[i], 1e-10) << a.lateral;
      EXPECT_NEAR(a.contact_angle[i], b.contact_angle[i], 1e-9) << a.lateral;
      EXPECT_NEAR(a.track_y[i], b.track_y[i], 1e-10) << a.lateral;
      EXPECT_EQ(a.flange[i], b.flange[i]) << a.lateral;
      if (std::isfinite(b.competing_gap[i])) {
        EXPECT_NEAR(a.competing_gap[i], b.competing_gap[i], 1e-10) << a.lateral;
      }
    }
  }
  ASSERT_EQ(mirrored.jumps.size(), solved.jumps.size());
  for (std::size_t j = 0; j < solved.jumps.size(); ++j) {
    EXPECT_NEAR(mirrored.jumps[j].lateral, solved.jumps[j].lateral, 2e-6);
    EXPECT_EQ(mirrored.jumps[j].side, solved.jumps[j].side);
    EXPECT_NEAR(mirrored.jumps[j].to_wheel_s, solved.jumps[j].to_wheel_s, 1e-5);
  }
  // Under yaw the pair is not mirror symmetric at a given y: both sides are solved.
  const ContactFunctionTable yawed =
      ContactFunctions(pair.track, pair.centred).table(0.004, 1e-4, 2e-3);
  const ContactFunctionTable yawed_solved =
      ContactFunctions(pair.track, pair.centred, both_sides).table(0.004, 1e-4, 2e-3);
  ASSERT_EQ(yawed.points.size(), yawed_solved.points.size());
  for (std::size_t k = 0; k < yawed.points.size(); ++k)
    EXPECT_EQ(yawed.points[k].delta_r, yawed_solved.points[k].delta_r);
}

INSTANTIATE_TEST_SUITE_P(Inclinations, S1002Functions, ::testing::Values(40.0, 20.0));

TEST(ContactFunctions, S1002At1to40JumpsAndFlangeContactAsDocumented) {
  // Model notes: S1002/UIC60 at 1:40 jumps at a fraction of a millimetre, again near the flange
  // root around 5 mm, and reaches the flange face beyond 6 mm.
  const Pair pair = s1002_uic60(40.0);
  const ContactFunctionTable t = ContactFunctions(pair.track, pair.centred).table(0.008, 1e-5);
  std::vector<double> right;
  for (const auto& j : t.jumps)
    if (j.lateral > 0) right.push_back(j.lateral);
  ASSERT_EQ(right.size(), 3u);
  EXPECT_LT(right[0], 1e-3);
  EXPECT_GT(right[1], 4e-3);
  EXPECT_LT(right[1], 6e-3);
  EXPECT_GT(right[2], 6e-3);
  // Flange contact (angle above 60°) on the right wheel appears just after the last jump.
  double first_flange = INFINITY;
  for (const auto& p : t.points)
    if (p.flange[1]) first_flange = std::min(first_flange, p.lateral);
  EXPECT_NEAR(first_flange, right[2], 2e-5);
}

TEST(ContactFunctions, ConeOnCrownHasNoJumpsAndTheClassicalLead) {
  const double h = 0.05;
  TrackSetup setup;
  setup.rail_inclination = 0.0;
  setup.rail_origin_lateral = 0.75;
  const Track track(ProfileCurve(Line{0.0, -h}, -0.07, 0.06, "cone"),
                    ProfileCurve(CircularArc{0.0, -0.3, -0.3}, -0.03, 0.03, "crown"), setup);
  const CentredContact c = find_centred_contact(track);
  const ContactFunctions functions(track, c);
  const ContactFunctionTable t = functions.table(0.005, 1e-4);
  EXPECT_TRUE(t.jumps.empty());
  EXPECT_TRUE(t.stopped.empty());
  // Small displacement: roll ϑ = −h y/(d − h r) (dy/dϑ = (d − hr)/h, y toward +e2 = −lateral).
  const auto& p = t.points[t.points.size() / 2 + 1];
  EXPECT_NEAR(p.roll, -h * p.lateral / (c.semi_gauge - h * c.rolling_radius),
              1e-3 * std::abs(p.roll));
  // Under a small yaw ψ the contact leads by r tan(contact angle) ψ (first order).
  const double psi = 1e-3;
  const ContactFunctionTable yawed = functions.table(1e-4, 1e-4, psi);
  const auto& centre = yawed.points[1];
  EXPECT_NEAR(std::abs(centre.lead[0]), c.rolling_radius * h * psi,
              1e-3 * c.rolling_radius * h * psi);
  EXPECT_NEAR(centre.lead[0], -centre.lead[1], 1e-12);
}

}  // namespace

namespace {

// Local profiles without a track (the paper's setting): a cone on a knife edge. The contact
// stays on the edge, the wheel contact moves with the roll-corrected lateral displacement, and
// the rolling wheelset's Δr slope is 2h/(1 − r h/d) (docs/theory.md: the exact lateral velocity
// v ψ (1 − r h/d) against Klingel's conicity h).
TEST(ContactFunctionsLocal, ConeOnKnifeEdge) {
  const double r = 0.46, d = 0.75, h = 0.05;
  const ContactGeometry g = ContactGeometry::local(
      r, d, ProfileCurve(Line{0.0, h}, -0.05, 0.05, "cone"),
      ProfileCurve(CircularArc::through_origin(h, -1e-6), -4e-7, 4e-7, "knife"));
  const ContactFunctionTable t = ContactFunctions(g).table(2e-3, 1e-4);
  EXPECT_TRUE(t.stopped.empty()) << t.stopped;
  EXPECT_TRUE(t.jumps.empty());
  ASSERT_EQ(t.points.size(), 41u);
  for (const auto& p : t.points) {
    if (p.lateral == 0) continue;
    EXPECT_NEAR(p.delta_r / (2 * p.lateral), h / (1 - r * h / d), 1e-6 * h) << p.lateral;
    for (const Side side : kBothSides) {
      EXPECT_LT(std::abs(p.rail_y[index(side)]), 5e-7);  // on the edge
      // Local coordinates: wheel_s is χ itself.
      EXPECT_DOUBLE_EQ(p.wheel_s[index(side)], p.state.chi(side));
    }
  }
}

// With the S1002 and 60E1 splines split where their curvature jumps (the exact arcs, no
// ringing), the contact reaches the flange face at 1:20 through a fold whose competing dent
// exists only within a fraction of a micrometre of y: from the table point before it, Newton
// lands directly on the flange face at the next one, and neither point shows a penetration. The
// table must still report it as a jump, at the same y as a ten times finer table (the second
// method), and between jumps the contact must slide by less than 1 mm per 0.01 mm step.
TEST(ContactFunctionsFold, JumpHoppedByNewtonBetweenTablePointsIsReported) {
  TrackSetup setup;
  setup.rail_inclination = 1.0 / 20.0;
  const Track track(ProfileCurve::from_points(standard::S1002Wheel().sample(1e-4, true)),
                    ProfileCurve::from_points(standard::Rail60E1().sample(1e-4, true)), setup);
  const ContactFunctions functions(track, find_centred_contact(track));
  const auto jumps_near = [](const ContactFunctionTable& t, double y) {
    std::vector<double> out;
    for (const auto& j : t.jumps)
      if (std::abs(j.lateral - y) < 2e-5) out.push_back(j.lateral);
    return out;
  };
  const ContactFunctionTable coarse = functions.table(0.0064, 1e-5);
  const ContactFunctionTable fine = functions.table(0.0064, 1e-6);
  ASSERT_TRUE(coarse.stopped.empty()) << coarse.stopped;
  ASSERT_TRUE(fine.stopped.empty()) << fine.stopped;
  const std::vector<double> a = jumps_near(coarse, 6.3712e-3), b = jumps_near(fine, 6.3712e-3);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(a[0], b[0], 1e-6);
  for (std::size_t k = 1; k < coarse.points.size(); ++k) {
    bool jump_between = false;
    for (const auto& j : coarse.jumps)
      jump_between = jump_between || (j.lateral > coarse.points[k - 1].lateral - 1e-9 &&
                                      j.lateral < coarse.points[k].lateral + 1e-9);
    if (jump_between) continue;
    for (const Side side : kBothSides)
      EXPECT_LT(std::abs(coarse.points[k].wheel_s[index(side)] -
                         coarse.points[k - 1].wheel_s[index(side)]),
                1e-3)
          << "y = " << coarse.points[k].lateral;
  }
}

}  // namespace

namespace {

// A cone c_w = h χ on a knife-edge rail under yaw ψ. The edge is a line along e1, so the wheel
// normal at the contact is orthogonal to e1 (eq. 4, first row, which R1(ϑ) leaves unchanged):
// σ sin δ cos ψ + sin ψ c_w' = 0, i.e. sin δ = −σ h tan ψ exactly. The contact lead
// −(r − c_w) sin δ cos ψ is then σ h ρ sin ψ with ρ the rolling radius at the contact, and in the
// track frame x = lead − σ (d + χ) sin ψ (R3(ψ) of the point [a sin δ, σ(d + χ), a cos δ]): the
// left wheel (σ = +1) moves back by d sin ψ when the leading end turns toward the left rail.
// Checked at a constant yaw and under a yaw proportional to the shift (each point at its own ψ).
TEST(ContactFunctionsLocal, ConeOnKnifeEdgeLeadUnderYawInClosedForm) {
  const double r = 0.46, d = 0.75, h = 0.05;
  const ContactGeometry g = ContactGeometry::local(
      r, d, ProfileCurve(Line{0.0, h}, -0.05, 0.05, "cone"),
      ProfileCurve(CircularArc::through_origin(h, -1e-6), -4e-7, 4e-7, "knife"));
  const ContactFunctions functions(g);
  const double psi0 = 4e-3, per_metre = -2.4;  // 4 mrad, −2.4 mrad per mm
  for (const YawLaw law : {YawLaw{psi0, 0.0}, YawLaw{psi0, per_metre}}) {
    const ContactFunctionTable t = functions.table(2e-3, 1e-4, law);
    ASSERT_TRUE(t.stopped.empty()) << t.stopped;
    EXPECT_TRUE(t.jumps.empty());
    ASSERT_EQ(t.points.size(), 41u);
    for (const auto& p : t.points) {
      const double psi = psi0 + law.per_metre * p.lateral;
      EXPECT_NEAR(p.yaw, psi, 1e-15) << p.lateral;
      for (const Side side : kBothSides) {
        const auto k = index(side);
        const double sigma = lateral_sign(side);
        const double rho = r - h * p.wheel_s[k];  // local: wheel_s is χ
        const double lead = sigma * h * rho * std::sin(psi);
        EXPECT_NEAR(p.lead[k], lead, 1e-12) << p.lateral << " side " << index(side);
        EXPECT_NEAR(p.track_x[k], lead - sigma * (d + p.wheel_s[k]) * std::sin(psi), 1e-12);
        EXPECT_NEAR(p.rolling_radius[k], rho, 1e-12);
        // On the edge: y = ∓d (left at −d), at the edge's height.
        EXPECT_NEAR(p.track_y[k], -sigma * d, 5e-7);
        EXPECT_NEAR(p.track_z[k], 0.0, 5e-8);
      }
    }
  }
  // A constant yaw through the YawLaw gives the table of the constant-yaw call bit for bit.
  const ContactFunctionTable a = functions.table(2e-3, 1e-4, psi0);
  const ContactFunctionTable b = functions.table(2e-3, 1e-4, YawLaw{psi0, 0.0});
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].roll, b.points[i].roll);
    EXPECT_EQ(a.points[i].lead[0], b.points[i].lead[0]);
  }
  // One pose, continued from the centre: the table's point at the same y and ψ.
  const ContactFunctionPoint pose = functions.at_pose(1.5e-3, psi0);
  EXPECT_NEAR(pose.lead[0], h * (r - h * pose.wheel_s[0]) * std::sin(psi0), 1e-12);
  EXPECT_NEAR(pose.roll, a.points[35].roll, 1e-12);
}

// The smallest gap of a yawed state over the whole wheel: a 1 µm grid in χ, and at each χ the
// minimum over the angular position δ on the wheel by golden section (under yaw the lowest point
// of a wheel section is off the vertical plane through the axle: for the flange, by δ ≈
// c_w' ψ, worth up to 0.1 mm of height, so the δ = 0 scan of dense_min_gap would miss it).
double dense_min_gap_yawed(const ContactGeometry& g, const ContactState& s, Side side,
                           double exclude_chi) {
  double best = INFINITY;
  const auto& w = g.wheel[index(side)];
  const double phi = (std::sqrt(5.0) - 1) / 2;
  for (double chi = w.lower(); chi <= w.upper(); chi += 1e-6) {
    if (std::abs(chi - exclude_chi) < 1e-3) continue;
    double lo = -0.1, hi = 0.1;
    double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo);
    double fa = wheel_rail_gap(g, s, side, chi, a), fb = wheel_rail_gap(g, s, side, chi, b);
    for (int it = 0; it < 40; ++it) {
      if (fa < fb) {
        hi = b, b = a, fb = fa, a = hi - phi * (hi - lo), fa = wheel_rail_gap(g, s, side, chi, a);
      } else {
        lo = a, a = b, fa = fb, b = lo + phi * (hi - lo), fb = wheel_rail_gap(g, s, side, chi, b);
      }
    }
    best = std::min(best, std::min(fa, fb));
  }
  return best;
}

// S1002/UIC60 at 1:40 under the Manchester yaw law: no state of the table penetrates,
// and each jump is where an independent 1 µm scan of the whole wheel (at the jump's own yaw,
// minimised over δ) finds the competing contact touching: no penetration 2 µm before, a
// penetration 2 µm after.
TEST(ContactFunctions, S1002UnderYawPerMmJumpsWhereTwoContactsTouch) {
  const Pair pair = s1002_uic60(40.0);
  const ContactFunctions functions(pair.track, pair.centred);
  const YawLaw law{0.0, -2.4};
  const ContactFunctionTable t = functions.table(0.008, 1e-5, law);
  ASSERT_TRUE(t.stopped.empty()) << t.stopped;
  for (const auto& p : t.points) {
    EXPECT_GT(std::min(p.competing_gap[0], p.competing_gap[1]), -1e-10) << p.lateral;
    EXPECT_NEAR(p.yaw, -2.4 * p.lateral, 1e-15);
  }
  ASSERT_FALSE(t.jumps.empty());
  const auto& g = functions.solver().geometry();
  int checked = 0;
  for (const auto& j : t.jumps) {
    const auto before = std::find_if(t.points.rbegin(), t.points.rend(),
                                     [&](const auto& p) { return p.lateral < j.lateral; });
    if (j.lateral < 0 || before == t.points.rend()) continue;
    const double ya = j.lateral - 2e-6, yb = j.lateral + 2e-6;
    const ContactState a = functions.solver().solve_at_lateral(-ya, law.at(ya), before->state);
    ASSERT_TRUE(a.ok());
    const ContactState b = functions.solver().solve_at_lateral(-yb, law.at(yb), a);
    EXPECT_GT(dense_min_gap_yawed(g, a, j.side, a.chi(j.side)), -1e-12) << j.lateral;
    if (!b.ok()) continue;  // a fold: the old branch ends
    EXPECT_LT(dense_min_gap_yawed(g, b, j.side, b.chi(j.side)), 0.0) << j.lateral;
    ++checked;
  }
  std::printf("A-2.2 yaw law: %zu jumps, %d checked by the dense scan\n", t.jumps.size(), checked);
}

}  // namespace

}  // namespace test_contact_functions
