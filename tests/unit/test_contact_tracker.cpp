// ContactTracker (contact/tracker.hpp) on its own, without CVODE: along a fixed sequence of poses
// of S1002 on UIC60 at 1:40 (lateral 0 … 0.5 mm with yaw, through a two-point contact), the
// tracker's followed minima
// must agree with the whole-wheel global check (contact/global_check.hpp, fine scan, every
// minimum polished), an independent exhaustive method:
//  - wherever the global check sees a competing minimum below the tracking threshold (10 µm of
//    touching), the tracker's event gap equals its gap (both polish the same valley: to 1e-8 m);
//  - the tracker never reports a followed gap lower than the global minimum (it cannot invent a
//    penetration), and sees every penetration the global check sees (a negative update value).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../support/geometries.hpp"
#include "wheelset/contact/global_check.hpp"
#include "wheelset/contact/tracker.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_contact_tracker {

using namespace wheelset;

using test_support::s1002_uic60;

// Poses along y (paper's frame, toward +e2) with a yaw that follows it, solved from the previous
// one: small pose changes, as between integrator steps, on one branch of the contact, from the
// centre through the first two-point contact of S1002/UIC60 (y ≈ 0.21 mm, where a competing
// minimum reaches zero) until the branch folds (≈ 0.5 mm).
std::vector<ContactState> pose_sequence(const ContactSolver& solver) {
  std::vector<ContactState> out;
  ContactState s = solver.solve_at_lateral(0.0, 0.0);
  for (int k = 0; k <= 200; ++k) {
    const double y = 2.5e-6 * k, yaw = 0.4 * y;  // 0.4 mrad per mm
    ContactState next = solver.solve_at_lateral(y, yaw, s);
    if (!next.ok()) break;
    out.push_back(next);
    s = next;
  }
  return out;
}

TEST(ContactTracker, FollowedMinimaAgreeWithTheGlobalCheckAlongFixedPoses) {
  const ContactGeometry g = s1002_uic60();
  const ContactSolver solver(g);
  const std::vector<ContactState> poses = pose_sequence(solver);
  ASSERT_GT(poses.size(), 100u);
  const GlobalCheckOptions global;
  ContactTracker tracker(g, global);
  tracker.reset(poses.front());
  int compared = 0, penetrations_global = 0, penetrations_tracker = 0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const ContactState& s = poses[i];
    const std::array<double, 2> lowest = tracker.update(s);
    const auto reference = competing_contacts(g, s, global.fine());
    for (const Side side : kBothSides) {
      const auto& ref = reference[index(side)];
      const double event = tracker.event_gap(s, side);
      // Never below the exhaustive minimum (beyond the polish tolerance).
      if (ref.found) {
        EXPECT_GE(event, ref.gap - 1e-8) << "pose " << i << " side " << index(side);
      }
      // Below the tracking threshold (ContactTrackerOptions::track) the tracker must follow it.
      if (ref.found && ref.gap < 0.5 * ContactTrackerOptions{}.track) {
        EXPECT_NEAR(event, ref.gap, 1e-8) << "pose " << i << " side " << index(side);
        ++compared;
      }
      penetrations_global += ref.found && ref.gap < -1e-9;
      penetrations_tracker += lowest[index(side)] < -1e-9;
    }
  }
  EXPECT_GT(compared, 10);            // the sequence passes competing minima close to contact
  EXPECT_GT(penetrations_global, 0);  // past the two-point contact at y ≈ 0.21 mm
  EXPECT_EQ(penetrations_tracker, penetrations_global);
}

TEST(ContactTracker, EveryStepConfigurationGivesTheSameEventGaps) {
  // The bounded re-evaluation against the reference configuration that evaluates the whole
  // grid at every step (ContactTrackerOptions::every_step): the same followed gaps.
  const ContactGeometry g = s1002_uic60();
  const ContactSolver solver(g);
  const std::vector<ContactState> poses = pose_sequence(solver);
  ContactTrackerOptions every;
  every.every_step = true;
  ContactTracker bounded(g, GlobalCheckOptions{}), reference(g, GlobalCheckOptions{}, every);
  bounded.reset(poses.front());
  reference.reset(poses.front());
  for (std::size_t i = 1; i < poses.size(); ++i) {
    bounded.update(poses[i]);
    reference.update(poses[i]);
    for (const Side side : kBothSides) {
      const double a = bounded.event_gap(poses[i], side), b = reference.event_gap(poses[i], side);
      if (std::min(a, b) < 1e-4) {
        EXPECT_NEAR(a, b, 1e-9) << "pose " << i << " side " << index(side);
      }
    }
  }
  EXPECT_LE(bounded.full_scans(), reference.full_scans());
}

// The bowl certificates (tracker.hpp, 3b) skip grid points around the contact whose gap lies
// below the tracking threshold. Against the reference configuration that evaluates the whole
// grid at every update: the same followed minima (position, δ and gap, bit for bit) after every
// update, on S1002/UIC60 through its two-point contact and on the paper's polynomials (a
// shallow bowl: within 20 µm for several millimetres) along a lateral sweep with yaw and back,
// in steps as between the integrator's steps and four and five times larger; and the
// certificates skip points on both (they are exercised).
TEST(ContactTracker, BowlCertificatesKeepTheFollowedMinimaOfEveryStep) {
  struct Case {
    ContactGeometry geometry;
    double step, yaw_per_lateral, reach;
  };
  const std::vector<Case> cases = {{s1002_uic60(), 2.5e-6, 0.4, 4.5e-4},
                                   {s1002_uic60(), 1e-5, 0.4, 4.5e-4},
                                   {test_support::paper_polynomials(), 2e-5, 0.3, 4e-3},
                                   {test_support::paper_polynomials(), 1e-4, 0.3, 4e-3}};
  for (const Case& c : cases) {
    const ContactSolver solver(c.geometry);
    ContactTrackerOptions every;
    every.every_step = true;
    ContactTracker certified(c.geometry, GlobalCheckOptions{}),
        reference(c.geometry, GlobalCheckOptions{}, every);
    ContactState s = solver.solve_at_lateral(0.0, 0.0);
    ASSERT_TRUE(s.ok());
    certified.reset(s);
    reference.reset(s);
    int updates = 0;
    // Out and back: the contact slides both ways through the bowl's points.
    for (int k = 1; k <= 2 * static_cast<int>(c.reach / c.step); ++k) {
      const int j = k <= c.reach / c.step ? k : 2 * static_cast<int>(c.reach / c.step) - k;
      const double y = c.step * j;
      const ContactState next = solver.solve_at_lateral(y, c.yaw_per_lateral * y, s);
      if (!next.ok()) break;
      s = next;
      const auto a = certified.update(s), b = reference.update(s);
      ++updates;
      for (const Side side : kBothSides) {
        EXPECT_EQ(a[index(side)], b[index(side)]) << "update " << updates;
        ASSERT_EQ(certified.followed_count(side), reference.followed_count(side))
            << "update " << updates << " side " << index(side);
        for (int i = 0; i < certified.followed_count(side); ++i) {
          EXPECT_EQ(certified.followed(side, i).chi, reference.followed(side, i).chi);
          EXPECT_EQ(certified.followed(side, i).delta, reference.followed(side, i).delta);
          EXPECT_EQ(certified.followed(side, i).gap, reference.followed(side, i).gap);
        }
      }
    }
    EXPECT_GT(updates, 40) << c.step;
    EXPECT_GT(certified.certified_skips(), updates) << c.step;  // more than one a step
    EXPECT_LT(certified.refreshes(), reference.refreshes()) << c.step;
  }
}

TEST(ContactTracker, OverlapWithoutAMinimumIsReported) {
  // test_support::wheel_over_short_rail(): at the centred pose the gap is the closed form
  // G(χ) = 2.5 χ² − 12500 χ⁴ at δ = 0, negative for √2 · 10 mm < |χ| ≤ 20 mm (the rail's end),
  // with no local minimum there. A rail ending at 12 mm has no overlap.
  const auto gap = [](double chi) { return 2.5 * chi * chi - 12500 * std::pow(chi, 4); };
  for (const double extent : {0.02, 0.012}) {
    const ContactGeometry g = test_support::wheel_over_short_rail(extent);
    const ContactState s = ContactSolver(g).solve_at_lateral(0.0, 0.0);
    ASSERT_TRUE(s.ok());
    ContactTracker tracker(g, GlobalCheckOptions{});
    tracker.reset(s);
    for (const Side side : kBothSides) {
      const TrackedMinimum m = tracker.overlap(s, side, 1e-6);
      EXPECT_FALSE(tracker.lowest(s, side).gap < -1e-6) << "no minimum penetrates";
      if (extent == 0.012) {
        EXPECT_FALSE(m.found) << "side " << index(side);
        continue;
      }
      ASSERT_TRUE(m.found) << "side " << index(side);
      EXPECT_NEAR(std::abs(m.chi), extent, 1e-6);  // the deepest point: the rail's end
      EXPECT_NEAR(m.delta, 0.0, 1e-12);
      EXPECT_NEAR(m.gap, gap(m.chi), 1e-12);
      EXPECT_NEAR(m.gap, gap(extent), 1e-8);  // −1 mm
    }
  }
}

}  // namespace test_contact_tracker
