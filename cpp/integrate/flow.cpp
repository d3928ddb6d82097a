// The stop-to-stop driver of the hybrid gear flow, shared by every integration backend.
#include "gearcore/integrate/flow.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gearcore/integrate/cvode_integrator.hpp"
#include "gearcore/integrate/dop853_integrator.hpp"
#include "gearcore/common/errors.hpp"

namespace gearcore {
namespace {

// Two times closer than this are the same instant (period boundaries computed two ways).
double tiny(double t) { return 8.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(t)); }

}  // namespace

std::unique_ptr<Integrator> make_integrator(const IntegratorOptions& options) {
  // The propagator's own stepping lives in Flow; its precomputation uses the dop853 backend.
  if (options.method == Method::dop853 || options.method == Method::propagator)
    return std::make_unique<Dop853Integrator>(options);
  return std::make_unique<CvodeIntegrator>(options);
}

Flow::Flow(const IntegratorOptions& options)
    : integ_(make_integrator(options)), bound_(options.bound), options_(options) {}

void Flow::set_model(const Model& model, int ntangent) {
  if (ntangent < 0 || ntangent > model.dim()) throw InvalidArgument("ntangent must lie in [0, dim]");
  model_ = &model;
  sys_.bind(&model, ntangent);
  y_.assign(static_cast<size_t>(sys_.size()), 0.0);
  integ_->bind(&sys_);
  // A mesh period, or the period of a train's highest forcing line, whichever is shorter (not a
  // stiffness piece: CVODE's first step after a restart depends on its first output time, and the
  // pair's sweeps keep their bits).
  int hmax = 1;
  if (const TrainData* t = model.train()) {
    for (const TrainMesh& me : t->p.meshes) hmax = std::max(hmax, me.harmonic);
    for (const TrainHarmonic& h : t->p.forcing) hmax = std::max(hmax, h.order);
  }
  chunk_ = model.period() / hmax;
  if (options_.method == Method::propagator) {
    // One table per parameter set: a sweep or a Newton shooting calls set_model again and again.
    if (refused_ && same_model(*refused_, model)) {
      ptab_.reset();  // refused before: dop853 (propagator_fallback), without a second try
    } else if (!ptab_ || !same_model(*ptab_->model, model)) {
      try {
        ptab_ = build_propagator(model, options_);
        refused_.reset();
      } catch (const PropagatorRefused&) {
        if (!options_.propagator_fallback) throw;
        ptab_.reset();
        refused_ = std::make_unique<Model>(model);
      }
    }
    pz_.assign(y_.size(), 0.0);
    ptrain_ = ptab_ && ptab_->model->is_train();
  }
}

IntegratorStats Flow::stats() const {
  if (!ptab_) return integ_->stats();
  IntegratorStats s;
  s.steps = psteps_;
  s.rhs_evals = ptab_->rhs_evals;
  s.restarts = pcross_;
  return s;
}

void Flow::settle(const Model& model, const double* y0, long transient) {
  set_model(model, 0);
  reset(0.0, y0);
  run_to(time_at(transient, 0.0));
}

double Flow::time_at(long k, double phase) const {
  return (Model::kTwoPi * static_cast<double>(k) + phase) / model_->params().Omega;
}

void Flow::set_directions() {
  // Only the crossings that change a mesh's branch are watched; its roots come in pairs (drive
  // flank boundary, back flank boundary).
  static const int drive[2] = {-1, 0}, separated[2] = {1, -1}, back[2] = {0, 1};
  int dirs[HybridSystem::kMaxRoots] = {};
  const int nr = model_->n_roots();
  for (int r = 0; r + 1 < nr; r += 2) {
    const int b = branch_of(sys_.mode, model_->root_mesh(r));
    const int* d = b == kDriveContact ? drive : b == kBackContact ? back : separated;
    dirs[r] = d[0];
    dirs[r + 1] = d[1];
  }
  integ_->set_root_directions(dirs);
}

void Flow::reset(double t0, const double* y0, const double* tangent0) {
  if (!model_) throw InvalidArgument("Flow::reset before set_model");
  const int n = model_->dim(), m = sys_.ntangent();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(y0[i])) {
      std::ostringstream os;
      os << "y0 must be finite, y0[" << i << "] = " << y0[i];
      throw InvalidArgument(os.str());
    }
    y_[static_cast<size_t>(i)] = y0[i];
  }
  for (int c = 0; c < m; ++c)
    for (int r = 0; r < n; ++r)
      y_[static_cast<size_t>(n + c * n + r)] = tangent0 ? tangent0[c * n + r] : (r == c ? 1.0 : 0.0);
  t_ = t0;
  const double ph = model_->params().Omega * t0 / Model::kTwoPi;
  sys_.period = static_cast<long>(std::floor(ph));
  double phase = sys_.phase(t0);
  if (phase < 0.0) phase = 0.0;
  sys_.piece = model_->piece_at(phase);
  sys_.mode = model_->mode_from_state(y_.data());
  for (int m = 0; m < model_->n_meshes(); ++m) {
    const int w = model_->mesh_index(m);
    const double c = model_->half_backlash(m);
    if (branch_of(sys_.mode, m) != kSeparated || !model_->mesh_backlash(m) || y_[static_cast<size_t>(w + 1)] != 0.0 ||
        std::fabs(y_[static_cast<size_t>(w)]) != c)
      continue;
    // At rest exactly on a contact boundary the branch is the one the acceleration leads into:
    // the root finder cannot see a crossing that begins at its own zero. A separated mesh exerts
    // no stiffness force, so any stiffness value gives the acceleration.
    std::vector<double> dy(static_cast<size_t>(n));
    const std::vector<double> ones(static_cast<size_t>(model_->n_meshes()), 1.0);
    model_->rhs(t0, y_.data(), dy.data(), sys_.mode, ones.data());
    const double a = dy[static_cast<size_t>(w + 1)], side = y_[static_cast<size_t>(w)];
    if (side > 0.0 && a > 0.0) sys_.mode = with_branch(sys_.mode, m, kDriveContact);
    if (side < 0.0 && a < 0.0) sys_.mode = with_branch(sys_.mode, m, kBackContact);
  }
  impacts_ = 0;
  entries_[0] = entries_[1] = entries_[2] = 0;
  stops_ = 0;
  if (ptab_) {
    const PropagatorTable& P = *ptab_;
    pk_ = static_cast<int>(std::upper_bound(P.cut.begin(), P.cut.end(), phase) - P.cut.begin()) - 1;
    pk_ = std::max(0, std::min(pk_, P.M - 1));
    pu_ = std::max(-1.0, std::min(1.0, prop_u(t0)));
    if (pu_ >= 1.0) {  // rounding put the start on the next cut
      pu_ = -1.0;
      if (++pk_ == P.M) {
        pk_ = 0;
        ++sys_.period;
      }
    }
    if (pu_ - -1.0 <= 8.0 * std::numeric_limits<double>::epsilon()) pu_ = -1.0;
    sys_.piece = P.piece[static_cast<size_t>(pk_)];
    psteps_ = pcross_ = 0;
    prop_need();
    prop_load();
    return;
  }
  integ_->bind(&sys_);
  set_directions();
  integ_->restart(t_, y_.data());
}

void Flow::restart_here() {
  if (ptab_) {
    prop_need();
    prop_load();
    return;
  }
  set_directions();
  integ_->restart(t_, y_.data());
}

double Flow::next_boundary_time() const {
  const Model& s = *model_;
  if (sys_.piece + 1 >= s.n_pieces()) return time_at(sys_.period + 1, 0.0);
  return time_at(sys_.period, s.boundary(sys_.piece + 1));
}

void Flow::cross_boundary() {
  const Model& s = *model_;
  ++sys_.piece;
  if (sys_.piece >= s.n_pieces()) {
    sys_.piece = 0;
    ++sys_.period;
  }
  // The right-hand side jumps here: restart so no step straddles the discontinuity.
  if (s.is_jump(sys_.piece)) {
    ++stops_;
    integ_->restart(t_, y_.data());
  }
}

void Flow::handle_root(const Advance& a) {
  const int r = a.root_index, m = model_->root_mesh(r);
  y_[static_cast<size_t>(model_->root_component(r))] = model_->root_offset(r);  // exactly on the boundary
  int b;
  if (r % 2 == 0) b = a.root_dir > 0 ? kDriveContact : kSeparated;
  else b = a.root_dir < 0 ? kBackContact : kSeparated;
  if (b == branch_of(sys_.mode, m)) return;
  sys_.mode = with_branch(sys_.mode, m, b);
  ++impacts_;
  ++entries_[b + 1];
  set_directions();
  integ_->restart(t_, y_.data());
}

void Flow::check_bound() const {
  const int n = model_->dim();
  for (int i = 0; i < n; ++i) {
    const double v = y_[static_cast<size_t>(i)];
    if (!(std::fabs(v) <= bound_)) {
      std::ostringstream os;
      os << "the response diverged: |y[" << i << "]| = " << std::fabs(v) << " exceeds the bound " << bound_
         << " at tau = " << t_;
      throw Diverged(t_, os.str());
    }
  }
}

void Flow::run_to(double t_end, const double* times, int ntimes, SampleSink* sink) {
  if (!model_) throw InvalidArgument("Flow::run_to before set_model");
  if (ptab_) return prop_run_to(t_end, times, ntimes, sink);
  int si = 0;
  const size_t N = static_cast<size_t>(sys_.size());
  double kb[kMaxMeshes];
  auto emit_until = [&](double t) {
    while (si < ntimes && times[si] <= t + tiny(t)) {
      if (sink) {
        sys_.kbars(t_, kb);
        sink->sample(times[si], y_.data(), sys_.mode, kb);
      }
      ++si;
    }
  };
  emit_until(t_);
  while (t_ < t_end - tiny(t_end)) {
    if (interrupt_ && interrupt_->poll()) throw Interrupted();
    double tb = next_boundary_time();
    if (std::fabs(tb - t_end) <= tiny(t_end)) t_end = tb;
    const bool at_boundary = tb <= t_end;
    const double t_stop = at_boundary ? tb : t_end;
    while (t_stop - t_ > tiny(t_stop)) {
      double t_out = (si < ntimes && times[si] < t_stop - tiny(t_stop)) ? times[si] : t_stop;
      const bool chunked = t_out - t_ > chunk_ && t_ + chunk_ < t_stop - tiny(t_stop);
      if (chunked) t_out = t_ + chunk_;
      if (interrupt_ && interrupt_->poll()) throw Interrupted();
      const Advance a = integ_->advance(t_out, t_stop);
      std::copy(integ_->y(), integ_->y() + N, y_.begin());
      t_ = a.t;
      check_bound();
      if (a.kind == Advance::output && chunked) {
        continue;  // a poll point, not a sample
      } else if (a.kind == Advance::output) {
        if (sink) {
          sys_.kbars(t_, kb);
          sink->sample(times[si], y_.data(), sys_.mode, kb);
        }
        ++si;
      } else if (a.kind == Advance::root) {
        handle_root(a);
      } else {
        break;
      }
    }
    t_ = t_stop;
    if (at_boundary) cross_boundary();
    emit_until(t_);
  }
  emit_until(t_end);
}

}  // namespace gearcore
