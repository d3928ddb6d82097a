// Dormand-Prince 8(5,3) after Hairer, Norsett and Wanner, "Solving Ordinary Differential Equations
// I" (2nd ed., section II.10) and their code dop853: same coefficients, error norm, step-size
// control and dense output. Added here: stops exactly at t_stop, outputs interpolated on the dense
// output; the event location on the dense output is dop853_events.hpp's.
#include "gearcore/integrate/dop853_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "gearcore/common/errors.hpp"
#include "gearcore/integrate/dop853_events.hpp"
#include "gearcore/integrate/dop853_tableau.hpp"

// x86 builds without AVX2 (the portable default) also carry an AVX2 + FMA copy of the stepping
// loop, selected at run time; builds for AVX2 (-march=native and the like) need none.
// -DGEARCORE_DOP853_AVX2=0 leaves it out (to test or time the portable loop alone); sanitizer
// builds leave it out too (the same source as the portable loop, at several times the build time).
#if !defined(GEARCORE_DOP853_AVX2) && defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GEARCORE_DOP853_AVX2 0
#endif
#endif
#if !defined(GEARCORE_DOP853_AVX2) && defined(__SANITIZE_ADDRESS__)
#define GEARCORE_DOP853_AVX2 0
#endif
#ifndef GEARCORE_DOP853_AVX2
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) && !defined(__AVX2__)
#define GEARCORE_DOP853_AVX2 1
#else
#define GEARCORE_DOP853_AVX2 0
#endif
#endif

namespace gearcore {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

#if GEARCORE_DOP853_AVX2
bool have_avx2_fma() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}
#endif

// Work arrays: of compile-time size when N > 0 (the loops over components unroll and vectorise),
// sized once at bind() when N == 0. Nothing is allocated while integrating.
template <int N>
struct Arrays {
  static constexpr int kBlocks = dp::kStages + 5;
  explicit Arrays(int) {}
  static constexpr int size() { return N; }
  double* block(int b) { return data[b]; }
  alignas(64) double data[kBlocks][N] = {};
};

template <>
struct Arrays<0> {
  static constexpr int kBlocks = dp::kStages + 5;
  explicit Arrays(int n) : n_(n), buf_(static_cast<size_t>(kBlocks) * static_cast<size_t>(n)) {}
  int size() const { return n_; }
  double* block(int b) { return buf_.data() + static_cast<size_t>(b) * static_cast<size_t>(n_); }
  int n_;
  std::vector<double> buf_;
};

}  // namespace

// The size-independent part of the stepper's interface; one virtual call per advance(), none per
// right-hand-side evaluation.
class Dop853Integrator::Engine {
 public:
  Engine(int state_size, int tangent_columns) : state_dim(state_size), tangents(tangent_columns) {}
  virtual ~Engine() = default;
  const int state_dim, tangents;  // the shape it was built for
  virtual void bind(HybridSystem* sys, const double* offsets, const int* components, int nroots) = 0;
  virtual void restart(double t0, const double* y0) = 0;
  virtual Advance advance(double t_out, double t_stop, const int* dirs) = 0;
  virtual const double* y() const = 0;
  IntegratorStats stats{};
  long rejected = 0;
  long dense = 0;
};

namespace {

// N: the system size; NS, NT: its state size and tangent columns. N = 0: sizes known at run time
// only, and the right-hand side is HybridSystem::rhs called as it is.
template <int N, int NS, int NT>
class Stepper final : public Dop853Integrator::Engine {
 public:
  Stepper(const IntegratorOptions& o, int state_size, int tangent_columns)
      : Engine(state_size, tangent_columns),
        a_(state_size * (1 + tangent_columns)),
        rtol_(o.rtol),
        atol_(o.atol),
        max_steps_(o.max_steps),
        hmax_(o.max_step) {
    for (int j = 0; j < dp::kStages; ++j) k_[j] = a_.block(j);
    y_ = a_.block(dp::kStages);
    y1_ = a_.block(dp::kStages + 1);
    yold_ = a_.block(dp::kStages + 2);
    yt_ = a_.block(dp::kStages + 3);
    yout_ = a_.block(dp::kStages + 4);
    out_ = y_;
  }

  void bind(HybridSystem* sys, const double* offsets, const int* components, int nroots) override {
    sys_ = sys;
    nroots_ = nroots;
    // The roots grouped by the component they watch (the paper's pair: both on w3), in order.
    ncomp_ = 0;
    for (int i = 0; i < nroots; ++i) {
      c_[i] = offsets[i];
      int g = 0;
      while (g < ncomp_ && comp_[g] != components[i]) ++g;
      if (g == ncomp_) {
        comp_[ncomp_] = components[i];
        comp_first_[ncomp_] = i;
        comp_count_[ncomp_] = 0;
        ++ncomp_;
      }
      ++comp_count_[g];
    }
    w_ = ncomp_ > 0 ? comp_[0] : 0;
    stats = {};
    rejected = 0;
    dense = 0;
    started_ = false;
    h_ = 0.0;  // a new problem: the first step is estimated again
    for (auto& row : h_piece_)
      for (double& h : row) h = 0.0;
    const Model& model = sys->model();
    kb_per_piece_ = true;
    for (int m = 0; m < model.n_meshes(); ++m) {
      const Stiffness::Kind kind = model.stiffness(m).kind();
      kb_per_piece_ = kb_per_piece_ && (kind == Stiffness::Kind::constant || kind == Stiffness::Kind::rectangular);
    }
    cached_piece_ = -1;
  }

  void restart(double t0, const double* y0) override {
    const int n = a_.size();
    for (int i = 0; i < n; ++i) y_[i] = y0[i];
    t_ = t0;
    fsal_ = false;
    have_step_ = false;
    root_pending_ = false;
    out_ = y_;
    if (started_) ++stats.restarts;
    started_ = true;
  }

  Advance advance(double t_out, double t_stop, const int* dirs) override {
    const double tout = std::min(t_out, t_stop);
    long attempts = 0;
    for (;;) {
      if (root_pending_) {
        if (tout < root_t_) return output_at(tout, t_stop);
        return take_root();
      }
      if (tout <= t_) {
        if (tout == t_) {
          out_ = y_;
          return {t_ >= t_stop ? Advance::stop : Advance::output, tout};
        }
        if (have_step_ && tout >= told_) return output_at(tout, t_stop);
        std::ostringstream os;
        os << "dop853: output time " << tout << " lies before the current time " << t_;
        throw SolverError(Dop853Integrator::kIllInput, os.str());
      }
      step(t_stop, dirs, attempts);
    }
  }

  const double* y() const override { return out_; }

 private:
  // HybridSystem::rhs, evaluated here so that it inlines into the stages: the model's rhs on the
  // current branch, then dPhi = J Phi for the tangent columns as a product of fixed size (a third
  // of the cost of the run-time sized Eigen product HybridSystem uses). For a stiffness constant
  // on each piece, kbar and J are read once per piece instead of at every evaluation.
  void rhs(double t, const double* y, double* dy) {
    ++stats.rhs_evals;
    if constexpr (N == 0) {
      sys_->rhs(t, y, dy);
    } else {
      const Model& m = sys_->model();
      const int mode = sys_->mode;
      if (!m.is_train()) {
        double kb;
        if (kb_per_piece_) {
          if (sys_->piece != cached_piece_ || mode != cached_mode_) {
            cached_kb_[0] = sys_->kbar(t);
            cached_piece_ = sys_->piece;
            cached_mode_ = mode;
            if constexpr (NT > 0) m.jacobian(J_, mode, cached_kb_[0]);
          }
          kb = cached_kb_[0];
        } else {
          kb = sys_->kbar(t);
          if constexpr (NT > 0) m.jacobian(J_, mode, kb);
        }
        m.pair_rhs(t, y, dy, mode, kb);
        tangents(y, dy);
        return;
      }
      double kb_now[kMaxMeshes];
      const double* kb = cached_kb_;
      if (kb_per_piece_) {
        if (sys_->piece != cached_piece_ || mode != cached_mode_) {
          sys_->kbars(t, cached_kb_);
          cached_piece_ = sys_->piece;
          cached_mode_ = mode;
          if constexpr (NT > 0) m.jacobian(J_, mode, cached_kb_);
        }
      } else {
        sys_->kbars(t, kb_now);
        kb = kb_now;
        if constexpr (NT > 0) m.jacobian(J_, mode, kb);
      }
      m.rhs(t, y, dy, mode, kb);
      tangents(y, dy);
    }
  }

  void tangents(const double* y, double* dy) {
    if constexpr (N != 0) {
      if constexpr (NT > 0) {
        // Column c of dPhi as a combination of the columns of J (column-major, NS x NS): whole
        // columns vectorise, where row-times-column products would need horizontal sums.
        const double* __restrict Phi = y + NS;
        double* __restrict dPhi = dy + NS;
        const double* __restrict J = J_;
#pragma GCC unroll 8
        for (int c = 0; c < NT; ++c) {  // unrolled: 7% off the full tangent integration
          double acc[NS];
          for (int r = 0; r < NS; ++r) acc[r] = J[r] * Phi[c * NS];
          for (int k = 1; k < NS; ++k) {
            const double p = Phi[c * NS + k];
            for (int r = 0; r < NS; ++r) acc[r] += J[k * NS + r] * p;
          }
          for (int r = 0; r < NS; ++r) dPhi[c * NS + r] = acc[r];
        }
      }
    }
  }

  // The interpolated state at tout inside the last step (tout < t_ or before a pending root).
  Advance output_at(double tout, double t_stop) {
    ensure_dense();
    interpolate((tout - told_) / hold_, yout_);
    out_ = yout_;
    return {tout >= t_stop ? Advance::stop : Advance::output, tout};
  }

  // Moves the solution to the pending root and discards the rest of the step: the caller usually
  // restarts there on the other branch, and otherwise integration goes on from the root.
  Advance take_root() {
    interpolate(root_theta_, yt_);
    std::swap(y_, yt_);
    y_[root_comp_] = c_[root_index_];  // exactly on the boundary: the root's own value there is 0
    t_ = root_t_;
    root_pending_ = false;
    have_step_ = false;
    fsal_ = false;
    out_ = y_;
    Advance a{Advance::root, t_};
    a.root_index = root_index_;
    a.root_dir = root_dir_;
    return a;
  }

  // The failures, kept out of line (and out of the flattened AVX2 step below).
  [[gnu::noinline, gnu::cold]] void step_too_small(double h) const {
    std::ostringstream os;
    os << "dop853: the step size " << h << " fell to rounding level at tau = " << t_;
    throw SolverError(Dop853Integrator::kStepTooSmall, os.str());
  }

  [[gnu::noinline, gnu::cold]] void too_much_work(double t_stop) const {
    std::ostringstream os;
    os << "dop853: more than max_steps = " << max_steps_ << " step attempts in one call, at tau = " << t_
       << " on the way to " << t_stop;
    throw SolverError(Dop853Integrator::kTooMuchWork, os.str());
  }

  // Hairer's starting step guess (his hinit): an explicit Euler probe of the second derivative.
  double initial_step(double t_stop, const double* f0) {
    const int n = a_.size();
    double dnf = 0.0, dny = 0.0;
    for (int i = 0; i < n; ++i) {
      const double sk = atol_ + rtol_ * std::fabs(y_[i]);
      dnf += (f0[i] / sk) * (f0[i] / sk);
      dny += (y_[i] / sk) * (y_[i] / sk);
    }
    double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * std::sqrt(dny / dnf);
    if (hmax_ > 0.0) h = std::min(h, hmax_);
    h = std::min(h, t_stop - t_);
    double* f1 = k_[1];
    for (int i = 0; i < n; ++i) yt_[i] = y_[i] + h * f0[i];
    rhs(t_ + h, yt_, f1);
    double der2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double sk = atol_ + rtol_ * std::fabs(y_[i]);
      der2 += ((f1[i] - f0[i]) / sk) * ((f1[i] - f0[i]) / sk);
    }
    der2 = std::sqrt(der2) / h;
    const double der12 = std::max(std::fabs(der2), std::sqrt(dnf));
    const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 1.0 / 8.0);
    h = std::min(100.0 * h, h1);
    if (hmax_ > 0.0) h = std::min(h, hmax_);
    return h;
  }

#if GEARCORE_DOP853_AVX2
  // The same step compiled for AVX2 and FMA, with everything it calls inlined (flatten), chosen at
  // run time where the processor has them: 4-wide stage combinations and tangent products make
  // the tangent columns about a third cheaper than with the SSE2 baseline of x86-64.
  [[gnu::target("avx2,fma"), gnu::flatten]] void step_avx2(double t_stop, const int* dirs, long& attempts) {
    step_portable(t_stop, dirs, attempts);
  }
#endif

  void step(double t_stop, const int* dirs, long& attempts) {
#if GEARCORE_DOP853_AVX2
    // The run-time sized stepper calls Eigen's general products: not worth flattening.
    if (N > 0 && have_avx2_fma()) return step_avx2(t_stop, dirs, attempts);
#endif
    step_portable(t_stop, dirs, attempts);
  }

  // One accepted step towards t_stop (never past it; shortened to land on it exactly), after as
  // many rejected attempts as the error test needs. Looks for events in the accepted step.
  void step_portable(double t_stop, const int* dirs, long& attempts) {
    using namespace dp;
    const int n = a_.size();
    double& h_kind = h_piece_[branch_of(sys_->mode, 0) + 1][std::min(std::max(sys_->piece, 0), kPieceKinds - 1)];
    if (fsal_) {
      std::swap(k_[0], k_[12]);  // the last step's end derivative starts this one
    } else {
      rhs(t_, y_, k_[0]);
      // A new piece. Free flight and mesh contact, soft and stiff mesh pieces have different time
      // scales: on a kind of piece seen before, start from the step last used there. The previous
      // piece's step would be rejected on entering a stiffer one (half the restarts of an
      // impacting response, 12 evaluations each).
      if (h_kind > 0.0) h_ = h_kind;
    }
    fsal_ = false;
    have_step_ = false;
    if (!(h_ > 0.0)) h_ = initial_step(t_stop, k_[0]);
    double* __restrict y1 = y1_;
    double* __restrict yt = yt_;
    const double* __restrict y = y_;
    const double* __restrict k0 = k_[0];
    double* __restrict k1 = k_[1];
    double* __restrict k2 = k_[2];
    double* __restrict k3 = k_[3];
    double* __restrict k4 = k_[4];
    double* __restrict k5 = k_[5];
    double* __restrict k6 = k_[6];
    double* __restrict k7 = k_[7];
    double* __restrict k8 = k_[8];
    double* __restrict k9 = k_[9];
    double* __restrict k10 = k_[10];
    double* __restrict k11 = k_[11];
    bool rejected_before = false;
    for (;;) {
      if (++attempts > max_steps_) too_much_work(t_stop);
      double h = h_;
      if (hmax_ > 0.0) h = std::min(h, hmax_);
      const double h_unclipped = h;
      const bool clipped = t_ + 1.01 * h >= t_stop;
      if (clipped) h = t_stop - t_;
      else if (0.1 * h <= std::fabs(t_) * kEps) step_too_small(h);
      const double t = t_;
      for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a1_0 * k0[i]);
      rhs(t + c1 * h, yt, k1);
      for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a2_0 * k0[i] + a2_1 * k1[i]);
      rhs(t + c2 * h, yt, k2);
      for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a3_0 * k0[i] + a3_2 * k2[i]);
      rhs(t + c3 * h, yt, k3);
      for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a4_0 * k0[i] + a4_2 * k2[i] + a4_3 * k3[i]);
      rhs(t + c4 * h, yt, k4);
      for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a5_0 * k0[i] + a5_3 * k3[i] + a5_4 * k4[i]);
      rhs(t + c5 * h, yt, k5);
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a6_0 * k0[i] + a6_3 * k3[i] + a6_4 * k4[i] + a6_5 * k5[i]);
      rhs(t + c6 * h, yt, k6);
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a7_0 * k0[i] + a7_3 * k3[i] + a7_4 * k4[i] + a7_5 * k5[i] + a7_6 * k6[i]);
      rhs(t + c7 * h, yt, k7);
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a8_0 * k0[i] + a8_3 * k3[i] + a8_4 * k4[i] + a8_5 * k5[i] + a8_6 * k6[i] +
                            a8_7 * k7[i]);
      rhs(t + c8 * h, yt, k8);
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a9_0 * k0[i] + a9_3 * k3[i] + a9_4 * k4[i] + a9_5 * k5[i] + a9_6 * k6[i] +
                            a9_7 * k7[i] + a9_8 * k8[i]);
      rhs(t + c9 * h, yt, k9);
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a10_0 * k0[i] + a10_3 * k3[i] + a10_4 * k4[i] + a10_5 * k5[i] + a10_6 * k6[i] +
                            a10_7 * k7[i] + a10_8 * k8[i] + a10_9 * k9[i]);
      rhs(t + c10 * h, yt, k10);
      for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (a11_0 * k0[i] + a11_3 * k3[i] + a11_4 * k4[i] + a11_5 * k5[i] + a11_6 * k6[i] +
                            a11_7 * k7[i] + a11_8 * k8[i] + a11_9 * k9[i] + a11_10 * k10[i]);
      rhs(t + c11 * h, yt, k11);
      // The 8th-order solution, and the two error estimators scaled by the tolerances.
      double err5 = 0.0, err3 = 0.0;
      for (int i = 0; i < n; ++i) {
        const double incr = a12_0 * k0[i] + a12_5 * k5[i] + a12_6 * k6[i] + a12_7 * k7[i] + a12_8 * k8[i] +
                            a12_9 * k9[i] + a12_10 * k10[i] + a12_11 * k11[i];
        y1[i] = y[i] + h * incr;
        // One division per component instead of two.
        const double inv_sk = 1.0 / (atol_ + rtol_ * std::max(std::fabs(y[i]), std::fabs(y1[i])));
        const double e3 = (incr - bhh0 * k0[i] - bhh8 * k8[i] - bhh11 * k11[i]) * inv_sk;
        const double e5 = (e5_0 * k0[i] + e5_5 * k5[i] + e5_6 * k6[i] + e5_7 * k7[i] + e5_8 * k8[i] +
                           e5_9 * k9[i] + e5_10 * k10[i] + e5_11 * k11[i]) * inv_sk;
        err3 += e3 * e3;
        err5 += e5 * e5;
      }
      double deno = err5 + 0.01 * err3;
      if (deno <= 0.0) deno = 1.0;
      const double err = h * err5 / std::sqrt(deno * static_cast<double>(n));
      // err^(1/8) by three square roots: pow()'s value to rounding, several times cheaper.
      const double fac11 = std::sqrt(std::sqrt(std::sqrt(err)));
      if (err <= 1.0) {
        double hnew = h / std::max(kGrowMax, std::min(kShrinkMax, fac11 / kSafe));
        if (hmax_ > 0.0) hnew = std::min(hnew, hmax_);
        if (rejected_before) hnew = std::min(hnew, h);
        // A step shortened to meet t_stop says nothing against the step size it replaced.
        if (clipped) hnew = std::max(hnew, rejected_before ? h : h_unclipped);
        const double t1 = clipped ? t_stop : t_ + h;
        rhs(t1, y1, k_[12]);
        ++stats.steps;
        told_ = t_;
        hold_ = h;
        t_ = t1;
        // Rotate the state buffers: y_ <- y1, yold_ <- y_ (kept for the dense output).
        double* spare = yold_;
        yold_ = y_;
        y_ = y1_;
        y1_ = spare;
        out_ = y_;
        h_ = hnew;
        h_kind = hnew;
        fsal_ = true;
        have_step_ = true;
        dense_ready_ = false;
        if (nroots_ > 0) find_event(dirs);
        return;
      }
      ++rejected;
      rejected_before = true;
      // A non-finite error (overflow in a stage) shrinks the step as much as the control allows.
      h_ = std::isfinite(fac11) ? h / std::min(kShrinkMax, fac11 / kSafe) : h / kShrinkMax;
    }
  }

  // The three extra stages of the continuous extension of the last step.
  void ensure_dense() {
    using namespace dp;
    if (dense_ready_) return;
    const int n = a_.size();
    const double h = hold_, t = told_;
    const double* __restrict y = yold_;
    // Indexed through k_, without restrict copies: these stages run once per dense step, not per
    // step attempt, so the compiler's aliasing checks cost little here.
    double* const* k = k_;
    double* __restrict yt = yt_;
    for (int i = 0; i < n; ++i)
      yt[i] = y[i] + h * (a13_0 * k[0][i] + a13_6 * k[6][i] + a13_7 * k[7][i] + a13_8 * k[8][i] +
                          a13_9 * k[9][i] + a13_10 * k[10][i] + a13_11 * k[11][i] + a13_12 * k[12][i]);
    rhs(t + c13 * h, yt, k[13]);
    for (int i = 0; i < n; ++i)
      yt[i] = y[i] + h * (a14_0 * k[0][i] + a14_5 * k[5][i] + a14_6 * k[6][i] + a14_7 * k[7][i] +
                          a14_10 * k[10][i] + a14_11 * k[11][i] + a14_12 * k[12][i] + a14_13 * k[13][i]);
    rhs(t + c14 * h, yt, k[14]);
    for (int i = 0; i < n; ++i)
      yt[i] = y[i] + h * (a15_0 * k[0][i] + a15_5 * k[5][i] + a15_6 * k[6][i] + a15_7 * k[7][i] +
                          a15_8 * k[8][i] + a15_12 * k[12][i] + a15_13 * k[13][i] + a15_14 * k[14][i]);
    rhs(t + c15 * h, yt, k[15]);
    // The coefficients of the watched components alone (w3 for the paper's pair), searched by the
    // event location; every other interpolation goes through interpolate()'s weights.
    for (int g = 0; g < std::max(ncomp_, 1); ++g) {
      const int w = ncomp_ > 0 ? comp_[g] : w_;
      double* rc = rcw_[g];
      const double ydiff = y_[w] - y[w], bspl = h * k[0][w] - ydiff;
      rc[0] = y[w];
      rc[1] = ydiff;
      rc[2] = bspl;
      rc[3] = ydiff - h * k[12][w] - bspl;
      for (int r = 0; r < 4; ++r) {
        const double* d = kD[r];
        rc[4 + r] = h * (d[0] * k[0][w] + d[1] * k[5][w] + d[2] * k[6][w] + d[3] * k[7][w] + d[4] * k[8][w] +
                         d[5] * k[9][w] + d[6] * k[10][w] + d[7] * k[11][w] + d[8] * k[12][w] + d[9] * k[13][w] +
                         d[10] * k[14][w] + d[11] * k[15][w]);
      }
    }
    dense_ready_ = true;
    ++dense;
  }

  // Hairer's contd8 at theta = (t - told) / h in [0, 1], every component, with its nested form
  // y0 + th (r1 + th1 (r2 + th (r3 + th1 (r4 + th (r5 + th1 (r6 + th r7)))))) expanded into
  // y0 + a (y1 - y0) + h sum_j w_j K_j: weights once per time, then 14 operations per component
  // instead of the 60 that building r4..r7 for every component takes (most steps with an event
  // or an output are interpolated once or twice).
  void interpolate(double th, double* __restrict out) const {
    using namespace dp;
    const int n = a_.size();
    const double th1 = 1.0 - th;
    const double a1 = th, a2 = th * th1, a3 = a2 * th, a4 = a3 * th1, a5 = a4 * th, a6 = a5 * th1, a7 = a6 * th;
    // r1 = ydiff, r2 = h K0 - ydiff, r3 = 2 ydiff - h K0 - h K12, r4..r7 = h sum_j d_rj K_j.
    const double a = a1 - a2 + 2.0 * a3;
    double wt[12];
    for (int j = 0; j < 12; ++j) wt[j] = a4 * kD[0][j] + a5 * kD[1][j] + a6 * kD[2][j] + a7 * kD[3][j];
    wt[0] += a2 - a3;  // K0
    wt[8] -= a3;       // K12
    const double h = hold_;
    const double* __restrict y0 = yold_;
    const double* __restrict y1 = y_;
    const double *k0 = k_[0], *k5 = k_[5], *k6 = k_[6], *k7 = k_[7], *k8 = k_[8], *k9 = k_[9], *k10 = k_[10],
                 *k11 = k_[11], *k12 = k_[12], *k13 = k_[13], *k14 = k_[14], *k15 = k_[15];
    for (int i = 0; i < n; ++i)
      out[i] = y0[i] + a * (y1[i] - y0[i]) +
               h * (wt[0] * k0[i] + wt[1] * k5[i] + wt[2] * k6[i] + wt[3] * k7[i] + wt[4] * k8[i] + wt[5] * k9[i] +
                    wt[6] * k10[i] + wt[7] * k11[i] + wt[8] * k12[i] + wt[9] * k13[i] + wt[10] * k14[i] +
                    wt[11] * k15[i]);
  }

  // The first crossing of a watched boundary in the accepted step (dop853_events.hpp); the dense
  // output is built only when the end data leave one possible.
  void find_event(const int* dirs) {
    dop853_events::Crossing first;
    int first_comp = w_;
    for (int g = 0; g < ncomp_; ++g) {
      const int w = comp_[g], r0 = comp_first_[g];
      const dop853_events::StepEnds ends{told_, hold_, yold_[w], y_[w], k_[0][w], k_[12][w]};
      const dop853_events::Crossing c =
          dop853_events::first_crossing(ends, c_ + r0, dirs + r0, comp_count_[g], [this, g] {
            ensure_dense();
            return static_cast<const double*>(rcw_[g]);
          });
      if (c.index >= 0 && c.theta < first.theta) {
        first = c;
        first.index += r0;
        first_comp = w;
      }
    }
    if (first.index < 0) return;
    root_pending_ = true;
    root_theta_ = first.theta;
    root_index_ = first.index;
    root_comp_ = first_comp;
    root_dir_ = first.dir;
    root_t_ = first.theta >= 1.0 ? t_ : told_ + first.theta * hold_;
    if (root_t_ > t_) root_t_ = t_;
  }

  Arrays<N> a_;
  double* k_[dp::kStages];
  // The watched components' coefficients r0..r7 of the continuous extension (w3's for the pair).
  double rcw_[kMaxMeshes][dp::kDense] = {};
  double* y_;     // state at t_
  double* y1_;    // the step's new state (then rotated into y_)
  double* yold_;  // state at the start of the last step
  double* yt_;    // stage argument
  double* yout_;  // interpolated output
  const double* out_;
  HybridSystem* sys_ = nullptr;
  double rtol_, atol_;
  long max_steps_;
  double hmax_;
  double t_ = 0.0, h_ = 0.0, told_ = 0.0, hold_ = 1.0;
  // The step last proposed on each kind of piece: contact branch x stiffness piece (the pieces
  // from kPieceKinds - 1 on share one entry).
  static constexpr int kPieceKinds = 8;
  double h_piece_[3][kPieceKinds] = {};
  bool fsal_ = false, have_step_ = false, dense_ready_ = false, started_ = false;
  int nroots_ = 0, w_ = 0, root_comp_ = 0;
  double c_[HybridSystem::kMaxRoots] = {};
  // Watched components: each one's roots are consecutive, comp_first_[g] .. + comp_count_[g].
  int ncomp_ = 0;
  int comp_[kMaxMeshes] = {}, comp_first_[kMaxMeshes] = {}, comp_count_[kMaxMeshes] = {};
  bool root_pending_ = false;
  double root_t_ = 0.0, root_theta_ = 0.0;
  int root_index_ = -1, root_dir_ = 0;
  // The stiffness value (and for tangents the Jacobian) of the current piece and branch.
  bool kb_per_piece_ = false;
  int cached_piece_ = -1, cached_mode_ = 0;
  double cached_kb_[kMaxMeshes] = {};
  alignas(64) double J_[NS > 0 ? NS * NS : 1] = {};
};

template <int N, int NS = 0, int NT = 0>
std::unique_ptr<Dop853Integrator::Engine> make_stepper(const IntegratorOptions& o, int n, int ntangent) {
  return std::make_unique<Stepper<N, NS, NT>>(o, n, ntangent);
}

// The shapes the analyses use get fixed-size steppers: dof 3 or 1, with no tangent, one (the
// largest Lyapunov exponent) or the full set (spectrum, monodromy). Others run at run-time size.
std::unique_ptr<Dop853Integrator::Engine> make_engine(const IntegratorOptions& o, int n, int nt) {
  if (n == 6) {
    if (nt == 0) return make_stepper<6, 6, 0>(o, n, nt);
    if (nt == 1) return make_stepper<12, 6, 1>(o, n, nt);
    if (nt == 6) return make_stepper<42, 6, 6>(o, n, nt);
  } else if (n == 2) {
    if (nt == 0) return make_stepper<2, 2, 0>(o, n, nt);
    if (nt == 1) return make_stepper<4, 2, 1>(o, n, nt);
    if (nt == 2) return make_stepper<6, 2, 2>(o, n, nt);
  }
  return make_stepper<0>(o, n, nt);
}

}  // namespace

Dop853Integrator::Dop853Integrator(const IntegratorOptions& options) : opt_(options) { validate(opt_); }

Dop853Integrator::~Dop853Integrator() = default;

void Dop853Integrator::bind(HybridSystem* system) {
  if (!engine_ || engine_->state_dim != system->n() || engine_->tangents != system->ntangent())
    engine_ = make_engine(opt_, system->n(), system->ntangent());
  // The event location works on the dense output of single components: the root functions are
  // y[component_i] - c_i, with the components and offsets c_i the system declares.
  const int nroots = system->nroots();
  nroots_ = nroots;
  double offsets[HybridSystem::kMaxRoots];
  int components[HybridSystem::kMaxRoots];
  for (int i = 0; i < nroots; ++i) {
    offsets[i] = system->root_offset(i);
    components[i] = system->root_component(i);
  }
  engine_->bind(system, offsets, components, nroots);
}

void Dop853Integrator::restart(double t0, const double* y0) {
  if (!engine_) throw SolverError(kIllInput, "dop853: restart() before bind()");
  engine_->restart(t0, y0);
}

Advance Dop853Integrator::advance(double t_out, double t_stop) {
  if (!engine_) throw SolverError(kIllInput, "dop853: advance() before bind()");
  return engine_->advance(t_out, t_stop, dirs_);
}

const double* Dop853Integrator::y() const { return engine_ ? engine_->y() : nullptr; }

IntegratorStats Dop853Integrator::stats() const { return engine_ ? engine_->stats : IntegratorStats{}; }

long Dop853Integrator::rejected_steps() const { return engine_ ? engine_->rejected : 0; }

long Dop853Integrator::dense_steps() const { return engine_ ? engine_->dense : 0; }

}  // namespace gearcore
