// The CVODE backend (Adams or BDF, Newton iteration with the dense linear solver and the analytic
// Jacobian, root finding on the backlash boundaries). One instance per thread, re-initialised
// between pieces and runs, rebuilt only when the system size changes.
#pragma once
#include <memory>

#include "gearcore/integrate/integrator.hpp"
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "gearcore/integrate/sundials_compat.hpp"

namespace gearcore {

class CvodeIntegrator final : public Integrator {
 public:
  explicit CvodeIntegrator(const IntegratorOptions& options);
  ~CvodeIntegrator() override;

  void bind(HybridSystem* system) override;
  void restart(double t0, const double* y0) override;
  void set_root_directions(const int* dirs) override;
  Advance advance(double t_out, double t_stop) override;
  const double* y() const override { return N_VGetArrayPointer(y_); }
  IntegratorStats stats() const override;
  std::string name() const override;

  // Name of a CVODE return flag, e.g. "CV_TOO_MUCH_WORK".
  static const char* flag_name(int flag);

 private:
  void allocate(int size);
  void release();
  void check(int flag, const char* call) const;

  IntegratorOptions opt_;
  HybridSystem* sys_ = nullptr;
  sundials_compat::Context ctx_;
  sundials_compat::MessageSink messages_;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  int size_ = 0;
  int nroots_ = -1;
  bool initialised_ = false;
  IntegratorStats done_;  // counters of the pieces already finished (CVodeReInit resets them)
};

}  // namespace gearcore
