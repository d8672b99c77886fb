// Validation of the contact at yawed poses against CONTACT's published results for the Manchester
// contact benchmark case: S1002 (MBench_S1002_v3.prw) on the pre-inclined UIC60
// (MBench_UIC60_v3.prr), gauge 1435 mm, flange back 1360 mm, lateral shifts y = 0 … 10 mm with
// a yaw of 2.4 mrad per mm of shift in CONTACT's sense. CONTACT's yaw is about its z axis, which
// points down: positive turns the leading end toward the right rail, so ours (about e3 up) is
// its negative: the law is ψ = −2.4 mrad/mm · y here. Its roll (about x forward, y right,
// z down) lifts the left wheel when positive, as ours (about e1 forward, e2 left, e3 up) does.
//
// Reference figures: E.A.H. Vollebregt's CONTACT, repository eve70a/CONTACT, files
// examples/mbench_a22_left.ref_out and examples/mbench_a22_right.ref_out (cases 2–10 = y 0.5 …
// 4.5 mm): the "WHEEL-SET POSITION" (ROLL_WS, YAW_WS) and the "CONTACT REFERENCE LOCATION"
// (XCP(TR), YCP(TR), XCP(W)) of each case, typed in here.
//
// Those are elastic 10 kN results, and CONTACT's reported point is the reference point of the
// contact patch (the centre of its interpenetration area), not the rigid contact point that this
// project computes. The tolerances are what the patch explains:
//  - laterally (y in the track frame), 0.5 mm: the patch is 3.4 … 9.4 mm wide in the lateral
//    direction (CONTACT's 0.2 mm grid times 17 … 47 rows in these cases), and on a conformal
//    S1002/UIC60 contact the pressure is not symmetric about the rigid point;
//  - longitudinally (x in the track frame, and the lead in the wheel's frame XCP(W)), 0.02 and
//    0.01 mm: the wheel's forward shift d sin ψ (up to 8 mm) is the same rigid motion in both; a
//    yawed patch is skewed because the lead r tan(δ) ψ changes with the contact angle across it,
//    so its centre is off the rigid point by about r |ψ| Δtan δ over the patch, 0.46 m × 0.011 ×
//    0.004 ≈ 0.02 mm at most here;
//  - the roll, 4 µrad: CONTACT's roll is the benchmark's, from an elastic solution where the
//    wheels' approaches differ (its APPROACH, left 0.016 … 0.022 mm, right 0.019 … 0.025 mm): a
//    difference Δ of the approaches rolls the wheelset by Δ/(2d), up to 0.005 mm / 1.5 m ≈
//    3.3 µrad (y = 1 mm).
// A state is skipped where its patch spans a jump of the rigid contact: just past a jump the
// gap across the zone the rigid contact left is still within the elastic approach, and the 10 kN
// patch covers both zones, its centre between them. Here that is the right wheel at y = 0.5 mm,
// 0.29 mm past the rigid jump at 0.21 mm (CONTACT's patch there is 14 mm wide, against 3.4 …
// 9.4 mm elsewhere); the rule skips a wheel's state less than 0.3 mm past one of its jumps. The
// centred state (within 10 µm of a second contact) and the right wheel from 5 mm on (case 11 has
// two patches across the rigid jump at 4.89 mm) are not compared: cases 2–10, y ≤ 4.5 mm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <span>

#include "wheelset/contact/functions.hpp"
#include "wheelset/io/any.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_manchester_a22 {

namespace {

using namespace wheelset;

struct ContactReference {
  double y_mm, yaw_contact_rad, roll_rad, xcp_tr_mm, ycp_tr_mm, xcp_w_mm;
};

// eve70a/CONTACT examples/mbench_a22_left.ref_out, cases 2–10 (left wheel).
constexpr ContactReference kLeft[] = {
    {0.5, 1.200e-3, -2.304e-5, 0.8940, -754.2092, -0.0117},
    {1.0, 2.400e-3, -5.049e-5, 1.7955, -755.2440, -0.0195},
    {1.5, 3.600e-3, -8.103e-5, 2.7017, -755.9669, -0.0254},
    {2.0, 4.800e-3, -1.128e-4, 3.6112, -756.5056, -0.0299},
    {2.5, 6.000e-3, -1.457e-4, 4.5233, -756.9177, -0.0337},
    {3.0, 7.200e-3, -1.803e-4, 5.4373, -757.2358, -0.0370},
    {3.5, 8.400e-3, -2.168e-4, 6.3530, -757.4801, -0.0402},
    {4.0, 9.600e-3, -2.557e-4, 7.2699, -757.6645, -0.0434},
    {4.5, 1.080e-2, -2.977e-4, 8.1878, -757.7990, -0.0468},
};

// eve70a/CONTACT examples/mbench_a22_right.ref_out, cases 2–10 (right wheel).
constexpr ContactReference kRight[] = {
    {0.5, 1.200e-3, -2.304e-5, -0.8614, 744.5026, 0.0314},
    {1.0, 2.400e-3, -5.049e-5, -1.7013, 741.9908, 0.0770},
    {1.5, 3.600e-3, -8.103e-5, -2.5385, 741.3771, 0.1250},
    {2.0, 4.800e-3, -1.128e-4, -3.3682, 740.9147, 0.1784},
    {2.5, 6.000e-3, -1.457e-4, -4.1890, 740.4620, 0.2384},
    {3.0, 7.200e-3, -1.803e-4, -4.9990, 739.9698, 0.3067},
    {3.5, 8.400e-3, -2.168e-4, -5.7956, 739.4071, 0.3853},
    {4.0, 9.600e-3, -2.557e-4, -6.5746, 738.7381, 0.4780},
    {4.5, 1.080e-2, -2.977e-4, -7.3279, 737.8905, 0.5915},
};

std::filesystem::path refdir() {
  return std::filesystem::path(WHEELSET_SHARED_DIR) / "refdata" / "profiles";
}

TEST(ManchesterA22, BothWheelsAgainstContactWithinThePatch) {
  if (!std::filesystem::exists(refdir() / "MBench_S1002_v3.prw") ||
      !std::filesystem::exists(refdir() / "MBench_UIC60_v3.prr"))
    GTEST_SKIP() << "refdata not present in " << refdir();
  TrackSetup setup;
  setup.rail_inclination = 0.0;  // the benchmark rail is inclined 1:40 in its file
  setup.gauge = 1.435;
  setup.flange_back = 1.360;
  setup.nominal_radius = 0.460;
  const Track track(
      ProfileCurve::from_points(read_profile_any(refdir() / "MBench_S1002_v3.prw").points),
      ProfileCurve::from_points(read_profile_any(refdir() / "MBench_UIC60_v3.prr").points), setup);
  const CentredContact centred = find_centred_contact(track);
  const ContactFunctions functions(track, centred);
  const YawLaw a22{0.0, -2.4};  // ours = −CONTACT's: −2.4 mrad per mm
  const ContactFunctionTable t = functions.table(0.006, 1e-5, a22);
  ASSERT_TRUE(t.stopped.empty()) << t.stopped;
  for (const auto& j : t.jumps)
    std::printf("rigid jump at y = %+.4f mm (%s wheel), s %.3f -> %.3f mm\n", j.lateral * 1e3,
                to_string(j.side), j.from_wheel_s * 1e3, j.to_wheel_s * 1e3);
  int compared = 0;
  for (const Side side : kBothSides) {
    const auto k = index(side);
    for (const auto& ref : side == Side::kLeft ? std::span<const ContactReference>(kLeft)
                                               : std::span<const ContactReference>(kRight)) {
      const double y = ref.y_mm * 1e-3;
      // Our yaw law is CONTACT's with the sign turned.
      EXPECT_NEAR(a22.at(y), -ref.yaw_contact_rad, 1e-12);
      const auto p = std::find_if(t.points.begin(), t.points.end(),
                                  [&](const auto& q) { return std::abs(q.lateral - y) < 1e-9; });
      ASSERT_NE(p, t.points.end());
      bool spans_jump = false;  // a rigid jump of this wheel less than 0.3 mm before y
      for (const auto& j : t.jumps)
        spans_jump = spans_jump || (j.side == side && y - j.lateral > 0 && y - j.lateral < 3e-4);
      std::printf(
          "%s y %.1f mm: roll %+.4e / %+.4e rad; x %.4f / %.4f mm; y %.4f / %.4f mm; lead %.4f / "
          "%.4f mm; competing gap %.4f mm%s\n",
          side == Side::kLeft ? "left " : "right", ref.y_mm, p->roll, ref.roll_rad,
          p->track_x[k] * 1e3, ref.xcp_tr_mm, p->track_y[k] * 1e3, ref.ycp_tr_mm, p->lead[k] * 1e3,
          ref.xcp_w_mm, p->competing_gap[k] * 1e3,
          spans_jump ? "  (patch spans a jump: skipped)" : "");
      if (spans_jump) continue;
      ++compared;
      EXPECT_NEAR(p->roll, ref.roll_rad, 4e-6) << ref.y_mm;
      EXPECT_NEAR(p->track_x[k] * 1e3, ref.xcp_tr_mm, 0.02) << index(side) << " " << ref.y_mm;
      EXPECT_NEAR(p->lead[k] * 1e3, ref.xcp_w_mm, 0.01) << index(side) << " " << ref.y_mm;
      EXPECT_NEAR(p->track_y[k] * 1e3, ref.ycp_tr_mm, 0.5) << index(side) << " " << ref.y_mm;
    }
  }
  EXPECT_EQ(compared, 17);  // 9 left, 8 right
}

}  // namespace

}  // namespace test_manchester_a22
