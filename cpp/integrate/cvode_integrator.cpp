// CVODE backend: the call order of SUNDIALS' examples/cvode/serial, every return flag checked,
// every message routed away from stderr and into the SolverError that reports it.
#include "gearcore/integrate/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <sstream>

#include "gearcore/common/errors.hpp"

namespace gearcore {
namespace {

int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  const auto* sys = static_cast<const HybridSystem*>(user);
  sys->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

int jac_fn(sunrealtype t, N_Vector /*y*/, N_Vector /*fy*/, SUNMatrix J, void* user, N_Vector,
           N_Vector, N_Vector) {
  const auto* sys = static_cast<const HybridSystem*>(user);
  sys->jacobian(t, SUNDenseMatrix_Data(J), static_cast<int>(SUNDenseMatrix_Rows(J)));
  return 0;
}

int root_fn(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  const auto* sys = static_cast<const HybridSystem*>(user);
  sys->roots(t, N_VGetArrayPointer(y), g);
  return 0;
}

}  // namespace

const char* CvodeIntegrator::flag_name(int flag) {
  switch (flag) {
    case CV_SUCCESS: return "CV_SUCCESS";
    case CV_TSTOP_RETURN: return "CV_TSTOP_RETURN";
    case CV_ROOT_RETURN: return "CV_ROOT_RETURN";
    case CV_WARNING: return "CV_WARNING";
    case CV_TOO_MUCH_WORK: return "CV_TOO_MUCH_WORK";
    case CV_TOO_MUCH_ACC: return "CV_TOO_MUCH_ACC";
    case CV_ERR_FAILURE: return "CV_ERR_FAILURE";
    case CV_CONV_FAILURE: return "CV_CONV_FAILURE";
    case CV_LINIT_FAIL: return "CV_LINIT_FAIL";
    case CV_LSETUP_FAIL: return "CV_LSETUP_FAIL";
    case CV_LSOLVE_FAIL: return "CV_LSOLVE_FAIL";
    case CV_RHSFUNC_FAIL: return "CV_RHSFUNC_FAIL";
    case CV_FIRST_RHSFUNC_ERR: return "CV_FIRST_RHSFUNC_ERR";
    case CV_REPTD_RHSFUNC_ERR: return "CV_REPTD_RHSFUNC_ERR";
    case CV_UNREC_RHSFUNC_ERR: return "CV_UNREC_RHSFUNC_ERR";
    case CV_RTFUNC_FAIL: return "CV_RTFUNC_FAIL";
    case CV_NLS_INIT_FAIL: return "CV_NLS_INIT_FAIL";
    case CV_NLS_SETUP_FAIL: return "CV_NLS_SETUP_FAIL";
    case CV_MEM_FAIL: return "CV_MEM_FAIL";
    case CV_MEM_NULL: return "CV_MEM_NULL";
    case CV_ILL_INPUT: return "CV_ILL_INPUT";
    case CV_NO_MALLOC: return "CV_NO_MALLOC";
    case CV_BAD_K: return "CV_BAD_K";
    case CV_BAD_T: return "CV_BAD_T";
    case CV_BAD_DKY: return "CV_BAD_DKY";
    case CV_TOO_CLOSE: return "CV_TOO_CLOSE";
    default: return "CV_UNKNOWN_FLAG";
  }
}

CvodeIntegrator::CvodeIntegrator(const IntegratorOptions& options) : opt_(options) { validate(opt_); }

CvodeIntegrator::~CvodeIntegrator() { release(); }

void CvodeIntegrator::release() {
  if (mem_) CVodeFree(&mem_);
  if (LS_) SUNLinSolFree(LS_);
  if (A_) SUNMatDestroy(A_);
  if (y_) N_VDestroy(y_);
  mem_ = nullptr;
  LS_ = nullptr;
  A_ = nullptr;
  y_ = nullptr;
  size_ = 0;
  nroots_ = -1;
  initialised_ = false;
}

void CvodeIntegrator::check(int flag, const char* call) const {
  if (flag >= 0) return;
  std::ostringstream os;
  os << "CVODE " << call << " failed with " << flag_name(flag) << " (" << flag << ")";
  if (!messages_.message.empty()) os << ": " << messages_.message;
  throw SolverError(flag, os.str());
}

void CvodeIntegrator::allocate(int size) {
  release();
  SUNContext ctx = ctx_.get();
  y_ = N_VNew_Serial(size, ctx);
  if (!y_) throw SolverError(CV_MEM_FAIL, "CVODE: N_VNew_Serial failed");
  N_VConst(0.0, y_);
  mem_ = CVodeCreate(opt_.method == Method::bdf ? CV_BDF : CV_ADAMS, ctx);
  if (!mem_) throw SolverError(CV_MEM_FAIL, "CVODE: CVodeCreate failed");
  if (!sundials_compat::install_cvode_error_handler(ctx, mem_, &messages_))
    throw SolverError(CV_ILL_INPUT, "CVODE: could not install the error handler");
  check(CVodeInit(mem_, rhs_fn, 0.0, y_), "CVodeInit");
  check(CVodeSStolerances(mem_, opt_.rtol, opt_.atol), "CVodeSStolerances");
  A_ = SUNDenseMatrix(size, size, ctx);
  if (!A_) throw SolverError(CV_MEM_FAIL, "CVODE: SUNDenseMatrix failed");
  LS_ = SUNLinSol_Dense(y_, A_, ctx);
  if (!LS_) throw SolverError(CV_MEM_FAIL, "CVODE: SUNLinSol_Dense failed");
  check(CVodeSetLinearSolver(mem_, LS_, A_), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(mem_, jac_fn), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem_, opt_.max_steps), "CVodeSetMaxNumSteps");
  if (opt_.max_step > 0.0) check(CVodeSetMaxStep(mem_, opt_.max_step), "CVodeSetMaxStep");
  // A restart on a backlash boundary starts with its root function exactly zero: expected.
  check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
  size_ = size;
}

void CvodeIntegrator::bind(HybridSystem* system) {
  sys_ = system;
  if (system->size() != size_) allocate(system->size());
  check(CVodeSetUserData(mem_, sys_), "CVodeSetUserData");
  if (system->nroots() != nroots_) {
    nroots_ = system->nroots();
    check(CVodeRootInit(mem_, nroots_, nroots_ > 0 ? root_fn : nullptr), "CVodeRootInit");
  }
  initialised_ = false;
  done_ = {};
}

void CvodeIntegrator::restart(double t0, const double* y0) {
  if (!sys_) throw SolverError(CV_MEM_NULL, "CVODE: restart() before bind()");
  if (initialised_) {
    const IntegratorStats s = stats();
    done_ = s;
    ++done_.restarts;
  }
  double* yd = N_VGetArrayPointer(y_);
  for (int i = 0; i < size_; ++i) yd[i] = y0[i];
  messages_ = {};
  check(CVodeReInit(mem_, t0, y_), "CVodeReInit");
  initialised_ = true;
}

void CvodeIntegrator::set_root_directions(const int* dirs) {
  if (nroots_ <= 0) return;
  int d[HybridSystem::kMaxRoots];
  for (int i = 0; i < nroots_; ++i) d[i] = dirs[i];
  check(CVodeSetRootDirection(mem_, d), "CVodeSetRootDirection");
}

Advance CvodeIntegrator::advance(double t_out, double t_stop) {
  check(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime");
  sunrealtype t = 0.0;
  const double tout = t_out < t_stop ? t_out : t_stop;
  const int flag = CVode(mem_, tout, y_, &t, CV_NORMAL);
  check(flag, "CVode");
  Advance a{Advance::output, t};
  if (flag == CV_ROOT_RETURN) {
    int found[HybridSystem::kMaxRoots] = {0, 0};
    check(CVodeGetRootInfo(mem_, found), "CVodeGetRootInfo");
    a.kind = Advance::root;
    for (int i = 0; i < nroots_; ++i)
      if (found[i] != 0) {
        a.root_index = i;
        a.root_dir = found[i] > 0 ? 1 : -1;
        break;
      }
  } else if (flag == CV_TSTOP_RETURN || t >= t_stop) {
    a.kind = Advance::stop;
    a.t = t_stop;
  }
  return a;
}

IntegratorStats CvodeIntegrator::stats() const {
  IntegratorStats s = done_;
  if (!mem_ || !initialised_) return s;
  long nst = 0, nfe = 0, nje = 0;
  CVodeGetNumSteps(mem_, &nst);
  CVodeGetNumRhsEvals(mem_, &nfe);
  CVodeGetNumJacEvals(mem_, &nje);
  s.steps += nst;
  s.rhs_evals += nfe;
  s.jac_evals += nje;
  return s;
}

std::string CvodeIntegrator::name() const {
  return std::string("cvode-") + (opt_.method == Method::bdf ? "bdf" : "adams");
}

}  // namespace gearcore
