// The interface every integration backend implements (CVODE's adams/bdf and the explicit DOP853
// one-step method): integrate one smooth piece of a HybridSystem, stop exactly at a given time, report
// interpolated outputs and located roots of the backlash boundary functions.
#pragma once
#include <string>

#include "gearcore/model/hybrid_system.hpp"

namespace gearcore {

// adams, bdf: CVODE's linear multistep families; dop853: the explicit Dormand-Prince 8(5,3);
// propagator: precomputed transition matrices per contact branch and sub-interval of the mesh
// period (propagator.hpp), the model being affine in the state within a branch.
enum class Method { adams, bdf, dop853, propagator };

// The method of a name ("adams", "bdf", "dop853", "propagator"); throws InvalidArgument naming
// `method`.
Method method_from_name(const std::string& name);
const char* method_name(Method method);

// Every setting of an integration, whatever the analysis: the one carrier of them from the Python
// API down to the backends, validated once by validate() at each public entry point.
struct IntegratorOptions {
  Method method = Method::adams;
  double rtol = 1e-10;
  double atol = 1e-12;
  long max_steps = 10000000;  // per advance() call
  double max_step = 0.0;      // 0: no limit
  double bound = 1e6;         // |state component| beyond this: the response diverged
  // method "propagator" only: sub-intervals of the mesh period (0: chosen from the model) and the
  // degree of the Chebyshev series on each; rtol/atol are the precomputation's tolerance.
  int propagator_intervals = 0;
  int propagator_degree = 8;
  // method "propagator" only: where the propagator does not apply to a model (PropagatorRefused:
  // a stiffness waveform too rough for its series), integrate that model with dop853 instead of
  // failing (the sweeps' default method; Flow::backend() then says "dop853").
  bool propagator_fallback = false;
};

// InvalidArgument naming the option (rtol, atol, max_steps, max_step, bound) unless usable.
void validate(const IntegratorOptions& options);

struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;
  long jac_evals = 0;
  long restarts = 0;
};

struct Advance {
  enum Kind { output, stop, root } kind;
  double t;
  int root_index = -1;  // which root function vanished
  int root_dir = 0;     // +1 increasing, -1 decreasing
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // A backend owns solver memory (CVODE's, DOP853's stage buffers): copies would share or leak it.
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;
  // Attach the system; the backend may (re)allocate if its size changed. Call restart() next.
  virtual void bind(HybridSystem* system) = 0;
  // Start a new smooth piece at t0 with state y0 (length system->size()).
  virtual void restart(double t0, const double* y0) = 0;
  // Root directions to watch for each root function (+1, -1, or 0 for both).
  virtual void set_root_directions(const int* dirs) = 0;
  // Integrate towards t_stop, never past it. Returns at t_out (< t_stop, interpolated), exactly at
  // t_stop, or at the first located root, whichever comes first. Throws SolverError on failure.
  virtual Advance advance(double t_out, double t_stop) = 0;
  // State at the time the last advance() returned (or at the restart).
  virtual const double* y() const = 0;
  virtual IntegratorStats stats() const = 0;
  virtual std::string name() const = 0;

 protected:
  Integrator() = default;
};

}  // namespace gearcore
