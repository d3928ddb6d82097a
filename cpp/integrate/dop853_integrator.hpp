// The explicit one-step backend: Dormand-Prince 8(5,3) with Hairer's error estimate, step-size
// control and 7th-order dense output, and event location on the dense output at w3 = +-1. For the
// gear model (non-stiff, one smooth linear piece between stops) it needs several times fewer
// right-hand-side evaluations than CVODE's Adams method, which restarts at low order at every stop.
#pragma once
#include <memory>
#include <string>

#include "gearcore/integrate/integrator.hpp"

namespace gearcore {

class Dop853Integrator final : public Integrator {
 public:
  // The flags of the SolverError it throws; the numbers are CVODE's for the same failures.
  static constexpr int kTooMuchWork = -1;   // more than max_steps step attempts in one advance()
  static constexpr int kStepTooSmall = -3;  // the step size fell to rounding level (error test)
  static constexpr int kIllInput = -22;     // advance() asked for a time before the current one

  // rtol, atol (state and tangent components alike), max_steps (step attempts per advance()) and
  // max_step (largest step in tau, 0: none) are used; `method` is ignored. Throws InvalidArgument.
  explicit Dop853Integrator(const IntegratorOptions& options);
  ~Dop853Integrator() override;

  // Storage is (re)allocated only when the system size changes; counters restart from zero.
  void bind(HybridSystem* system) override;
  void restart(double t0, const double* y0) override;
  // Reads the bound system's nroots() directions, no more.
  void set_root_directions(const int* dirs) override {
    for (int i = 0; i < HybridSystem::kMaxRoots; ++i) dirs_[i] = (dirs && i < nroots_) ? dirs[i] : 0;
  }
  Advance advance(double t_out, double t_stop) override;
  const double* y() const override;
  // steps: accepted steps; rhs_evals: every evaluation (stages, dense output, initial step
  // guesses); jac_evals: always 0; restarts: restart() calls after the first one since bind().
  IntegratorStats stats() const override;
  std::string name() const override { return "dop853"; }

  // Step attempts rejected by the error test since bind().
  long rejected_steps() const;
  // Steps whose dense output was built (for an interpolated output or an event check).
  long dense_steps() const;

  class Engine;  // the stepper, specialised on the system size (dop853_integrator.cpp)

 private:
  IntegratorOptions opt_;
  std::unique_ptr<Engine> engine_;
  int dirs_[HybridSystem::kMaxRoots] = {};
  int nroots_ = 0;
};

}  // namespace gearcore
