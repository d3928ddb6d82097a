// Benettin/QR Lyapunov spectrum on the hybrid flow. The tangent columns pass unchanged through the
// backlash switches (continuous vector field: saltation matrix = identity) and the stiffness
// jumps (fixed switching times), so Flow's tangents are the exact linearised flow.
#include "gearcore/analysis/lyapunov.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "gearcore/common/errors.hpp"
#include "gearcore/integrate/simulation.hpp"

namespace gearcore {
namespace {

// Householder QR of the N x m (m <= N) column-major matrix X: X is overwritten by the thin Q with
// R's diagonal made positive (columns of Q flipped), d receives R's diagonal before the flips.
// H_k = I - tau_k v_k v_k^T with v_k(k) = 1 maps column k to beta_k e_k (LAPACK's convention).
template <int N>
void householder_qr(double* X, int m, double* d) {
  double V[N * N], tau[N];
  for (int k = 0; k < m; ++k) {
    const double* x = X + k * N;
    double s = 0.0;
    for (int i = k + 1; i < N; ++i) s += x[i] * x[i];
    const double a = x[k];
    double beta = a, t = 0.0;
    if (s == 0.0) {
      for (int i = k + 1; i < N; ++i) V[k * N + i] = 0.0;
    } else {
      beta = std::sqrt(a * a + s);
      if (a >= 0.0) beta = -beta;
      const double inv = 1.0 / (a - beta);
      for (int i = k + 1; i < N; ++i) V[k * N + i] = x[i] * inv;
      t = (beta - a) / beta;
    }
    V[k * N + k] = 1.0;
    tau[k] = t;
    d[k] = beta;
    for (int c = k + 1; c < m; ++c) {
      double* y = X + c * N;
      double w = y[k];
      for (int i = k + 1; i < N; ++i) w += V[k * N + i] * y[i];
      w *= t;
      y[k] -= w;
      for (int i = k + 1; i < N; ++i) y[i] -= w * V[k * N + i];
    }
  }
  // Q = H_0 ... H_{m-1} [I; 0], accumulated backwards: H_k touches rows >= k, and columns < k of
  // the partial product are still unit vectors there.
  for (int c = 0; c < m; ++c)
    for (int i = 0; i < N; ++i) X[c * N + i] = i == c ? 1.0 : 0.0;
  for (int k = m - 1; k >= 0; --k)
    for (int c = k; c < m; ++c) {
      double* y = X + c * N;
      double w = 0.0;
      for (int i = k; i < N; ++i) w += V[k * N + i] * y[i];
      w *= tau[k];
      for (int i = k; i < N; ++i) y[i] -= w * V[k * N + i];
    }
  for (int c = 0; c < m; ++c)
    if (d[c] < 0.0)
      for (int i = 0; i < N; ++i) X[c * N + i] = -X[c * N + i];
}

// The same at a size known at run time only (trains: 2 x coordinates).
void householder_qr_dyn(double* X, int N, int m, double* d) {
  std::vector<double> V(static_cast<size_t>(N * N)), tau(static_cast<size_t>(N));
  for (int k = 0; k < m; ++k) {
    const double* x = X + k * N;
    double s = 0.0;
    for (int i = k + 1; i < N; ++i) s += x[i] * x[i];
    const double a = x[k];
    double beta = a, t = 0.0;
    if (s == 0.0) {
      for (int i = k + 1; i < N; ++i) V[static_cast<size_t>(k * N + i)] = 0.0;
    } else {
      beta = std::sqrt(a * a + s);
      if (a >= 0.0) beta = -beta;
      const double inv = 1.0 / (a - beta);
      for (int i = k + 1; i < N; ++i) V[static_cast<size_t>(k * N + i)] = x[i] * inv;
      t = (beta - a) / beta;
    }
    V[static_cast<size_t>(k * N + k)] = 1.0;
    tau[static_cast<size_t>(k)] = t;
    d[k] = beta;
    for (int c = k + 1; c < m; ++c) {
      double* y = X + c * N;
      double w = y[k];
      for (int i = k + 1; i < N; ++i) w += V[static_cast<size_t>(k * N + i)] * y[i];
      w *= t;
      y[k] -= w;
      for (int i = k + 1; i < N; ++i) y[i] -= w * V[static_cast<size_t>(k * N + i)];
    }
  }
  // Q = H_0 ... H_{m-1} [I; 0], accumulated backwards: H_k touches rows >= k, and columns < k of
  // the partial product are still unit vectors there.
  for (int c = 0; c < m; ++c)
    for (int i = 0; i < N; ++i) X[c * N + i] = i == c ? 1.0 : 0.0;
  for (int k = m - 1; k >= 0; --k)
    for (int c = k; c < m; ++c) {
      double* y = X + c * N;
      double w = 0.0;
      for (int i = k; i < N; ++i) w += V[static_cast<size_t>(k * N + i)] * y[i];
      w *= tau[static_cast<size_t>(k)];
      for (int i = k; i < N; ++i) y[i] -= w * V[static_cast<size_t>(k * N + i)];
    }
  for (int c = 0; c < m; ++c)
    if (d[c] < 0.0)
      for (int i = 0; i < N; ++i) X[c * N + i] = -X[c * N + i];
}

}  // namespace

void validate(const Model& model, const LyapunovOptions& o) {
  if (o.transient < 0) fail("transient must be a non-negative number of periods");
  if (o.periods < 1) fail("periods must be at least 1");
  if (o.renormalize < 1) fail("renormalize must be at least 1 period");
  if (o.renormalize > o.periods) fail("renormalize must not exceed periods");
  if (o.nexp < 0 || o.nexp > model.dim()) {
    std::ostringstream os;
    os << "n (number of exponents) must lie in [1, " << model.dim() << "] (0 for all), got " << o.nexp;
    fail(os.str());
  }
  if (o.blocks < 2) fail("blocks must be at least 2");
  model.check_state(o.y0, "y0");
  validate(o.integrator);
}

LyapunovResult lyapunov_from(const Model& model, const double* y, long periods, long renormalize, int nexp,
                             long blocks, Flow& flow) {
  const int n = model.dim();
  const int m = nexp > 0 ? nexp : n;
  flow.set_model(model, m);
  // The map is T-periodic: restarting the clock at tau = 0 keeps tau small (phase accuracy).
  flow.reset(0.0, y);

  LyapunovResult r;
  r.nexp = m;
  r.trace = model.jacobian_trace();
  const long nren = (periods + renormalize - 1) / renormalize;
  r.nrenorm = nren;
  r.running.reserve(static_cast<size_t>(nren * m));
  r.running_time.reserve(static_cast<size_t>(nren));

  const long nb = std::min<long>(blocks, nren);
  std::vector<double> sum_log(static_cast<size_t>(m), 0.0);
  std::vector<double> block_log(static_cast<size_t>(nb * m), 0.0);
  std::vector<double> block_time(static_cast<size_t>(nb), 0.0);

  // At most 6 x 6 (dof 3). One exponent (the sweeps' lambda_1): Eigen's HouseholderQR at stack
  // capacity (bit for bit the dynamic-size result, no allocation). Several: the hand-written
  // fixed-size Householder QR below, which costs a fraction of Eigen's general one (that cost as
  // much as the whole period's propagator steps when run after every period).
  // Other sizes (trains) take the run-time sized Householder QR, one or several exponents alike.
  constexpr int kMax = 6;
  const bool fixed = n == 6 || n == 2;
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMax, kMax>;
  Mat Phi(fixed ? n : 1, fixed ? m : 1), Q(fixed ? n : 1, fixed ? m : 1);
  const Mat I = Mat::Identity(fixed ? n : 1, fixed ? m : 1);
  Eigen::HouseholderQR<Mat> qr(fixed ? n : 1, fixed ? m : 1);
  std::vector<double> diag_buf(static_cast<size_t>(std::max(n, kMax)));
  double* diag = diag_buf.data();
  long k = 0;
  for (long j = 0; j < nren; ++j) {
    const long k1 = std::min(k + renormalize, periods);
    flow.run_to(flow.time_at(k1, 0.0));
    double* yt = flow.y_mutable() + n;
    // Thin Q in place of the tangents; columns flipped so that R has a positive diagonal (the basis
    // then evolves continuously instead of flipping sign at random from one renormalisation to the
    // next).
    if (!fixed) {
      householder_qr_dyn(yt, n, m, diag);
    } else if (m == 1) {
      Phi = Eigen::Map<const Eigen::MatrixXd>(yt, n, m);
      qr.compute(Phi);
      Q = qr.householderQ() * I;
      diag[0] = qr.matrixQR()(0, 0);
      if (diag[0] < 0.0) Q.col(0) = -Q.col(0);
      Eigen::Map<Eigen::MatrixXd>(yt, n, m) = Q;
    } else {
      if (n == 6) householder_qr<6>(yt, m, diag);
      else householder_qr<2>(yt, m, diag);
    }
    // Blocks cut the renormalisations into nb nearly equal runs (the first ones one longer).
    const long b = (j * nb) / nren;
    const double dt = flow.time_at(k1, 0.0) - flow.time_at(k, 0.0);
    block_time[static_cast<size_t>(b)] += dt;
    for (int i = 0; i < m; ++i) {
      const double l = std::log(std::fabs(diag[i]));
      sum_log[static_cast<size_t>(i)] += l;
      block_log[static_cast<size_t>(b * m + i)] += l;
    }
    flow.restart_here();
    const double t = flow.time_at(k1, 0.0);
    r.running_time.push_back(t);
    for (int i = 0; i < m; ++i) r.running.push_back(sum_log[static_cast<size_t>(i)] / t);
    k = k1;
  }
  r.time = flow.time_at(periods, 0.0);

  std::vector<double> lam(static_cast<size_t>(m)), err(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) {
    lam[static_cast<size_t>(i)] = sum_log[static_cast<size_t>(i)] / r.time;
    double mean = 0.0;
    for (long b = 0; b < nb; ++b) mean += block_log[static_cast<size_t>(b * m + i)] / block_time[static_cast<size_t>(b)];
    mean /= static_cast<double>(nb);
    double var = 0.0;
    for (long b = 0; b < nb; ++b) {
      const double e = block_log[static_cast<size_t>(b * m + i)] / block_time[static_cast<size_t>(b)] - mean;
      var += e * e;
    }
    err[static_cast<size_t>(i)] = nb >= 2 ? std::sqrt(var / static_cast<double>(nb - 1) / static_cast<double>(nb))
                                          : std::numeric_limits<double>::infinity();
  }
  // QR order is already descending for a generic spectrum; sort anyway so ties and degenerate
  // orbits give a well-defined order (stable sort: equal exponents keep their QR order).
  std::vector<int> order(static_cast<size_t>(m));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return lam[static_cast<size_t>(a)] > lam[static_cast<size_t>(b)]; });
  r.exponents.resize(static_cast<size_t>(m));
  r.error.resize(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) {
    r.exponents[static_cast<size_t>(i)] = lam[static_cast<size_t>(order[static_cast<size_t>(i)])];
    r.error[static_cast<size_t>(i)] = err[static_cast<size_t>(order[static_cast<size_t>(i)])];
  }
  std::vector<double> row(static_cast<size_t>(m));
  for (long j = 0; j < nren; ++j) {
    double* p = r.running.data() + j * m;
    for (int i = 0; i < m; ++i) row[static_cast<size_t>(i)] = p[order[static_cast<size_t>(i)]];
    std::copy(row.begin(), row.end(), p);
  }
  // Summed in QR order (the log-determinant identity holds for that sum exactly).
  r.sum = std::accumulate(lam.begin(), lam.end(), 0.0);
  r.y_final.assign(flow.y(), flow.y() + n);
  r.impacts = flow.impacts();
  r.stats = flow.stats();
  return r;
}

LyapunovResult lyapunov(const Model& model, const LyapunovOptions& o, Flow& flow, Interrupt* interrupt) {
  validate(model, o);
  const int n = model.dim();
  const std::vector<double> y0 = o.y0.empty() ? default_initial_state(model) : o.y0;
  flow.set_interrupt(interrupt);
  flow.set_bound(o.integrator.bound);
  flow.settle(model, y0.data(), o.transient);
  const std::vector<double> y(flow.y(), flow.y() + n);
  return lyapunov_from(model, y.data(), o.periods, o.renormalize, o.nexp, o.blocks, flow);
}

LyapunovResult lyapunov(const Model& model, const LyapunovOptions& o, Interrupt* interrupt) {
  validate(model, o);
  Flow flow(o.integrator);
  return lyapunov(model, o, flow, interrupt);
}

}  // namespace gearcore
