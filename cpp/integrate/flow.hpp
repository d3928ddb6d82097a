// The hybrid flow of the gear model: integrates from stop to stop, holding the contact branch and
// the stiffness piece fixed on each smooth piece, switching the branch only at a located crossing
// of w3 = +-1 and restarting the integrator at every stiffness jump. Backend independent.
#pragma once
#include <limits>
#include <memory>
#include <vector>

#include "gearcore/integrate/integrator.hpp"
#include "gearcore/integrate/propagator.hpp"
#include "gearcore/common/interrupt.hpp"

namespace gearcore {

// Receives the state at requested sample times, with the contact branches (mode code) and every
// mesh's stiffness value there.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void sample(double t, const double* y, int mode, const double* kb) = 0;
};

std::unique_ptr<Integrator> make_integrator(const IntegratorOptions& options);

class Flow {
 public:
  explicit Flow(const IntegratorOptions& options);

  // The model must outlive the flow's use of it. ntangent columns of variational equations are
  // integrated with the state (0 for none, dim() for the full monodromy).
  void set_model(const Model& model, int ntangent = 0);
  // Start at time t0 from state y0 (dim() values); tangent0 is dim() x ntangent column-major
  // (identity columns when null). The contact branch is decided from y0.
  void reset(double t0, const double* y0, const double* tangent0 = nullptr);
  // Integrate to t_end, reporting the state at each of the sorted `times` in [t(), t_end].
  void run_to(double t_end, const double* times = nullptr, int ntimes = 0, SampleSink* sink = nullptr);

  // The start of every analysis of an attractor: the model's state alone, from y0 at tau = 0,
  // integrated over `transient` mesh periods (the flow then stands at phase 0 of that period).
  void settle(const Model& model, const double* y0, long transient);

  // The time of mesh phase `phase` in period k; every period boundary is computed by this.
  double time_at(long k, double phase) const;

  double t() const { return t_; }
  // Current state followed by the tangent columns.
  const double* y() const { return y_.data(); }
  double* y_mutable() { return y_.data(); }
  // Restart from the (edited) current state, e.g. after re-orthonormalising tangents.
  void restart_here();
  int mode() const { return sys_.mode; }
  const HybridSystem& system() const { return sys_; }
  long impacts() const { return impacts_; }
  // Entries into contact branch `mode` (-1, 0, +1) since reset(): a sweep reads which branches a
  // stretch of the orbit visited from the change of these counters.
  long entries(int mode) const { return entries_[mode + 1]; }
  long stops() const { return stops_; }
  // For method "propagator": steps are sub-intervals taken, rhs_evals those of the precomputation,
  // restarts the crossings located on the polynomials.
  IntegratorStats stats() const;
  std::string backend() const { return ptab_ ? "propagator" : integ_->name(); }
  // The precomputed table of method "propagator" (null for the other methods or before set_model).
  const PropagatorTable* propagator() const { return ptab_.get(); }

  void set_interrupt(Interrupt* interrupt) { interrupt_ = interrupt; }
  // |state component| above this bound raises Diverged.
  void set_bound(double bound) { bound_ = bound; }

 private:
  double next_boundary_time() const;
  void cross_boundary();
  void handle_root(const Advance& a);
  void set_directions();
  void check_bound() const;
  // Method "propagator" (propagator.cpp): the virtual start state of the current sub-interval from
  // y_, stepping, evaluation inside a sub-interval, and a located crossing.
  void prop_load();
  void prop_run_to(double t_end, const double* times, int ntimes, SampleSink* sink);
  void prop_eval(int b, double u, const double* z, double* out, double* Pu) const;
  double prop_u(double t) const;
  double prop_time(double u) const;
  double prop_first_crossing(double lo, double hi, int& mesh, int& to, double& theta) const;
  double prop_pair_crossing(double lo, double hi, int& mesh, int& to, double& theta) const;
  void prop_cross(double u, int mesh, int to, double theta);
  // Tabulates the current branch combination if the table lacks it (a train's, first met).
  void prop_need();
  // The table's block of the current combination: the pair's branch + 1 without the lookup.
  int pblock() const { return ptrain_ ? ptab_->block(sys_.mode) : sys_.mode + 1; }

  std::unique_ptr<Integrator> integ_;
  HybridSystem sys_;
  const Model* model_ = nullptr;
  std::vector<double> y_;
  double t_ = 0.0;
  long impacts_ = 0;
  long entries_[3] = {0, 0, 0};
  long stops_ = 0;
  Interrupt* interrupt_ = nullptr;
  // The longest span one integrator call covers (a mesh period or a forcing line's period):
  // where a period holds no stop (a continuous stiffness over a long common period, a hunting period
  // of thousands of mesh cycles) Ctrl-C is still polled that often. The extra output times do not
  // change the steps.
  double chunk_ = 0.0;
  double bound_ = std::numeric_limits<double>::infinity();

  IntegratorOptions options_;
  // Owned by this flow alone (its lazy blocks are filled in place, without a lock).
  std::shared_ptr<PropagatorTable> ptab_;
  std::unique_ptr<Model> refused_;  // the last model the propagator refused (fallen back from)
  int pk_ = 0;                   // current sub-interval of the period
  double pu_ = -1.0;             // position in it, t in [-1, 1]
  std::vector<double> pz_;       // virtual start state (and tangents) of sub-interval pk_
  mutable std::vector<double> pbuf_, pmat_, pw_, pload_;
  long psteps_ = 0, pcross_ = 0;
  bool ptrain_ = false;  // the table is a train's (set with every prop_need)
};

}  // namespace gearcore
