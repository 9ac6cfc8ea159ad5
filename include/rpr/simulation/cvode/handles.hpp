/// \file handles.hpp
/// \brief RAII owners of the SUNDIALS objects the Simulator uses: context, serial vectors, dense matrix, dense linear
/// solver, fixed-point nonlinear solver and the CVODE memory (std::unique_ptr with the matching free function).
///
/// Needs SUNDIALS (>= 6: SUNContext); link rpr::simulation.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include "rpr/core/errors.hpp"
#include "rpr/simulation/cvode/nvector_kernels.hpp"

namespace rpr {
namespace detail {
/// SUNDIALS-facing helpers of the CVODE simulator (named apart from SUNDIALS' own C++ namespace `sundials`).
namespace sun {

struct ContextDeleter {
  void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const noexcept { SUNNonlinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};

/// Owns a SUNContext (SUNContext_Free). Must outlive every object created with it.
using Context = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
/// Owns an N_Vector (N_VDestroy).
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
/// Owns a SUNMatrix (SUNMatDestroy).
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
/// Owns a SUNLinearSolver (SUNLinSolFree).
using LinearSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
/// Owns a SUNNonlinearSolver (SUNNonlinSolFree).
using NonlinearSolver = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;
/// Owns CVODE's memory block (CVodeFree). Free it before the solvers and vectors attached to it.
using CvodeMemory = std::unique_ptr<void, CvodeDeleter>;

/// \brief The name of a CVODE return flag, e.g. "CV_TOO_MUCH_WORK" (CVodeGetReturnFlagName; its string is freed).
/// \param flag a CVODE return value.
inline std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  if (name == nullptr) return "CV_FLAG_" + std::to_string(flag);
  std::string out(name);
  std::free(name);
  return out;
}

/// \brief Throws rpr::Error if a SUNDIALS set-up call failed.
/// \param flag its return value (negative: failure).
/// \param call the name of the call, for the message.
inline void check(int flag, const char* call) {
  if (flag < 0) throw Error(std::string("SUNDIALS: ") + call + " failed: " + flag_name(flag));
}

/// \brief A new SUNDIALS context (serial: no communicator).
inline Context make_context() {
  SUNContext c = nullptr;
  if (SUNContext_Create(nullptr, &c) != 0 || c == nullptr) throw Error("SUNDIALS: SUNContext_Create failed");
  return Context(c);
}

/// \brief A new serial N_Vector of length \p n, zero-filled.
/// \param n the length.
/// \param ctx the context.
inline Vector make_vector(sunindextype n, SUNContext ctx) {
  Vector v(N_VNew_Serial(n, ctx));
  if (!v) throw Error("SUNDIALS: N_VNew_Serial failed");
  // Fused operations (one call for CVODE's linear combinations instead of a loop of linear sums), and rpr's own
  // kernels for the operations of every step (nvector_kernels.hpp).
  N_VEnableFusedOps_Serial(v.get(), SUNTRUE);
  use_rpr_vector_kernels(v.get());
  N_VConst(0.0, v.get());
  return v;
}

/// \brief A new dense \p n x \p n SUNMatrix.
/// \param n the order.
/// \param ctx the context.
inline Matrix make_dense_matrix(sunindextype n, SUNContext ctx) {
  Matrix m(SUNDenseMatrix(n, n, ctx));
  if (!m) throw Error("SUNDIALS: SUNDenseMatrix failed");
  return m;
}

/// \brief A new dense direct linear solver for \p A, with \p y as the vector template.
/// \param y a vector of the system's size.
/// \param A the matrix it factors.
/// \param ctx the context.
inline LinearSolver make_dense_linear_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
  LinearSolver s(SUNLinSol_Dense(y, A, ctx));
  if (!s) throw Error("SUNDIALS: SUNLinSol_Dense failed");
  return s;
}

/// \brief A new fixed-point (functional) nonlinear solver without acceleration.
/// \param y a vector of the system's size.
/// \param ctx the context.
inline NonlinearSolver make_fixed_point_solver(N_Vector y, SUNContext ctx) {
  NonlinearSolver s(SUNNonlinSol_FixedPoint(y, 0, ctx));
  if (!s) throw Error("SUNDIALS: SUNNonlinSol_FixedPoint failed");
  return s;
}

/// \brief A new CVODE memory block for the linear multistep method \p lmm (CV_BDF or CV_ADAMS).
/// \param lmm CV_BDF or CV_ADAMS.
/// \param ctx the context.
inline CvodeMemory make_cvode(int lmm, SUNContext ctx) {
  CvodeMemory m(CVodeCreate(lmm, ctx));
  if (!m) throw Error("SUNDIALS: CVodeCreate failed");
  return m;
}

}  // namespace sun
}  // namespace detail
}  // namespace rpr
