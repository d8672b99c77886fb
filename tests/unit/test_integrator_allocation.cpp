// The right-hand side and the root function of the CVODE integration must not allocate (issue 4):
// they run thousands of times per period. Counts every global operator new in this executable
// (the technique of test_contact_allocation.cpp) while calling both through the integrator's test
// hooks, the same functions CVODE calls, on S1002/UIC60 at states with competing contacts close
// (followed by the tracker) and on an analytic pair. A whole orbit allocates only its result.
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>

#include "wheelset/io/csv.hpp"
#include "wheelset/motion/detail/integrator_access.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/track/centred_contact.hpp"

#include "../support/allocation_counter.hpp"
#include "../support/geometries.hpp"

namespace {

using namespace wheelset;
using Access = wheelset::detail::KinematicIntegratorAccess;

using test_support::s1002_uic60;
ContactGeometry analytic() {
  return test_support::paper_polynomials();
}

// Calls the right-hand side and the root function along a short line of states from the start of
// an orbit of lateral amplitude `a`; returns the number of allocations during the calls.
long allocations_along(KinematicIntegrator& it, double a) {
  const ContactState start = it.start_state(a, AmplitudeKind::kLateral);
  EXPECT_TRUE(start.ok());
  Access::begin(it, start);
  N_Vector y = N_VNew_Serial(3, Access::context(it)), dy = N_VNew_Serial(3, Access::context(it));
  double* u = N_VGetArrayPointer(y);
  double g[6] = {};
  int failures = 0;
  const long before = allocations.load();
  for (int i = 0; i < 200; ++i) {
    u[0] = 1e-6 * i;                    // yaw
    u[1] = start.lateral() - 1e-7 * i;  // lateral
    u[2] = 0.0;
    failures += Access::evaluate_rhs(it, 0.0, y, dy) != 0;
    failures += Access::evaluate_roots(it, 0.0, y, g) != 0;
  }
  const long counted = allocations.load() - before;
  N_VDestroy(y);
  N_VDestroy(dy);
  EXPECT_EQ(failures, 0);
  return counted;
}

TEST(IntegratorAllocation, RightHandSideAndRootsDoNotAllocate) {
  KinematicIntegrator s1002(s1002_uic60());
  // At the centre a competing contact is 8 µm away; 0.21 mm is at the first jump; 4.8 mm near
  // the flange-root jump.
  for (const double a : {0.0, 1e-4, 2.1e-4, 1e-3, 4.8e-3})
    EXPECT_EQ(allocations_along(s1002, a), 0) << a;
  KinematicIntegrator smooth(analytic());
  EXPECT_EQ(allocations_along(smooth, 1e-3), 0);
}

TEST(IntegratorAllocation, OrbitWithoutTrajectoryAllocatesOnlyItsResult) {
  // Without a trajectory an orbit of the analytic pair (no jumps) allocates a handful of times
  // (its message string and vectors), independently of its length: nothing per step.
  IntegratorOptions o;
  o.record_trajectory = false;
  KinematicIntegrator it(analytic(), o);
  const long before_one = allocations.load();
  const Orbit one = it.orbit(1e-3, AmplitudeKind::kLateral, 1);
  const long per_one = allocations.load() - before_one;
  const long before_ten = allocations.load();
  const Orbit ten = it.orbit(1e-3, AmplitudeKind::kLateral, 10);
  const long per_ten = allocations.load() - before_ten;
  ASSERT_TRUE(one.ok && ten.ok);
  EXPECT_GT(ten.steps, 5 * one.steps);
  EXPECT_EQ(per_ten, per_one);
}

}  // namespace
