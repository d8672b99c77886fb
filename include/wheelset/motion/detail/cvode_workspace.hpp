// wheelset/motion/detail/cvode_workspace.hpp — the one owner of the SUNDIALS CVODE resources of a
// KinematicIntegrator (context, state and tolerance vectors, the integrator memory, the
// fixed-point nonlinear solver): created together, freed together in the destructor, never
// copied. Set-up failures throw ComputationError (they are not the user's input).
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <string>

#include "wheelset/error.hpp"

namespace wheelset::detail {

class CvodeWorkspace {
 public:
  // Adams–Moulton with a fixed-point corrector for `size` components, right-hand side `rhs`.
  CvodeWorkspace(int size, CVRhsFn rhs, void* user_data) {
    if (SUNContext_Create(nullptr, &ctx_) != 0)
      throw ComputationError("CVODE: SUNContext_Create failed");
    y_ = N_VNew_Serial(size, ctx_);
    atol_ = N_VNew_Serial(size, ctx_);
    mem_ = CVodeCreate(CV_ADAMS, ctx_);
    if (!y_ || !atol_ || !mem_) {
      release();
      throw ComputationError("CVODE: allocation failed");
    }
    N_VConst(0.0, y_);
    check(CVodeInit(mem_, rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetUserData(mem_, user_data), "CVodeSetUserData");
    nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
    if (!nls_) {
      release();
      throw ComputationError("CVODE: SUNNonlinSol_FixedPoint failed");
    }
    check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
  }
  ~CvodeWorkspace() { release(); }
  CvodeWorkspace(const CvodeWorkspace&) = delete;
  CvodeWorkspace& operator=(const CvodeWorkspace&) = delete;

  // Throws ComputationError naming `what` if a CVODE set-up call failed (flag < 0).
  void check(int flag, const char* what) {
    if (flag < 0) {
      release();
      throw ComputationError(std::string("CVODE: ") + what + " failed (" + std::to_string(flag) +
                             ")");
    }
  }

  void* memory() const { return mem_; }
  N_Vector state() const { return y_; }
  N_Vector absolute_tolerances() const { return atol_; }
  SUNContext context() const { return ctx_; }

 private:
  void release() {
    if (mem_) CVodeFree(&mem_);
    if (nls_) SUNNonlinSolFree(nls_);
    if (y_) N_VDestroy(y_);
    if (atol_) N_VDestroy(atol_);
    if (ctx_) SUNContext_Free(&ctx_);
    mem_ = nullptr;
    nls_ = nullptr;
    y_ = atol_ = nullptr;
    ctx_ = nullptr;
  }

  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, atol_ = nullptr;
  void* mem_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
};

}  // namespace wheelset::detail
