// Run-up: one Model per mesh period (Omega_k, Pm_k), the flow restarted at phase 0 of each from the
// state where the previous period ended; samples are timed from the start of the run.
#include "gearcore/analysis/runup.hpp"

#include <cmath>

#include "gearcore/common/errors.hpp"

namespace gearcore {
namespace {

class Recorder final : public SampleSink {
 public:
  Recorder(RunupResult& r, int n) : r_(r), n_(n) {}
  void sample(double t, const double* y, int mode, const double* kb) override {
    r_.t.push_back(offset + t);
    r_.y.insert(r_.y.end(), y, y + n_);
    r_.force.push_back(model->mesh_force(y, mode, kb[0]));
    r_.contact.push_back(static_cast<std::int8_t>(mode));
  }
  const Model* model = nullptr;
  double offset = 0.0;

 private:
  RunupResult& r_;
  int n_;
};

}  // namespace

void validate(const Model& model, const RunupOptions& o) {
  if (model.is_train()) fail("model: a run-up changes the paper pair's Omega and Pm period by period; a train has neither");
  if (o.Omega.empty()) fail("Omega must give at least one mesh period");
  if (o.Pm.size() != o.Omega.size()) fail("Pm must have one value per mesh period, like Omega");
  for (double w : o.Omega)
    if (!(std::isfinite(w) && w > 0.0)) fail("Omega must be finite and positive in every period");
  for (double p : o.Pm)
    if (!(std::isfinite(p) && p >= 0.0)) fail("Pm must be finite and non-negative in every period");
  if (o.samples_per_period < 1) fail("samples_per_period must be at least 1");
  if (static_cast<double>(o.Omega.size()) * static_cast<double>(o.samples_per_period) > 5e8)
    fail("periods * samples_per_period is too large (more than 5e8 samples)");
  model.check_state(o.y0, "y0");
  validate(o.integrator);
}

RunupResult runup(const Model& model, const RunupOptions& o, Interrupt* interrupt) {
  validate(model, o);
  RunupResult r;
  const int n = model.dim();
  r.dim = n;
  const long np = static_cast<long>(o.Omega.size()), spp = o.samples_per_period;
  r.t.reserve(static_cast<size_t>(np * spp));
  r.y.reserve(static_cast<size_t>(np * spp * n));
  r.period_start.reserve(static_cast<size_t>(np));
  Flow flow(o.integrator);
  flow.set_interrupt(interrupt);
  flow.set_bound(o.integrator.bound);
  Recorder rec(r, n);
  std::vector<double> times(static_cast<size_t>(spp));
  std::vector<double> y;
  double tau = 0.0;
  long impacts = 0;
  try {
    for (long k = 0; k < np; ++k) {
      ModelParams p = model.params();
      p.Omega = o.Omega[static_cast<size_t>(k)];
      p.Pm = o.Pm[static_cast<size_t>(k)];
      const Model mk(p, model.stiffness());
      if (k == 0) y = o.y0.empty() ? default_initial_state(mk) : o.y0;
      flow.set_model(mk, 0);
      flow.reset(0.0, y.data());
      rec.model = &mk;
      rec.offset = tau;
      r.period_start.push_back(tau);
      for (long j = 0; j < spp; ++j)
        times[static_cast<size_t>(j)] = flow.time_at(0, Model::kTwoPi * static_cast<double>(j) / static_cast<double>(spp));
      const double T = flow.time_at(1, 0.0);
      flow.run_to(T, times.data(), static_cast<int>(spp), &rec);
      y.assign(flow.y(), flow.y() + n);
      tau += T;
      impacts += flow.impacts();
      r.periods = k + 1;
    }
  } catch (const Diverged& e) {
    r.status = Status::diverged;
    r.message = e.what();
    y.assign(flow.y(), flow.y() + n);
  }
  r.y_final = y;
  r.nsamples = static_cast<long>(r.t.size());
  if (r.status == Status::success) r.message = "The run-up finished successfully.";
  r.impacts = impacts;
  r.backend = flow.backend();
  return r;
}

}  // namespace gearcore
