// Validation of the centred contact of S1002 on UIC60 (60E1) at 1:40 and 1:20, gauge 1435 mm,
// flange-back 1360 mm, r0 460 mm. The library (quintic splines of the bundled CSV files, NLopt and
// a scan) is compared with an independent brute-force computation on the analytic definitions of
// the profiles (wheelset/standard_profiles.hpp): the rail rotated point by point, the gauge point
// by bisection, the gap minimised on a 1 µm grid and refined by golden-section search.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "wheelset/io/csv.hpp"
#include "wheelset/profile/standard.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_centred_contact_standard {

namespace {

using namespace wheelset;

// Brute force on the analytic profiles: returns {q_contact, r, h, q_second, gap_second}.
struct BruteForce {
  double q = 0, r = 0, h = 0, q_second = 0, gap_second = 0;
};

BruteForce brute_force(double inclination) {
  const standard::S1002Wheel wheel;
  const standard::Rail60E1 rail;
  const double beta = std::atan(inclination), c = std::cos(beta), s = std::sin(beta);
  // Rotated rail point of parameter y: (q, Z) = (y c − z s, y s + z c).
  auto rq = [&](double y) { return y * c - rail.height(y) * s; };
  auto rz = [&](double y) { return y * s + rail.height(y) * c; };
  // Top of rail: maximum of rz over the head (golden section; rz is unimodal on the crown).
  double a = -0.02, b = 0.02;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    (rz(x1) > rz(x2) ? b : a) = (rz(x1) > rz(x2) ? x2 : x1);
  }
  const double top = rz(0.5 * (a + b));
  // Gauge point: on the gauge side, rz = top − 14 mm.
  double lo = rail.lower(), hi = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (rz(m) > top - 0.014 ? hi : lo) = m;
  }
  const double shift = 0.7175 - rq(0.5 * (lo + hi));
  // Rail height at track lateral q: invert q = rq(y) by bisection (rq is increasing on the head).
  auto rail_at = [&](double q) {
    double ylo = -0.0359, yhi = 0.0359;
    for (int i = 0; i < 100; ++i) {
      const double m = 0.5 * (ylo + yhi);
      (rq(m) + shift < q ? ylo : yhi) = m;
    }
    return rz(0.5 * (ylo + yhi)) - top;
  };
  auto gap = [&](double q) { return -(0.46 + wheel.height(q - 0.75)) - rail_at(q); };
  // 1 µm grid over the head, then golden-section refinement of the two lowest local minima.
  std::vector<std::pair<double, double>> minima;  // (gap, q)
  const double q0 = rq(-0.035) + shift, q1 = rq(0.035) + shift, step = 1e-6;
  double g_prev2 = gap(q0), g_prev = gap(q0 + step);
  for (double q = q0 + 2 * step; q < q1; q += step) {
    const double gq = gap(q);
    if (g_prev <= g_prev2 && g_prev < gq) {
      double aa = q - 2 * step, bb = q;
      for (int i = 0; i < 60; ++i) {
        const double x1 = bb - g * (bb - aa), x2 = aa + g * (bb - aa);
        (gap(x1) < gap(x2) ? bb : aa) = (gap(x1) < gap(x2) ? x2 : x1);
      }
      minima.push_back({gap(0.5 * (aa + bb)), 0.5 * (aa + bb)});
    }
    g_prev2 = g_prev;
    g_prev = gq;
  }
  std::sort(minima.begin(), minima.end());
  BruteForce out;
  out.q = minima.at(0).second;
  out.r = 0.46 + wheel.height(out.q - 0.75);
  out.h = -wheel.slope(out.q - 0.75);
  if (minima.size() > 1) {
    out.q_second = minima[1].second;
    out.gap_second = minima[1].first - minima[0].first;
  }
  return out;
}

class StandardCentredContact : public ::testing::TestWithParam<double> {};

TEST_P(StandardCentredContact, AgreesWithBruteForceOnAnalyticProfiles) {
  const double n = GetParam();
  TrackSetup setup;
  setup.rail_inclination = 1.0 / n;
  const std::string dir = WHEELSET_PROFILE_DIR;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), setup);
  const CentredContact c = find_centred_contact(track);
  const BruteForce ref = brute_force(1.0 / n);
  std::printf(
      "1:%g  contact q = %.6f mm (brute force %.6f), s = %.4f mm, rail y = %.4f mm, "
      "r = %.5f mm, h = %.6f (brute force %.6f)\n",
      n, c.semi_gauge * 1e3, ref.q * 1e3, c.wheel_s * 1e3, c.rail_y * 1e3, c.rolling_radius * 1e3,
      c.conicity, ref.h);
  if (!c.other_minima.empty())
    std::printf(
        "      nearest competing contact s = %.4f mm, %.3f um from touching "
        "(brute force s = %.4f mm, %.3f um)\n",
        (c.other_minima[0].lateral - 0.75) * 1e3, c.other_minima[0].gap * 1e6,
        (ref.q_second - 0.75) * 1e3, ref.gap_second * 1e6);
  EXPECT_NEAR(c.semi_gauge, ref.q, 2e-6);      // contact position within 2 µm
  EXPECT_NEAR(c.rolling_radius, ref.r, 1e-8);  // radius within 0.01 µm
  EXPECT_NEAR(c.conicity, ref.h, 2e-5);
  EXPECT_NEAR(c.rail_c[1], ref.h, 2e-5);  // tangency: rail slope = wheel slope
  EXPECT_NEAR(track.gauge_point(), 0.7175, 1e-12);
  // Both methods agree on whether the gap has a competing local minimum, and where.
  ASSERT_EQ(c.other_minima.empty(), ref.q_second == 0.0);
  if (!c.other_minima.empty()) {
    EXPECT_NEAR(c.other_minima[0].lateral, ref.q_second, 2e-6);
    EXPECT_NEAR(c.other_minima[0].gap, ref.gap_second, 1e-7);
  }
  if (n == 40.0) {  // S1002/UIC60 at 1:40: the model notes' jump at a fraction of a millimetre
    ASSERT_FALSE(c.other_minima.empty());
    EXPECT_LT(c.other_minima[0].gap, 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(Inclinations, StandardCentredContact, ::testing::Values(40.0, 20.0));

}  // namespace

}  // namespace test_centred_contact_standard
