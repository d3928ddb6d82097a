// simulate(): transient, recording, Poincare sampling; a diverging response ends the run early
// with status `diverged` and the samples recorded so far.
#include "gearcore/integrate/simulation.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <sstream>

#include "gearcore/common/errors.hpp"

namespace gearcore {
namespace {

class Recorder final : public SampleSink {
 public:
  Recorder(const Model& model, SimulationResult& r) : model_(model), r_(r), n_(model.dim()) {}
  void sample(double t, const double* y, int mode, const double* kb) override {
    r_.t.push_back(t);
    r_.y.insert(r_.y.end(), y, y + n_);
    for (int m = 0; m < model_.n_meshes(); ++m) {
      r_.force.push_back(model_.mesh_force(y, m, mode, kb[m]));
      r_.contact.push_back(static_cast<std::int8_t>(model_.is_train() ? branch_of(mode, m) : mode));
    }
  }

 private:
  const Model& model_;
  SimulationResult& r_;
  int n_;
};

}  // namespace

std::vector<double> default_initial_state(const Model& model) {
  std::vector<double> y(static_cast<size_t>(model.dim()), 0.0);
  if (model.is_train()) {
    // The static equilibrium under the mean load with every mesh in drive contact at its mean
    // stiffness: (B + sum_m kmean_m gain_m e_i^T) q = f0 + sum_m kmean_m beta_m gain_m.
    const TrainParams& t = model.train()->p;
    const int n = t.n;
    Eigen::MatrixXd K(n, n);
    Eigen::VectorXd f(n);
    for (int i = 0; i < n; ++i) {
      f(i) = t.f0[static_cast<size_t>(i)];
      for (int j = 0; j < n; ++j) K(i, j) = t.B[static_cast<size_t>(i * n + j)];
    }
    for (int m = 0; m < model.n_meshes(); ++m) {
      const TrainMesh& me = t.meshes[static_cast<size_t>(m)];
      const double k = model.stiffness(m).mean(), beta = me.backlash ? me.half_backlash : 0.0;
      for (int i = 0; i < n; ++i) {
        K(i, me.coordinate) += k * me.gain[static_cast<size_t>(i)];
        f(i) += k * beta * me.gain[static_cast<size_t>(i)];
      }
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.isInvertible()) {
      const Eigen::VectorXd q = lu.solve(f);
      bool finite = true;
      for (int i = 0; i < n; ++i) finite = finite && std::isfinite(q(i));
      if (finite)
        for (int i = 0; i < n; ++i) y[static_cast<size_t>(2 * i)] = q(i);
      if (finite) return y;
    }
    for (int m = 0; m < model.n_meshes(); ++m)
      if (model.mesh_backlash(m)) y[static_cast<size_t>(model.mesh_index(m))] = model.half_backlash(m);
    return y;
  }
  const double d = model.params().Pm / model.stiffness().mean();
  y[static_cast<size_t>(model.w3_index())] = model.params().backlash ? 1.0 + d : d;
  return y;
}

void validate(const Model& model, const SimulationOptions& o) {
  if (o.transient < 0) fail("transient must be a non-negative number of periods");
  if (o.periods < 1) fail("periods must be at least 1");
  if (o.samples_per_period < 1) fail("samples_per_period must be at least 1");
  if (static_cast<double>(o.periods) * static_cast<double>(o.samples_per_period) > 5e8)
    fail("periods * samples_per_period is too large (more than 5e8 samples)");
  model.check_state(o.y0, "y0");
  validate(o.integrator);
}

SimulationResult simulate(const Model& model, const SimulationOptions& o, Flow& flow, Interrupt* interrupt) {
  validate(model, o);
  SimulationResult r;
  const int n = model.dim();
  r.dim = n;
  r.meshes = model.n_meshes();
  const std::vector<double> y0 = o.y0.empty() ? default_initial_state(model) : o.y0;
  flow.set_interrupt(interrupt);
  flow.set_bound(o.integrator.bound);
  const long spp = o.samples_per_period;
  r.t.reserve(static_cast<size_t>(o.periods * spp));
  r.y.reserve(static_cast<size_t>(o.periods * spp * n));
  r.poincare.reserve(static_cast<size_t>(o.periods * n));
  Recorder rec(model, r);
  std::vector<double> times(static_cast<size_t>(spp));
  try {
    flow.settle(model, y0.data(), o.transient);
    for (long k = o.transient; k < o.transient + o.periods; ++k) {
      r.poincare.insert(r.poincare.end(), flow.y(), flow.y() + n);
      for (long j = 0; j < spp; ++j)
        times[static_cast<size_t>(j)] = flow.time_at(k, Model::kTwoPi * static_cast<double>(j) / static_cast<double>(spp));
      flow.run_to(flow.time_at(k + 1, 0.0), times.data(), static_cast<int>(spp), &rec);
    }
  } catch (const Diverged& e) {
    r.status = Status::diverged;
    r.message = e.what();
  }
  r.y_final.assign(flow.y(), flow.y() + n);
  r.nsamples = static_cast<long>(r.t.size());
  r.npoincare = static_cast<long>(r.poincare.size()) / n;
  if (r.status == Status::success) r.message = "The simulation finished successfully.";
  r.impacts = flow.impacts();
  r.stops = flow.stops();
  r.stats = flow.stats();
  r.backend = flow.backend();
  return r;
}

SimulationResult simulate(const Model& model, const SimulationOptions& o, Interrupt* interrupt) {
  validate(model, o);
  Flow flow(o.integrator);
  return simulate(model, o, flow, interrupt);
}

}  // namespace gearcore
