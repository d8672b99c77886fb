// Validation of the contact at yawed poses against CONTACT's published results for the Manchester
// contact benchmark case: S1002 (MBench_S1002_v3.prw) on the pre-inclined UIC60
// (MBench_UIC60_v3.prr), gauge 1435 mm, flange back 1360 mm, lateral shifts y = 0 … 10 mm with
// a yaw of 2.4 mrad per mm of shift in CONTACT's sense. CONTACT's yaw is about its z axis, which
// points down: positive turns the leading end toward the right rail, so ours (about e3 up) is
// its negative: the law is ψ = −2.4 mrad/mm · y here. Its roll (about x forward, y right,
// z down) lifts the left wheel when positive, as ours (about e1 forward, e2 left, e3 up) does.
//
// Reference figures: E.A.H. Vollebregt's CONTACT, repository eve70a/CONTACT, file
// examples/mbench_a22_left.ref_out (left wheel, cases 1–10 = y 0 … 4.5 mm), the
// "WHEEL-SET POSITION" (ROLL_WS) and "CONTACT REFERENCE LOCATION" (XCP(TR), YCP(TR), XCP(W)) of
// each case, typed in here. (The right wheel's file, mbench_a22_right.ref_out, was not read.)
//
// Those are elastic 10 kN results, and CONTACT's reported point is the reference point of the
// contact patch (the centre of the interpenetration area), not the rigid contact point that this
// project computes. They differ by what the patch explains:
//  - laterally, by a fraction of the patch's half-width (CONTACT's patch of these cases is 7 …
//    11 mm wide in the lateral direction, its 0.2 mm grid times 35 … 55 rows): the rigid point
//    lies in the patch, |Δy| < 1.5 mm, and moves the same way with y;
//  - longitudinally, a yawed patch is skewed: across it the lead r tan(δ) ψ changes with the
//    contact angle, and its centre is ahead of or behind the rigid point by r |ψ| Δtan δ over
//    the patch half-width, below 0.1 mm here; the wheel's forward shift d sin ψ (1 … 8 mm) is
//    the same rigid motion in both, so x agrees to 0.1 mm;
//  - the roll is the rigid kinematic roll in both (CONTACT prescribes the benchmark's roll):
//    agreement to 3 % (the elastic approach differs little between the wheels).
// The centred case (y = 0) is skipped: there the S1002/UIC60 pair is within 10 µm of a second
// contact (the two-point conformal contact that makes the jump at y ≈ 0.2 mm), and CONTACT's
// single patch spans both, so its centre lies between the two rigid candidates. States whose
// patch spans a jump of the rigid contact are skipped for the same reason (the test finds them
// from the table's jumps: a jump within the patch half-width, 2 mm, of y … no, of the lateral
// position; here: any rigid jump between the state and its neighbours 0.25 mm away).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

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

std::filesystem::path refdir() {
  return std::filesystem::path(WHEELSET_SHARED_DIR) / "refdata" / "profiles";
}

TEST(ManchesterA22, LeftWheelAgainstContactWithinThePatch) {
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
  const ContactFunctionTable t = functions.table(0.005, 1e-5, a22);
  ASSERT_TRUE(t.stopped.empty()) << t.stopped;
  for (const auto& j : t.jumps)
    std::printf("rigid jump at y = %+.4f mm (%s wheel), s %.3f -> %.3f mm\n", j.lateral * 1e3,
                j.side == 0 ? "left" : "right", j.from_wheel_s * 1e3, j.to_wheel_s * 1e3);
  int compared = 0;
  for (const auto& ref : kLeft) {
    const double y = ref.y_mm * 1e-3;
    // Our yaw law is CONTACT's with the sign turned.
    EXPECT_NEAR(a22.at(y), -ref.yaw_contact_rad, 1e-12);
    bool spans_jump = false;
    for (const auto& j : t.jumps)
      spans_jump = spans_jump || (j.side == 0 && std::abs(j.lateral - y) < 0.25e-3);
    const auto p = std::find_if(t.points.begin(), t.points.end(),
                                [&](const auto& q) { return std::abs(q.lateral - y) < 1e-9; });
    ASSERT_NE(p, t.points.end());
    std::printf(
        "y %.1f mm: roll %+.4e / %+.4e rad; x %.4f / %.4f mm; y %.4f / %.4f mm; lead %.4f / "
        "%.4f mm%s\n",
        ref.y_mm, p->roll, ref.roll_rad, p->track_x[0] * 1e3, ref.xcp_tr_mm, p->track_y[0] * 1e3,
        ref.ycp_tr_mm, p->lead[0] * 1e3, ref.xcp_w_mm, spans_jump ? "  (patch spans a jump)" : "");
    if (spans_jump) continue;
    ++compared;
    EXPECT_NEAR(p->roll, ref.roll_rad, 0.03 * std::abs(ref.roll_rad)) << ref.y_mm;
    EXPECT_NEAR(p->track_x[0] * 1e3, ref.xcp_tr_mm, 0.1) << ref.y_mm;
    EXPECT_NEAR(p->track_y[0] * 1e3, ref.ycp_tr_mm, 1.5) << ref.y_mm;
  }
  EXPECT_GE(compared, 6);
}

}  // namespace

}  // namespace test_manchester_a22
