// wheelset/motion/detail/integrator_access.hpp — the test hooks of KinematicIntegrator, for the
// project's tests and benchmarks only (not part of the API): the CVODE callbacks evaluated on
// the current branch, so that a test can check that the right-hand side allocates nothing and a
// benchmark can time one call.
#pragma once

#include "wheelset/motion/integrator.hpp"

namespace wheelset::detail {

struct KinematicIntegratorAccess {
  static void begin(KinematicIntegrator& it, const ContactState& s) { it.begin(s); }
  static int evaluate_rhs(KinematicIntegrator& it, double t, N_Vector state, N_Vector rates) {
    return it.evaluate_rhs(t, state, rates);
  }
  static int evaluate_roots(KinematicIntegrator& it, double t, N_Vector state, double* g) {
    return it.evaluate_roots(t, state, g);
  }
  static SUNContext context(const KinematicIntegrator& it) { return it.context(); }
};

}  // namespace wheelset::detail
