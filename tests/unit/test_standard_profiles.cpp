// Tests of wheelset/standard_profiles.hpp against the characteristic dimensions of the analytic
// definitions (EN 13715 S1002, EN 13674-1 60E1/54E1, EN 15302 reference profiles), not against
// the generated files (tests/validation/test_generated_profiles.cpp checks those).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../support/profile_probes.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/profile/standard.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_standard_profiles {

namespace {

using wheelset::standard::AnalyticProfile;
using wheelset::standard::En15302RailA;
using wheelset::standard::En15302Wheel;
using wheelset::standard::Rail54E1;
using wheelset::standard::Rail60E1;
using wheelset::standard::S1002Wheel;
using wheelset::standard::Section;

constexpr double mm = 1e-3;

// Height [mm] at s [mm].
using wheelset::test_support::bisect;
using wheelset::test_support::central_difference;
using wheelset::test_support::F;

// Value and slope jumps at each junction, from the two sections meeting there [mm].
struct Jump {
  double at_mm, value_mm, slope;
};
std::vector<Jump> jumps(const AnalyticProfile& p) {
  std::vector<Jump> out;
  const auto& s = p.sections();
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double x = s[i].begin_mm;
    out.push_back(
        {x, s[i].height_mm(x) - s[i - 1].height_mm(x), s[i].slope(x) - s[i - 1].slope(x)});
  }
  return out;
}

std::vector<std::shared_ptr<AnalyticProfile>> all_profiles() {
  return {std::make_shared<S1002Wheel>(),
          std::make_shared<S1002Wheel>(S1002Wheel::Variant::kPublished),
          std::make_shared<Rail60E1>(),
          std::make_shared<Rail60E1>(Rail60E1::Layout::kJunction10_228),
          std::make_shared<Rail54E1>(),
          std::make_shared<En15302Wheel>(En15302Wheel::Variant::kA),
          std::make_shared<En15302Wheel>(En15302Wheel::Variant::kB),
          std::make_shared<En15302Wheel>(En15302Wheel::Variant::kH),
          std::make_shared<En15302Wheel>(En15302Wheel::Variant::kI),
          std::make_shared<En15302Wheel>(En15302Wheel::Variant::kC),
          std::make_shared<En15302RailA>()};
}

// ---------------------------------------------------------------------------------------------
// S1002

TEST(S1002, DomainAndJunctions) {
  const S1002Wheel w;
  EXPECT_EQ(w.variant(), S1002Wheel::Variant::kBlended);  // the default
  EXPECT_DOUBLE_EQ(w.lower(), -0.070);
  EXPECT_DOUBLE_EQ(w.upper(), 0.060);
  const S1002Wheel published(S1002Wheel::Variant::kPublished);
  EXPECT_EQ(published.variant(), S1002Wheel::Variant::kPublished);
  EXPECT_TRUE(published.blends().empty());
  const std::vector<double> expected{-62.764705882, -49.662510381, -39.764473993, -38.426669071,
                                     -35.0,         -26.0,         32.15796};
  const auto jp = published.junctions();
  ASSERT_EQ(jp.size(), expected.size());
  for (std::size_t i = 0; i < jp.size(); ++i) EXPECT_NEAR(jp[i] / mm, expected[i], 1e-12);
  // blended: the junctions -35 and -26 are replaced by the ends of their blend windows
  const std::vector<double> expected_blended{-62.764705882, -49.662510381, -39.764473993,
                                             -38.426669071, -37.0,         -33.0,
                                             -28.0,         -24.0,         32.15796};
  const auto j = w.junctions();
  ASSERT_EQ(j.size(), expected_blended.size());
  for (std::size_t i = 0; i < j.size(); ++i) EXPECT_NEAR(j[i] / mm, expected_blended[i], 1e-12);
  EXPECT_NE(w.name(), published.name());
  EXPECT_TRUE(std::isnan(w.height(-0.0701)));
  EXPECT_TRUE(std::isnan(w.height(0.0601)));
  // the flange back R20.5 has a vertical tangent at the back face
  EXPECT_TRUE(std::isinf(w.slope(-0.070)));
  EXPECT_GT(w.slope(-0.070), 0.0);
  EXPECT_FALSE(w.name().empty());
}

TEST(S1002, FlangeHeightIs28AtMinus55AndIsTheMaximum) {
  const S1002Wheel w;
  EXPECT_NEAR(F(w, -55.0), 28.000, 5e-4);
  EXPECT_NEAR(w.slope(-0.055), 0.0, 1e-12);
  for (double s = -70.0; s <= 60.0; s += 0.01) EXPECT_LE(F(w, s), F(w, -55.0) + 1e-12) << s;
}

// Flange thickness: measured at F = 10 mm, from the back face at s = -70.
double s1002_flange_point(const S1002Wheel& w, double height_mm) {
  return bisect([&](double s) { return F(w, s) - height_mm; }, -55.0, -30.0);
}

TEST(S1002, FlangeThickness32_5At10mmHeight) {
  const S1002Wheel w;
  EXPECT_NEAR(F(w, -37.5), 10.000, 5e-4);
  const double s10 = s1002_flange_point(w, 10.0);
  EXPECT_NEAR(s10, -37.500, 5e-4);
  EXPECT_NEAR(s10 - (-70.0), 32.5, 5e-4);
}

// qR (EN 15313, UIC 510-2; the flange-flank steepness measure, limit 6.5 mm in EBO § 21 Anl. 6):
// the lateral distance between the point of the flange face at the flange thickness height
// (F = 10 mm above the running circle) and the point of the flange face 2 mm below the flange
// tip (F = Sh - 2 = 26 mm for the 28 mm flange). The public sources found only named qR as the
// flank measure; this definition gives the published 10.79 mm (10.794).
TEST(S1002, QrIs10_79) {
  const S1002Wheel w;
  const double flange_height = F(w, -55.0);
  const double s10 = s1002_flange_point(w, 10.0);
  const double s_tip2 = s1002_flange_point(w, flange_height - 2.0);
  const double qR = s10 - s_tip2;
  std::printf("S1002 qR = %.6f mm (points at s = %.6f and %.6f)\n", qR, s_tip2, s10);
  EXPECT_NEAR(qR, 10.79, 5e-3);
}

TEST(S1002, FlangeAngleIs70Degrees) {
  const S1002Wheel w;
  const double pi = std::acos(-1.0);
  // section E (flange flank) is the straight line -AE - BE s
  for (double s : {-39.7, -39.0, -38.5}) {
    EXPECT_NEAR(w.slope(s * mm), -2.747477419, 1e-12);
    EXPECT_NEAR(std::atan(-w.slope(s * mm)) * 180.0 / pi, 70.000, 5e-4);
  }
}

TEST(S1002, OuterBevelStartsAt32_158) {
  const S1002Wheel w;
  EXPECT_NEAR(w.junctions().back() / mm, 32.158, 5e-4);
  EXPECT_NEAR(F(w, 32.15796), -0.780, 5e-4);
  EXPECT_NEAR(w.slope(0.045), -0.066666667, 1e-12);  // bevel 1:15
}

TEST(S1002, TreadSlopes) {
  const S1002Wheel w;
  EXPECT_NEAR(w.slope(0.0), -0.0336, 1e-4);
  for (double s : {13.0, 14.0, 15.0}) EXPECT_NEAR(w.slope(s * mm), -0.009, 1e-3);
  EXPECT_NEAR(w.slope(0.030), -0.057, 1e-3);
  EXPECT_NEAR(F(w, 0.0), 0.0, 1e-12);  // AB = 0: the taping line is on the nominal circle
}

// The published polynomial coefficients leave small value jumps at s = -35 (R13 arc / flange
// root) and s = -26 (flange root / tread); the published variant keeps them.
TEST(S1002, PublishedJunctionContinuity) {
  const S1002Wheel w(S1002Wheel::Variant::kPublished);
  for (const Jump& j : jumps(w)) {
    std::printf("S1002 junction s = %14.9f: value jump % .3e mm, slope jump % .3e\n", j.at_mm,
                j.value_mm, j.slope);
    if (j.at_mm == -35.0) {
      EXPECT_NEAR(j.value_mm, -1.18e-4, 0.01e-4);
    } else if (j.at_mm == -26.0) {
      EXPECT_NEAR(j.value_mm, 3.65e-5, 0.01e-5);
    } else {
      EXPECT_LT(std::abs(j.value_mm), 1e-6) << j.at_mm;
    }
    EXPECT_LT(std::abs(j.slope), 1e-5) << j.at_mm;
  }
}

// The degree-9 smoothstep of the blends: 0 -> 1, symmetric, derivatives 1 and 2 exact, and the
// derivatives of order 1 to 4 vanish at both ends (b' = O(t^4), b'' = O(t^3)).
TEST(S1002Blend, Smoothstep) {
  const auto b = [](double t, int order = 0) { return Section::smoothstep(t, order); };
  EXPECT_EQ(b(0.0), 0.0);
  EXPECT_EQ(b(1.0), 1.0);
  EXPECT_EQ(b(-0.5), 0.0);
  EXPECT_EQ(b(1.5), 1.0);
  EXPECT_NEAR(b(0.5), 0.5, 1e-15);
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    // the polynomial as published in the brief, term by term
    const double p = 126 * std::pow(t, 5) - 420 * std::pow(t, 6) + 540 * std::pow(t, 7) -
                     315 * std::pow(t, 8) + 70 * std::pow(t, 9);
    EXPECT_NEAR(b(t), p, 1e-12) << t;  // the term-by-term sum has rounding ~1e-13 near t = 1
    EXPECT_NEAR(b(t) + b(1.0 - t), 1.0, 1e-14) << t;
    if (t > 0.02 && t < 0.98) {
      const double h = 1e-4;
      EXPECT_NEAR(central_difference([&](double u) { return b(u); }, t, h), b(t, 1), 1e-9) << t;
      EXPECT_NEAR(central_difference([&](double u) { return b(u, 1); }, t, h), b(t, 2), 1e-8) << t;
    }
  }
  EXPECT_NEAR(b(0.5, 1), 630.0 / 256.0, 1e-14);
  for (double t : {1e-3, 1e-2, 0.05}) {
    EXPECT_LE(std::abs(b(t, 1)), 630.0 * std::pow(t, 4)) << t;
    EXPECT_LE(std::abs(b(1.0 - t, 1)), 630.0 * std::pow(t, 4) * (1 + 1e-9)) << t;
    EXPECT_LE(std::abs(b(t, 2)), 2520.0 * std::pow(t, 3)) << t;
    EXPECT_LE(std::abs(b(1.0 - t, 2)), 2520.0 * std::pow(t, 3) * (1 + 1e-9)) << t;
  }
  EXPECT_THROW(b(0.5, 5), wheelset::InputError);  // orders 3, 4: test_analytic_curve.cpp
}

// The blend windows, the change against the published sections, and the exact identity outside.
TEST(S1002Blend, WithinTheJumpInTheWindowAndIdenticalOutside) {
  const S1002Wheel w;
  const S1002Wheel published(S1002Wheel::Variant::kPublished);
  const double half = S1002Wheel::kBlendHalfWidthMm;
  EXPECT_EQ(half, 2.0);
  ASSERT_EQ(w.blends().size(), 2u);
  const std::vector<Jump> published_jumps = jumps(published);
  for (const auto& blend : w.blends()) {
    EXPECT_EQ(blend.half_width_mm, half);
    double jump = 0.0;
    for (const Jump& j : published_jumps)
      if (j.at_mm == blend.at_mm) jump = j.value_mm;
    EXPECT_EQ(blend.jump_mm, jump);
    double worst = 0.0;
    const double a = blend.at_mm - half, b = blend.at_mm + half;
    for (double s = a; s <= b + 1e-12; s += 1e-3) {
      const double change = std::abs(F(w, s) - F(published, s));
      EXPECT_LE(change, std::abs(jump)) << "at s = " << s;
      worst = std::max(worst, change);
    }
    std::printf(
        "S1002 blend at s = %g over [%g, %g]: jump % .3e mm, largest change %.3e mm "
        "(reported %.3e)\n",
        blend.at_mm, a, b, jump, worst, blend.max_change_mm);
    EXPECT_LE(blend.max_change_mm, std::abs(jump));
    EXPECT_NEAR(blend.max_change_mm, worst, 1e-3 * std::abs(jump));
    // the numbers documented in standard_profiles.hpp and the CSV header
    EXPECT_NEAR(blend.max_change_mm, 0.5 * std::abs(jump), 0.01 * std::abs(jump));
  }
  EXPECT_EQ(w.blends()[0].at_mm, -35.0);
  EXPECT_NEAR(w.blends()[0].max_change_mm, 5.92e-5, 0.01e-5);
  EXPECT_EQ(w.blends()[1].at_mm, -26.0);
  EXPECT_NEAR(w.blends()[1].max_change_mm, 1.83e-5, 0.01e-5);

  // outside the windows (their ends included) value, slope and F'' are the published ones, bit
  // for bit
  const auto inside = [&](double s) {
    for (const auto& blend : w.blends())
      if (s > blend.at_mm - half && s < blend.at_mm + half) return true;
    return false;
  };
  int compared = 0;
  std::vector<double> positions;
  for (double s = -70.0; s <= 60.0; s += 0.0137) positions.push_back(s);
  for (double s : {-37.0, -33.0, -28.0, -24.0, 60.0}) positions.push_back(s);
  for (double s : positions) {
    if (inside(s)) continue;
    const double x = s * mm;
    EXPECT_EQ(w.height(x), published.height(x)) << s;
    if (s > -70.0) {
      EXPECT_EQ(w.slope(x), published.slope(x)) << s;
      EXPECT_EQ(w.second_derivative(x), published.second_derivative(x)) << s;
    }
    ++compared;
  }
  EXPECT_GT(compared, 8000);
}

// Value, slope and F'' continuous across the window ends: the sections meeting there agree at the
// junction, and so do the one-sided limits of the profile (quadratic extrapolation from three
// points 0.2 um apart on each side, truncation ~d^3). The same check finds the published jumps.
TEST(S1002Blend, C2AcrossTheWindowEnds) {
  const S1002Wheel w;
  const auto& sections = w.sections();
  int blends = 0;
  for (std::size_t i = 0; i < sections.size(); ++i) {
    if (sections[i].kind != Section::Kind::kBlend) continue;
    ++blends;
    ASSERT_GT(i, 0u);
    ASSERT_LT(i + 1, sections.size());
    const Section &before = sections[i - 1], &blend = sections[i], &after = sections[i + 1];
    EXPECT_EQ(blend.end_mm - blend.begin_mm, 2.0 * S1002Wheel::kBlendHalfWidthMm);
    for (const auto& [x, l, r] :
         {std::tuple{blend.begin_mm, &before, &blend}, std::tuple{blend.end_mm, &blend, &after}}) {
      const double values[3][2] = {{l->height_mm(x), r->height_mm(x)},
                                   {l->slope(x), r->slope(x)},
                                   {l->second_derivative_mm(x), r->second_derivative_mm(x)}};
      for (const auto& v : values)
        EXPECT_NEAR(v[0], v[1], 1e-9 * std::max(std::abs(v[0]), 1e-3)) << "at s = " << x;
    }
  }
  EXPECT_EQ(blends, 2);

  // one-sided limits of the order-th derivative [mm units] at s from three points on each side
  const auto limits = [](const AnalyticProfile& p, double s, int order) {
    const auto f = [&](double t) {
      const double x = t * mm;
      return order == 0 ? p.height(x) / mm : order == 1 ? p.slope(x) : p.second_derivative(x) * mm;
    };
    const double d = 2e-4;  // [mm]
    const double left = 3 * f(s - d) - 3 * f(s - 2 * d) + f(s - 3 * d);
    const double right = 3 * f(s + d) - 3 * f(s + 2 * d) + f(s + 3 * d);
    return std::pair{left, right};
  };
  // largest relative mismatch of the limits over value, slope and F''
  const auto mismatch = [&](const AnalyticProfile& p, double s) {
    double worst = 0.0;
    for (int order = 0; order <= 2; ++order) {
      const auto [left, right] = limits(p, s, order);
      worst = std::max(worst, std::abs(left - right) / std::max(std::abs(left), 1e-3));
    }
    return worst;
  };
  for (double s : {-37.0, -33.0, -28.0, -24.0, -35.0, -26.0}) {
    std::printf("S1002 blended at s = %g: one-sided limits of F, F', F'' agree to %.1e\n", s,
                mismatch(w, s));
    // inside a window (s = -35, -26) b'' (zr - zl) / (2w)^2 carries the value rounding of the
    // flange-root polynomial (~1e-11 mm) into F'' (measured 2e-10 there): allow 1e-8
    EXPECT_LT(mismatch(w, s), s == -35.0 || s == -26.0 ? 1e-8 : 1e-9) << s;
  }
  const S1002Wheel published(S1002Wheel::Variant::kPublished);
  EXPECT_GT(mismatch(published, -35.0), 1e-6);
  EXPECT_GT(mismatch(published, -26.0), 1e-6);
}

// The blend changes the curvature (F'') by well under 1 % of the published one: 0.07 % in
// [-37, -33], 0.29 % in [-28, -24].
TEST(S1002Blend, SecondDerivativeCloseToThePublished) {
  const S1002Wheel w;
  const S1002Wheel published(S1002Wheel::Variant::kPublished);
  for (const auto& blend : w.blends()) {
    double worst = 0.0;
    for (double s = blend.at_mm - blend.half_width_mm; s <= blend.at_mm + blend.half_width_mm;
         s += 1e-3) {
      const double a = w.second_derivative(s * mm), p = published.second_derivative(s * mm);
      worst = std::max(worst, std::abs(a - p) / std::abs(p));
    }
    std::printf("S1002 blend at s = %g: largest relative change of F'' %.3e\n", blend.at_mm, worst);
    EXPECT_LT(worst, 5e-3) << blend.at_mm;
  }
}

// The real target: the C4 quintic interpolating spline of the samples (what every user of
// profiles/S1002.csv builds) follows the analytic F'' of the blended profile through the former
// jumps, while for the published profile it rings at them. Checked within +-1.5 mm of s = -35 and
// -26, i.e. 0.5 mm (at least 5 samples) inside the window ends, on a 1 um grid.
// Bound 1e-4 (relative to the local F''), stricter than 2 %: on smooth parts the spline's F''
// error is ~1e-6 (its h^4 convergence at 0.1 mm sampling); through the blends it is measured at
// 4e-7, so 1e-4 leaves a wide margin, yet it is tight enough to notice a blend too sharp for the
// sampling (a 0.5 mm half width reaches 1.1e-4 near its window ends). The published steps give
// 21 % and 34 %, far above even 2 %.
double spline_error_near(const AnalyticProfile& p, double at_mm, double reach_mm,
                         double* where_mm = nullptr) {
  const auto samples = p.sample();
  const auto spline = wheelset::ProfileCurve::from_points(samples);
  double worst = 0.0;
  for (double s = at_mm - reach_mm; s <= at_mm + reach_mm + 1e-12; s += 1e-3) {
    const double exact = p.second_derivative(s * mm);
    const double e = std::abs(spline.derivative(s * mm, 2) - exact) / std::abs(exact);
    if (e > worst) {
      worst = e;
      if (where_mm) *where_mm = s;
    }
  }
  return worst;
}

TEST(S1002Blend, SplineCurvatureHasNoSpikeAtTheFormerJumps) {
  const S1002Wheel w;
  const S1002Wheel published(S1002Wheel::Variant::kPublished);
  const double reach = S1002Wheel::kBlendHalfWidthMm - 0.5;  // 1.5 mm
  // at least 5 samples between the checked range and each window end
  const auto samples = w.sample();
  for (double at : {-35.0, -26.0}) {
    for (double end : {at - S1002Wheel::kBlendHalfWidthMm, at + S1002Wheel::kBlendHalfWidthMm}) {
      int between = 0;
      const double lo = std::min(end, at + (end < at ? -reach : reach));
      const double hi = std::max(end, at + (end < at ? -reach : reach));
      for (double y : samples.lateral) between += (y / mm > lo && y / mm < hi) ? 1 : 0;
      EXPECT_GE(between, 5) << "near " << end;
    }
  }
  const double bound = 1e-4;
  for (double at : {-35.0, -26.0}) {
    double where_blended = 0.0, where_published = 0.0;
    const double blended = spline_error_near(w, at, reach, &where_blended);
    const double unblended = spline_error_near(published, at, reach, &where_published);
    std::printf(
        "S1002 spline F'' within +-%.1f mm of s = %g: largest relative error %.3e (at %.3f) "
        "blended, %.3e (at %.3f) published; F'' there %.2f 1/m\n",
        reach, at, blended, where_blended, unblended, where_published,
        published.second_derivative(where_published * mm));
    EXPECT_LT(blended, bound) << "at s = " << at;
    EXPECT_GT(unblended, 0.02) << "at s = " << at;  // the spike: the check can fail
  }
}

// The blend construction refuses windows that do not fit or leave an arc.
TEST(S1002Blend, RejectsWindowsThatDoNotFit) {
  using wheelset::standard::blend_value_jumps;
  const auto sections = S1002Wheel::published_sections();
  EXPECT_NO_THROW(blend_value_jumps(sections, 2.0, 1e-6));
  // D (R13 arc) starts at -38.43: a 4 mm half width reaches beyond it
  EXPECT_THROW(blend_value_jumps(sections, 4.0, 1e-6), wheelset::InputError);
  // a section between two blended junctions must keep a part of its own
  const std::vector<Section> steps{Section::polynomial(0.0, 1.0, {0.0}),
                                   Section::polynomial(1.0, 2.0, {1.0}),
                                   Section::polynomial(2.0, 3.0, {0.0})};
  EXPECT_EQ(blend_value_jumps(steps, 0.4, 1e-6).size(), 5u);
  EXPECT_THROW(blend_value_jumps(steps, 0.5, 1e-6), wheelset::InputError);
  EXPECT_THROW(blend_value_jumps(sections, 0.0, 1e-6), wheelset::InputError);
  // a threshold above both jumps blends nothing
  EXPECT_EQ(blend_value_jumps(sections, 2.0, 1e-3).size(), sections.size());
  // an arc cannot be extended beyond its vertical tangent
  const Section arc = Section::arc(-1.0, 0.0, 0.0, 0.0, 1.0, -1);
  const Section line = Section::polynomial(0.0, 1.0, {0.1});
  EXPECT_THROW(Section::blend(arc, line, -0.5, 1.5), wheelset::InputError);
  EXPECT_NO_THROW(Section::blend(arc, line, -0.5, 0.5));
  EXPECT_THROW(Section::blend(arc, line, 0.5, 0.5), wheelset::InputError);
}

// ---------------------------------------------------------------------------------------------
// 60E1 / 54E1

struct Point {
  double y, z;
};

void expect_rail_head(const AnalyticProfile& rail, double head_width_mm) {
  const auto j = rail.junctions();
  ASSERT_EQ(j.size(), 6u);
  const double width = (j.back() - j.front()) / mm;
  std::printf("%s: head width at the R13/flank tangency %.6f mm\n", rail.name().c_str(), width);
  EXPECT_NEAR(width, head_width_mm, 5e-4);
  // arcs tangent at every junction (continuous value and slope)
  for (const Jump& jump : jumps(rail)) {
    EXPECT_LT(std::abs(jump.value_mm), 1e-9) << jump.at_mm;
    EXPECT_LT(std::abs(jump.slope), 1e-5) << jump.at_mm;
  }
  // top of the crown at the origin, symmetric head
  EXPECT_NEAR(rail.height(0.0), 0.0, 1e-15);
  EXPECT_NEAR(rail.slope(0.0), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(rail.lower(), -rail.upper());
  for (double y = 0.0; y <= rail.upper() / mm; y += 0.05) {
    EXPECT_NEAR(rail.height(y * mm), rail.height(-y * mm), 1e-15) << y;
    EXPECT_NEAR(rail.slope(y * mm), -rail.slope(-y * mm), 1e-12) << y;
  }
  // flanks 1:20 to the vertical down to z = -20 mm
  EXPECT_NEAR(rail.height(rail.lower()) / mm, -20.0, 1e-9);
  EXPECT_NEAR(rail.height(rail.upper()) / mm, -20.0, 1e-9);
  EXPECT_NEAR(rail.slope(rail.upper() - 0.1 * mm), -20.0, 1e-9);
  EXPECT_NEAR(rail.slope(rail.lower() + 0.1 * mm), 20.0, 1e-9);
}

void expect_point_on_profile(const AnalyticProfile& rail, Point p, double tol_mm) {
  EXPECT_NEAR(F(rail, p.y), p.z, tol_mm) << "at y = " << p.y;
  EXPECT_NEAR(F(rail, -p.y), p.z, tol_mm) << "at y = " << -p.y;
}

// The table of profiles.md; our construction (junction y given, centres from tangency) matches
// it to 2e-5 mm: the table is rounded to 5 decimals.
TEST(Rail60E1, Layout10_5MatchesPublishedTable) {
  const Rail60E1 rail;
  EXPECT_EQ(rail.layout(), Rail60E1::Layout::kJunction10_5);
  expect_rail_head(rail, 72.0);
  const double tol = 2e-5;
  const auto j = rail.junctions();
  EXPECT_NEAR(j[3] / mm, 10.5, 1e-12);
  EXPECT_NEAR(j[4] / mm, 25.98797, 1e-12);
  EXPECT_NEAR(j[5] / mm, 35.99996, tol);
  expect_point_on_profile(rail, {10.5, -0.18381}, tol);
  expect_point_on_profile(rail, {25.98797, -2.25315}, tol);
  EXPECT_NEAR(F(rail, j[5] / mm), -14.25972, tol);  // R13/flank tangency
  const auto& s = rail.sections();                  // flank, R13, R80, R300, R80, R13, flank
  EXPECT_NEAR(s[3].centre_lateral_mm, 0.0, 1e-15);
  EXPECT_NEAR(s[3].centre_vertical_mm, -300.0, 1e-15);
  // centres: the largest residual is the R80 centre's y, 7.700000 against 7.70002
  const double centre_tol = 3e-5;
  EXPECT_NEAR(s[4].centre_lateral_mm, 7.70002, centre_tol);
  EXPECT_NEAR(s[4].centre_vertical_mm, -80.13479, centre_tol);
  EXPECT_NEAR(s[5].centre_lateral_mm, 23.01618, centre_tol);
  EXPECT_NEAR(s[5].centre_vertical_mm, -14.90891, centre_tol);
  EXPECT_NEAR(s[2].centre_lateral_mm, -7.70002, centre_tol);
  EXPECT_NEAR(s[1].centre_lateral_mm, -23.01618, centre_tol);
  EXPECT_EQ(s[3].radius_mm, 300.0);
  EXPECT_EQ(s[4].radius_mm, 80.0);
  EXPECT_EQ(s[5].radius_mm, 13.0);
}

TEST(Rail60E1, Layout10_228MatchesPublishedTranscription) {
  const Rail60E1 rail(Rail60E1::Layout::kJunction10_228);
  expect_rail_head(rail, 72.0);
  const double tol = 2e-5;
  const auto j = rail.junctions();
  EXPECT_NEAR(j[3] / mm, 10.228, 1e-12);
  EXPECT_NEAR(j[4] / mm, 26.0265, 1e-12);
  expect_point_on_profile(rail, {26.0265, -2.30252}, tol);
  const auto& s = rail.sections();
  EXPECT_NEAR(s[4].centre_lateral_mm, 7.50053, tol);
  EXPECT_NEAR(s[4].centre_vertical_mm, -80.12790, tol);
  EXPECT_NEAR(s[5].centre_lateral_mm, 23.01603, tol);
  EXPECT_NEAR(s[5].centre_vertical_mm, -14.94915, tol);
  // the two layouts differ by a few hundredths of a mm on the crown
  EXPECT_GT(std::abs(F(rail, 18.0) - F(Rail60E1(), 18.0)), 1e-3);
}

TEST(Rail54E1, HeadWidth70AndTangency) {
  const Rail54E1 rail;
  expect_rail_head(rail, 70.0);
  const auto j = rail.junctions();
  EXPECT_NEAR(j[3] / mm, 10.012, 1e-12);
  EXPECT_NEAR(j[4] / mm, 24.8635, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// EN 15302 reference profiles

// The constants are published to 4-6 digits, so the sections meet only to about 1e-3 mm
// (largest: 8.2e-4 mm at the R20 / flange line boundary of wheels B and H).
TEST(En15302Wheel, ContinuityAtSectionBoundaries) {
  for (auto v : {En15302Wheel::Variant::kA, En15302Wheel::Variant::kB, En15302Wheel::Variant::kH,
                 En15302Wheel::Variant::kI}) {
    const En15302Wheel w(v);
    EXPECT_EQ(w.variant(), v);
    EXPECT_DOUBLE_EQ(w.lower(), -0.070);
    EXPECT_DOUBLE_EQ(w.upper(), 0.065);
    double worst = 0.0;
    for (const Jump& j : jumps(w)) {
      EXPECT_LT(std::abs(j.value_mm), 2e-3) << w.name() << " at s = " << j.at_mm;
      worst = std::max(worst, std::abs(j.value_mm));
    }
    std::printf("%s: largest value jump %.3e mm\n", w.name().c_str(), worst);
  }
}

TEST(En15302Wheel, NominalCircleAndFlangeHeight) {
  for (auto v : {En15302Wheel::Variant::kA, En15302Wheel::Variant::kB, En15302Wheel::Variant::kH,
                 En15302Wheel::Variant::kI}) {
    const En15302Wheel w(v);
    EXPECT_NEAR(F(w, 0.0), 0.0, 1e-4) << w.name();
    EXPECT_NEAR(F(w, -55.0), 28.0, 1e-3) << w.name();
    EXPECT_NEAR(w.slope(-0.0393), -2.7475, 1e-12) << w.name();  // flange line
  }
  // wheel A: its R345 tread arc passes through the nominal circle at s = 0 (to 1e-5 mm)
  EXPECT_NEAR(F(En15302Wheel(En15302Wheel::Variant::kA), 0.0), 0.0, 1e-5);
}

// Wheel I: the flange line is derived (slope -2.7475, tangent to the R20 arc); it then meets the
// published R14 arc at the published boundary s = -39.0486 to 5e-6 mm, which confirms it.
TEST(En15302Wheel, WheelIDerivedFlangeLine) {
  const En15302Wheel w(En15302Wheel::Variant::kI);
  const auto& s = w.sections();
  ASSERT_EQ(s[3].begin_mm, s[2].end_mm);
  EXPECT_NEAR(s[3].begin_mm, -39.7644, 1e-4);
  EXPECT_EQ(s[4].begin_mm, -39.0486);
  EXPECT_LT(std::abs(s[4].height_mm(-39.0486) - s[3].height_mm(-39.0486)), 1e-5);
  EXPECT_LT(std::abs(s[3].slope(s[3].begin_mm) - s[2].slope(s[3].begin_mm)), 1e-12);
}

// Wheel C (EN 15302:2021 Annex I.4, standard.hpp): the published constants meet to 7e-5 mm in
// value; in slope the tangent junctions meet to 7e-4 (the flange-back line / R10 at -69.4027,
// published 7.11537) or 2e-5, and the published kinks are where the definition puts them: the two
// tip arcs at -59.5 (0 against -0.0553), flat / 1:10 at 29, 1:10 / 1:1 at 59.
TEST(En15302Wheel, WheelCSectionsAndKinks) {
  const En15302Wheel w(En15302Wheel::Variant::kC);
  EXPECT_EQ(En15302Wheel::letter(w.variant()), 'C');
  EXPECT_DOUBLE_EQ(w.lower(), -0.070);
  EXPECT_DOUBLE_EQ(w.upper(), 0.065);
  const std::vector<std::pair<double, double>> kinks{{-59.5, -0.0553}, {29.0, -0.1}, {59.0, -0.9}};
  const auto js = jumps(w);
  ASSERT_EQ(js.size(), 9u);
  for (const Jump& j : js) {
    EXPECT_LT(std::abs(j.value_mm), 7e-5) << "s = " << j.at_mm;
    double kink = 0.0;
    for (const auto& [at, slope] : kinks)
      if (j.at_mm == at) kink = slope;
    const double tolerance = j.at_mm == -69.4027 ? 8e-4 : kink != 0.0 ? 1e-4 : 2e-5;
    EXPECT_NEAR(j.slope, kink, tolerance) << "s = " << j.at_mm;
  }
}

// Wheel C's characteristic points from its definition: nominal circle at s = 0, flange top 30 mm
// high at s = -59.5 (the R10 tip), the flat tread F = -0.54742374 on [19, 29], back face at -70.
TEST(En15302Wheel, WheelCNominalCircleAndFlange) {
  const En15302Wheel w(En15302Wheel::Variant::kC);
  EXPECT_NEAR(F(w, 0.0), 0.0, 1e-5);
  EXPECT_NEAR(F(w, -59.5), 30.00006, 5e-6);
  for (double s = -69.0; s < -45.0; s += 0.5) EXPECT_LE(F(w, s), 30.00006 + 1e-9) << s;
  EXPECT_NEAR(F(w, 24.0), -0.54742374, 1e-12);
  EXPECT_NEAR(w.slope(-0.0425), -2.47508685, 1e-12);  // flank line
  EXPECT_NEAR(F(w, -70.0), 21.39173 - 7.11537 * (70.0 - 69.40268), 1e-9);
}

TEST(En15302RailA, ArcsMeetAndOrientation) {
  const En15302RailA rail;
  EXPECT_NEAR(rail.lower() / mm, -32.6340, 1e-12);
  EXPECT_NEAR(rail.upper() / mm, 39.2705, 1e-12);
  for (const Jump& j : jumps(rail)) {
    EXPECT_LT(std::abs(j.value_mm), 2e-5) << j.at_mm;  // published to 5-6 digits
    EXPECT_LT(std::abs(j.slope), 1e-6) << j.at_mm;
  }
  EXPECT_NEAR(F(rail, 0.0), 0.0, 1e-5);  // the origin is on the crown
  // z up: the standard's 15.899044 - sqrt(13^2 - (y + 19.63949)^2) is the depth below the origin
  const double u = -32.5 + 19.63949;
  EXPECT_NEAR(F(rail, -32.5), -(15.899044 - std::sqrt(169.0 - u * u)), 1e-12);
  // pre-inclined 1:20 toward the track centre: the gauge side (negative y) is lower
  EXPECT_GT(rail.slope(0.0), 0.04);
  EXPECT_LT(F(rail, -30.0), F(rail, 30.0));
  EXPECT_NEAR(F(rail, 14.29829), 80.0 - 79.508225, 1e-9);  // highest point, on the field R80
}

// ---------------------------------------------------------------------------------------------
// All profiles: derivatives and sampling

bool in_blend(const AnalyticProfile& p, double x_mm) {
  for (const Section& s : p.sections())
    if (s.kind == Section::Kind::kBlend && x_mm >= s.begin_mm && x_mm <= s.end_mm) return true;
  return false;
}

TEST(AllProfiles, SlopeAndCurvatureAgreeWithFiniteDifferences) {
  for (const auto& p : all_profiles()) {
    const auto j = p->junctions();
    const double a = p->lower() / mm, b = p->upper() / mm;
    int checked = 0;
    for (double x = a + 0.25; x < b - 0.25; x += 0.0731) {
      bool near_junction = false;
      for (double xj : j) near_junction = near_junction || std::abs(x - xj / mm) < 0.01;
      if (near_junction) continue;
      // h = 0.1 um: the rounding of the flange-root polynomial (coefficients up to 4e3,
      // cancelling to ~10) is ~1e-11 mm, so a smaller step would measure rounding noise
      const double y = x * mm, h = 1e-7;  // [m]
      const double fd = central_difference([&](double t) { return p->height(t); }, y, h);
      const double slope = p->slope(y);
      EXPECT_NEAR(fd, slope, 1e-6 * (1.0 + std::abs(slope))) << p->name() << " at " << x;
      // in a blend (1 - b) zl + b zr the value rounding of the two formulas enters the slope
      // through b' (zr - zl) / (2w), about 1e-11 (flange root) / 4 mm: difference the slope
      // over 1 um there, so that its rounding stays below the tolerance
      const double h2 = in_blend(*p, x) ? 1e-6 : 1e-7;
      const double fd2 = central_difference([&](double t) { return p->slope(t); }, y, h2);
      const double c = p->second_derivative(y);
      EXPECT_NEAR(fd2, c, 1e-6 * (1.0 + std::abs(c))) << p->name() << " at " << x;
      ++checked;
    }
    EXPECT_GT(checked, 500) << p->name();
  }
}

TEST(AllProfiles, SampleSpacingAlongTheCurve) {
  for (const auto& p : all_profiles()) {
    for (double step : {1e-4, 1e-3}) {
      const auto pts = p->sample(step);
      ASSERT_GE(pts.size(), 2u);
      ASSERT_EQ(pts.lateral.size(), pts.vertical.size());
      EXPECT_EQ(pts.lateral.front(), p->lower());
      EXPECT_EQ(pts.lateral.back(), p->upper());
      double longest = 0.0, total = 0.0;
      for (std::size_t i = 1; i < pts.size(); ++i) {
        ASSERT_GT(pts.lateral[i], pts.lateral[i - 1]) << p->name() << " point " << i;
        // arc length between the points, approximated from below by 16 chords
        double arc = 0.0;
        const double y0 = pts.lateral[i - 1], y1 = pts.lateral[i];
        double yp = y0, zp = pts.vertical[i - 1];
        for (int k = 1; k <= 16; ++k) {
          const double yk = k == 16 ? y1 : y0 + (y1 - y0) * k / 16.0;
          const double zk = k == 16 ? pts.vertical[i] : p->height(yk);
          arc += std::hypot(yk - yp, zk - zp);
          yp = yk;
          zp = zk;
        }
        longest = std::max(longest, arc);
        total += arc;
      }
      EXPECT_LE(longest, step) << p->name();
      // not needlessly dense: on average at least 95 % of the allowed step
      EXPECT_GT(total / static_cast<double>(pts.size() - 1), 0.95 * step) << p->name();
      // every junction is a sample point, and every sample is on the profile
      for (double xj : p->junctions()) {
        bool found = false;
        for (double y : pts.lateral) found = found || y == xj;
        EXPECT_TRUE(found) << p->name() << " junction " << xj / mm;
      }
      for (std::size_t i = 0; i < pts.size(); ++i)
        EXPECT_EQ(pts.vertical[i], p->height(pts.lateral[i])) << p->name();
    }
  }
}

TEST(AllProfiles, SampleRejectsBadStep) {
  const S1002Wheel w;
  EXPECT_THROW(w.sample(0.0), wheelset::InputError);
  EXPECT_THROW(w.sample(-1e-4), wheelset::InputError);
  EXPECT_THROW(w.sample(std::numeric_limits<double>::quiet_NaN()), wheelset::InputError);
}

}  // namespace

// --- breaks: the spline of the samples split where the curvature jumps ------------------------

namespace {

// The largest error of the sampled profile's spline F'' within ±window of x0 (the junction
// itself excluded), relative to |F''| of the definition (absolute where that is below 1 1/m).
double worst_curvature_error(const AnalyticProfile& p, const wheelset::ProfilePoints& points,
                             double x0, double window) {
  const wheelset::ProfileCurve curve = wheelset::ProfileCurve::from_points(points);
  double worst = 0.0;
  for (double x = x0 - window; x <= x0 + window; x += 1e-7) {
    if (std::abs(x - x0) < 1e-9) continue;
    const double exact = p.second_derivative(x);
    worst =
        std::max(worst, std::abs(curve.derivative(x, 2) - exact) / std::max(1.0, std::abs(exact)));
  }
  return worst;
}

TEST(StandardProfileBreaks, ArcJunctionsOfS1002AndTheC4BlendsAreNot) {
  const S1002Wheel wheel;
  const std::vector<double> b = wheel.curvature_breaks();
  // Arc/arc (R20.5/R12, R12/R13.5, R13.5/line E), line E/arc R13 and tread/bevel: the junctions
  // of the published definition; the blends at -37, -33, -28, -24 mm are C4 by construction.
  const std::vector<double> expected{-62.764706, -49.662510, -39.764474, -38.426669, 32.157960};
  ASSERT_EQ(b.size(), expected.size());
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i] / mm, expected[i], 1e-6) << i;
  const wheelset::ProfilePoints points = wheel.sample(1e-4, true);
  EXPECT_EQ(points.breaks, b);  // each one of the points, exactly
  EXPECT_TRUE(wheel.sample(1e-4).breaks.empty());
}

// Kinks (a jump of slope) are not breaks: the spline rounds them, as the EN 15302 reference
// computations do. Wheel I has kinks at s = -29.9231, 30 and 60 mm (slope jumps of 3.6e-3, 0.067
// and 0.93 between the published sections) and tangent arc junctions at -62.7647 and -49.6625.
TEST(StandardProfileBreaks, KinksAreNotBreaks) {
  const En15302Wheel wheel(En15302Wheel::Variant::kI);
  const std::vector<double> b = wheel.curvature_breaks();
  for (const double kink : {-29.9231, 30.0, 60.0})
    for (const double x : b) EXPECT_GT(std::abs(x / mm - kink), 1e-6) << kink;
  for (const double arc : {-62.7647, -49.6625})
    EXPECT_EQ(
        std::count_if(b.begin(), b.end(), [&](double x) { return std::abs(x / mm - arc) < 1e-6; }),
        1)
        << arc;
}

TEST(StandardProfileBreaks, SplitSplineFollowsTheExactCurvatureOf60E1) {
  const Rail60E1 rail;
  const auto with = rail.sample(1e-4, true), without = rail.sample(1e-4);
  for (const double j : {-25.98797 * mm, -10.5 * mm, 10.5 * mm, 25.98797 * mm}) {
    // One C4 spline across the R300/R80 and R80/R13 junctions rings (the error is of the order
    // of the curvature itself next to them); split there, it follows the arcs.
    EXPECT_LT(worst_curvature_error(rail, with, j, 1.5 * mm), 1e-5) << j / mm;
    EXPECT_GT(worst_curvature_error(rail, without, j, 1.5 * mm), 0.5) << j / mm;
  }
}

// C0 and C1 at every break to rounding (so the contact equations are continuous there), and
// the curvature on each side that of the section on that side.
TEST(StandardProfileBreaks, SplitSplineIsC1AtTheBreaksOfS1002And60E1) {
  const S1002Wheel wheel;
  const Rail60E1 rail;
  for (const AnalyticProfile* p :
       {static_cast<const AnalyticProfile*>(&wheel), static_cast<const AnalyticProfile*>(&rail)}) {
    const wheelset::ProfileCurve c = wheelset::ProfileCurve::from_points(p->sample(1e-4, true));
    for (const double b : p->curvature_breaks()) {
      const double left = std::nextafter(b, -1.0);
      EXPECT_NEAR(c.value(left), c.value(b), 1e-15) << p->name() << " " << b / mm;
      EXPECT_NEAR(c.derivative(left, 1), c.derivative(b, 1), 1e-11) << p->name() << " " << b / mm;
      EXPECT_NEAR(c.derivative(b, 1), p->slope(b), 1e-6 * std::max(1.0, std::abs(p->slope(b))))
          << p->name() << " " << b / mm;
      // 10 µm either side, the curvature is that of the section there.
      for (const double x : {b - 1e-5, b + 1e-5}) {
        const double exact = p->second_derivative(x);
        EXPECT_NEAR(c.derivative(x, 2), exact, 2e-2 * std::max(1.0, std::abs(exact)))
            << p->name() << " " << x / mm;
      }
    }
  }
}

TEST(StandardProfileBreaks, SplitSplineFollowsTheExactCurvatureOfS1002) {
  const S1002Wheel wheel;
  const auto with = wheel.sample(1e-4, true), without = wheel.sample(1e-4);
  for (const double j : wheel.curvature_breaks()) {
    EXPECT_LT(worst_curvature_error(wheel, with, j, 1.5 * mm), 2e-2) << j / mm;
    EXPECT_GT(worst_curvature_error(wheel, without, j, 1.5 * mm), 0.3) << j / mm;
  }
}

}  // namespace

}  // namespace test_standard_profiles
