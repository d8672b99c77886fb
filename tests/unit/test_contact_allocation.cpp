// The warm-started contact solve and the global check must not allocate (hot paths of the
// integrator). Counts every global operator new in this executable.
#include <gtest/gtest.h>

#include "wheelset/contact/global_check.hpp"
#include "wheelset/contact/refine.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/track/centred_contact.hpp"

#include "../support/allocation_counter.hpp"

namespace {

using namespace wheelset;

TEST(ContactAllocation, WarmStartedSolveAndGlobalCheckDoNotAllocate) {
  const std::string dir = WHEELSET_PROFILE_DIR;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), TrackSetup{});
  const ContactSolver solver(symmetric_geometry(find_centred_contact(track)));
  ContactState s = solver.solve(1e-3, 2e-6);
  ASSERT_TRUE(s.ok());
  const long before = allocations.load();
  for (int i = 0; i < 100; ++i) {
    s = solver.solve(1e-3 + 1e-6 * i, 2e-6, s);
    s = solver.solve_at_lateral(s.lateral(), s.yaw, s);
    const auto cc = competing_contacts(solver.geometry(), s);
    ASSERT_TRUE(s.ok());
    (void)cc;
  }
  EXPECT_EQ(allocations.load() - before, 0);
}

}  // namespace
