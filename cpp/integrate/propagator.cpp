// The piecewise-affine propagator: its precomputation (per branch and sub-interval, the transition
// matrix, the affine term and their Chebyshev series, by the dop853 backend) and Flow's stepping
// with it (method "propagator"): whole sub-intervals under a certificate, crossings on the series.
#include "gearcore/integrate/propagator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "gearcore/common/errors.hpp"
#include "gearcore/integrate/chebyshev.hpp"
#include "gearcore/integrate/dop853_integrator.hpp"
#include "gearcore/integrate/flow.hpp"

namespace gearcore {
namespace {

constexpr int kMaxIntervals = 4096;
constexpr double kTwoPi = Model::kTwoPi;

// Two times closer than this are the same instant (as in flow.cpp).
double tiny(double t) { return 8.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(t)); }

[[noreturn]] void refuse(const std::string& why) { throw InvalidArgument("method='propagator': " + why); }
[[noreturn]] void refuse_model(const std::string& why) { throw PropagatorRefused("method='propagator': " + why); }

// The largest |eigenvalue| of the model's Jacobian over its branches and stiffness range (rad per
// unit tau): the sub-intervals are sized so that the fastest mode turns about a radian in each. A
// train's: with every mesh in contact and every mesh with backlash separated, at every mesh's
// least and greatest stiffness.
double fastest_rate(const Model& model) {
  const int n = model.dim();
  double w = 0.0;
  std::vector<double> J(static_cast<size_t>(n * n));
  const int nm = model.n_meshes();
  int all_drive = 0, all_separated = 0;
  for (int m = 0, p3 = 1; m < nm; ++m, p3 *= 3) {
    all_drive += p3;
    if (!model.mesh_backlash(m)) all_separated += p3;
  }
  const int modes[2] = {model.is_train() ? all_drive : kDriveContact, model.is_train() ? all_separated : kSeparated};
  for (int mode : modes) {
    for (int hi = 0; hi < 2; ++hi) {
      double kb[kMaxMeshes];
      for (int m = 0; m < nm; ++m) kb[m] = hi ? model.stiffness(m).max_value() : model.stiffness(m).min_value();
      model.jacobian(J.data(), mode, kb);
      Eigen::Map<const Eigen::MatrixXd> A(J.data(), n, n);
      const Eigen::VectorXcd ev = A.eigenvalues();
      for (int i = 0; i < n; ++i) w = std::max(w, std::abs(ev[i]));
    }
  }
  return w;
}

// Cut phases: every boundary of the model's schedule of pieces (a train's merged over its meshes)
// and the kinks of a table waveform (a train mesh's mapped to the common phase), each gap split
// evenly into pieces no longer than hmax.
std::vector<double> make_cuts(const Model& model, double hmax) {
  std::vector<double> base;
  for (int i = 0; i < model.n_pieces(); ++i) base.push_back(model.boundary(i));
  if (!model.is_train()) {
    const Stiffness& s = model.stiffness();
    if (s.kind() == Stiffness::Kind::table)
      for (double ph : s.table_phase())
        if (ph > 0.0 && ph < kTwoPi) base.push_back(ph);
  } else {
    for (int m = 0; m < model.n_meshes(); ++m) {
      const Stiffness& s = model.stiffness(m);
      if (s.kind() != Stiffness::Kind::table) continue;
      const TrainMesh& me = model.train()->p.meshes[static_cast<size_t>(m)];
      // Local phase harmonic ph + phase = tp + 2 pi c at the kink tp of cycle c.
      for (double tp : s.table_phase()) {
        const long c0 = static_cast<long>(std::floor((me.phase - tp) / kTwoPi));
        for (long c = c0; c <= c0 + me.harmonic + 1; ++c) {
          const double ph = (tp + kTwoPi * static_cast<double>(c) - me.phase) / me.harmonic;
          if (ph > 0.0 && ph < kTwoPi) base.push_back(ph);
        }
      }
    }
  }
  base.push_back(kTwoPi);
  std::sort(base.begin(), base.end());
  std::vector<double> cuts{0.0};
  for (size_t i = 0; i + 1 < base.size(); ++i) {
    const double a = base[i], b = base[i + 1];
    if (!(b - a > 1e-12)) continue;
    const int m = std::max(1, static_cast<int>(std::ceil((b - a) / hmax - 1e-9)));
    for (int j = 1; j <= m; ++j) cuts.push_back(j == m ? b : a + (b - a) * j / m);
    if (static_cast<int>(cuts.size()) > kMaxIntervals + 1) break;
  }
  return cuts;
}

template <int N>
void invert_affine(const double* src, double* dst) {
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;
  const Mat Phi = Eigen::Map<const Mat>(src);
  const Eigen::PartialPivLU<Mat> lu(Phi);
  Eigen::Map<Mat> inv(dst);
  inv = lu.inverse();
  Eigen::Map<Vec> g(dst + N * N);
  g = -lu.solve(Eigen::Map<const Vec>(src + N * N));
}

void invert_dynamic(int n, const double* src, double* dst) {
  const Eigen::Map<const Eigen::MatrixXd> Phi(src, n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Phi);
  Eigen::Map<Eigen::MatrixXd> inv(dst, n, n);
  inv = lu.inverse();
  Eigen::Map<Eigen::VectorXd> g(dst + n * n, n);
  g = -lu.solve(Eigen::Map<const Eigen::VectorXd>(src + n * n, n));
}

// Room for `blocks` blocks in every array (new ones zero).
void grow(PropagatorTable& P, int blocks) {
  const size_t n = static_cast<size_t>(P.n), M = static_cast<size_t>(P.M), D1 = static_cast<size_t>(P.D + 1);
  const size_t nw = static_cast<size_t>(P.nw), B = static_cast<size_t>(blocks);
  P.E.resize(B * M * n * (n + 1), 0.0);
  P.C.resize(B * M * D1 * n * (n + 1), 0.0);
  P.CI.resize(P.C.size(), 0.0);
  P.W.resize(B * M * nw * D1 * (n + 1), 0.0);
  P.S.resize(B * M * nw * 3 * (n + 1), 0.0);
  P.blocks = blocks;
}

// Empties the table for a new set of cuts: the pair's three branches in blocks 0, 1, 2 (mode + 1),
// a train's blocks none yet.
void clear_blocks(PropagatorTable& P) {
  P.E.clear();
  P.C.clear();
  P.CI.clear();
  P.W.clear();
  P.S.clear();
  std::fill(P.slot.begin(), P.slot.end(), -1);
  P.blocks = 0;
  if (!P.model->is_train()) {
    for (int b = 0; b < 3; ++b) P.slot[static_cast<size_t>(b)] = b;
    grow(P, 3);
  }
  P.fit_error = P.inverse_fit_error = 0.0;
  P.rhs_evals = 0;
}

// Integrates the n + 1 columns of each branch combination in `modes` (mode codes) over every
// sub-interval; fills their blocks of E, C, CI, W, S and the measured fit errors.
void fill(PropagatorTable& P, const IntegratorOptions& o, const std::vector<int>& modes) {
  const Model& model = *P.model;
  const int n = P.n, D = P.D, M = P.M, ne = n * (n + 1), nw = P.nw;
  const double Om = model.params().Omega;
  for (int mode : modes) {
    int& sl = P.slot[static_cast<size_t>(mode + P.offset)];
    if (sl < 0) {
      sl = P.blocks;
      grow(P, P.blocks + 1);
    }
  }
  IntegratorOptions io = o;
  io.method = Method::dop853;
  io.max_step = 0.0;
  Dop853Integrator integ(io);
  HybridSystem sys;
  sys.bind(&model, n);
  integ.bind(&sys);
  const int dirs[HybridSystem::kMaxRoots] = {};
  integ.set_root_directions(dirs);
  std::vector<int> wrow;  // state index of each watched row
  for (int j = 0; j < nw; ++j) wrow.push_back(P.watch.empty() ? model.w3_index() : model.mesh_index(P.watch[static_cast<size_t>(j)]));
  std::vector<double> y0(static_cast<size_t>(n * (n + 1)), 0.0);
  for (int c = 0; c < n; ++c) y0[static_cast<size_t>(n + c * n + c)] = 1.0;
  // Output points in increasing t: Lobatto nodes (fit) and the midpoints between them (check).
  std::vector<std::pair<double, int>> outs;  // (t, node index i or -1 - midpoint index)
  for (int i = D - 1; i >= 1; --i) outs.push_back({cheb::lobatto(i, D), i});
  for (int i = 0; i < D; ++i) outs.push_back({std::cos(cheb::kPi * (i + 0.5) / D), -1 - i});
  std::sort(outs.begin(), outs.end());
  const std::vector<double> A = cheb::lobatto_fit_matrix(D);
  std::vector<double> F(static_cast<size_t>((D + 1) * ne)), Fm(static_cast<size_t>(D * ne));
  std::vector<double> FI(F.size()), FIm(Fm.size());
  // [Phi | gamma] -> [Phi^-1 | -Phi^-1 gamma] (column-major n x (n + 1)), at fixed size.
  auto invert = [n](const double* src, double* dst) {
    if (n == 6) invert_affine<6>(src, dst);
    else if (n == 2) invert_affine<2>(src, dst);
    else invert_dynamic(n, src, dst);
  };
  // Chebyshev coefficients (D + 1 matrices) from the values at the Lobatto nodes.
  auto fit = [&](const std::vector<double>& values, double* C) {
    for (int j = 0; j <= D; ++j) {
      double* cj = C + j * ne;
      for (int e = 0; e < ne; ++e) cj[e] = 0.0;
      for (int i = 0; i <= D; ++i) {
        const double aji = A[static_cast<size_t>(j * (D + 1) + i)];
        const double* fi = &values[static_cast<size_t>(i * ne)];
        for (int e = 0; e < ne; ++e) cj[e] += aji * fi[e];
      }
    }
  };
  // The fit checked between its nodes, where an interpolant's error peaks.
  auto check = [&](const double* C, const std::vector<double>& mid, double& error) {
    for (int i = 0; i < D; ++i) {
      double T[41];
      cheb::basis(std::cos(cheb::kPi * (i + 0.5) / D), D, T);
      for (int e = 0; e < ne; ++e) {
        double v = 0.0;
        for (int j = 0; j <= D; ++j) v += T[j] * C[j * ne + e];
        error = std::max(error, std::fabs(v - mid[static_cast<size_t>(i * ne + e)]));
      }
    }
  };
  auto store = [&](const double* y, double* dst) {
    // [Phi | gamma] column-major from the integrator's [state | tangent columns].
    std::copy(y + n, y + n + n * n, dst);
    std::copy(y, y + n, dst + n * n);
  };
  for (int mode : modes) {
    const int b = P.block(mode);
    sys.mode = mode;
    for (int k = 0; k < M; ++k) {
      sys.piece = P.piece[static_cast<size_t>(k)];
      sys.period = 0;
      const double ta = P.cut[static_cast<size_t>(k)] / Om, tb = P.cut[static_cast<size_t>(k) + 1] / Om;
      integ.restart(ta, y0.data());
      store(y0.data(), &F[static_cast<size_t>(D * ne)]);  // node D is t = -1
      for (const auto& op : outs) {
        const double tau = ta + 0.5 * (op.first + 1.0) * (tb - ta);
        Advance a;
        do a = integ.advance(tau, tb);
        while (a.kind == Advance::root);
        double* dst = op.second >= 0 ? &F[static_cast<size_t>(op.second * ne)] : &Fm[static_cast<size_t>((-1 - op.second) * ne)];
        store(integ.y(), dst);
      }
      Advance a;
      do a = integ.advance(tb, tb);
      while (a.kind != Advance::stop);
      store(integ.y(), &F[0]);  // node 0 is t = +1
      std::copy(F.begin(), F.begin() + ne, P.E.begin() + static_cast<long>(P.eidx(b, k)));
      double* C = &P.C[P.cidx(b, k)];
      fit(F, C);
      for (int i = 0; i <= D; ++i) invert(&F[static_cast<size_t>(i * ne)], &FI[static_cast<size_t>(i * ne)]);
      for (int i = 0; i < D; ++i) invert(&Fm[static_cast<size_t>(i * ne)], &FIm[static_cast<size_t>(i * ne)]);
      fit(FI, &P.CI[P.cidx(b, k)]);
      for (int q = 0; q < nw; ++q) {
      const int w = wrow[static_cast<size_t>(q)];
      double* W = &P.W[P.widx(b, k) + static_cast<size_t>(q * (D + 1) * (n + 1))];
      for (int j = 0; j <= D; ++j)
        for (int c = 0; c <= n; ++c) W[c * (D + 1) + j] = C[j * ne + c * n + w];
      double* S = &P.S[P.sidx(b, k) + static_cast<size_t>(q * 3 * (n + 1))];
      for (int c = 0; c <= n; ++c) {
        double wm = 0.0, wp = 0.0, rest = 0.0;
        for (int j = 0; j <= D; ++j) {
          const double v = W[c * (D + 1) + j];
          wp += v;
          wm += (j % 2 ? -v : v);
          if (j >= 2) rest += std::fabs(v);
        }
        S[c] = wm;
        S[(n + 1) + c] = wp;
        S[2 * (n + 1) + c] =
            rest + std::fabs(W[c * (D + 1)] - 0.5 * (wp + wm)) + std::fabs(W[c * (D + 1) + 1] - 0.5 * (wp - wm));
      }
      }
      check(C, Fm, P.fit_error);
      check(&P.CI[P.cidx(b, k)], FIm, P.inverse_fit_error);
    }
  }
  P.rhs_evals += integ.stats().rhs_evals;
}

}  // namespace

size_t PropagatorTable::bytes() const {
  return sizeof(double) * (E.size() + C.size() + CI.size() + W.size() + S.size() + cut.size()) +
         piece.size() * sizeof(int);
}

size_t PropagatorTable::hot_bytes() const { return sizeof(double) * (E.size() + S.size()); }

bool same_model(const Model& a, const Model& b) {
  // A train's parameters live in one shared immutable object: one object is one model.
  if (a.is_train() || b.is_train()) return a.train() == b.train();
  const ModelParams &p = a.params(), &q = b.params();
  if (p.c11 != q.c11 || p.c22 != q.c22 || p.c33 != q.c33 || p.k11 != q.k11 || p.k22 != q.k22 ||
      p.mass_ratio1 != q.mass_ratio1 || p.mass_ratio2 != q.mass_ratio2 || p.Pm != q.Pm || p.Pa != q.Pa ||
      p.Ea != q.Ea || p.Omega != q.Omega || p.dof != q.dof || p.backlash != q.backlash)
    return false;
  const Stiffness &s = a.stiffness(), &t = b.stiffness();
  return s.kind() == t.kind() && s.contact_ratio() == t.contact_ratio() && s.high() == t.high() &&
         s.low() == t.low() && s.fourier_mean() == t.fourier_mean() && s.fourier_cos() == t.fourier_cos() &&
         s.fourier_sin() == t.fourier_sin() && s.scale() == t.scale() && s.table_phase() == t.table_phase() &&
         s.table_values() == t.table_values();
}

std::shared_ptr<PropagatorTable> build_propagator(const Model& model, const IntegratorOptions& o) {
  if (o.propagator_degree < 4 || o.propagator_degree > 40) {
    std::ostringstream os;
    os << "propagator_degree must lie in [4, 40], got " << o.propagator_degree;
    refuse(os.str());
  }
  if (o.propagator_intervals < 0 || o.propagator_intervals > kMaxIntervals) {
    std::ostringstream os;
    os << "propagator_intervals must lie in [0, " << kMaxIntervals << "] (0: automatic), got " << o.propagator_intervals;
    refuse(os.str());
  }
  if (!(o.rtol > 0.0) || !(o.atol > 0.0) || !std::isfinite(o.rtol) || !std::isfinite(o.atol))
    refuse("rtol and atol must be positive and finite");
  const auto t0 = std::chrono::steady_clock::now();
  auto P = std::make_shared<PropagatorTable>();
  P->model = std::make_unique<Model>(model);
  P->n = model.dim();
  P->D = o.propagator_degree;
  P->options = o;
  // The combinations tabulated up front: the pair's branches; a train's with every mesh in contact
  // and with every mesh with backlash separated (the sub-intervals are sized on these two), the
  // others when the flow first meets them.
  std::vector<int> eager;
  if (!model.is_train()) {
    P->offset = 1;
    P->slot.assign(3, -1);
    P->nw = 1;
    if (model.params().backlash) {
      P->watch.push_back(0);
      eager = {kBackContact, kSeparated, kDriveContact};
    } else {
      eager = {kDriveContact};
    }
  } else {
    int p3 = 1, all_drive = 0, all_separated = 0;
    for (int m = 0; m < model.n_meshes(); ++m, p3 *= 3) {
      all_drive += p3;
      if (model.mesh_backlash(m)) P->watch.push_back(m);
      else all_separated += p3;
    }
    P->offset = (p3 - 1) / 2;
    P->slot.assign(static_cast<size_t>(p3), -1);
    P->nw = static_cast<int>(P->watch.size());
    eager = {all_drive};
    if (all_separated != all_drive) eager.push_back(all_separated);
  }
  const double Om = model.params().Omega;
  const bool automatic = o.propagator_intervals == 0;
  // Clamped before the conversion: a slow mesh (or a NaN rate) would overflow int; past the limit
  // make_cuts stops and the model is refused below.
  const double m_auto = std::ceil(kTwoPi * fastest_rate(model) / Om);
  int m0 = !automatic ? o.propagator_intervals
                      : m_auto <= kMaxIntervals ? std::max(4, static_cast<int>(m_auto)) : kMaxIntervals + 1;
  const double fit_tol = std::max(100.0 * o.rtol, 1e-12);
  for (;;) {
    P->cut = make_cuts(model, kTwoPi / m0);
    P->M = static_cast<int>(P->cut.size()) - 1;
    if (P->M > kMaxIntervals) {
      std::ostringstream os;
      os << "the stiffness waveform needs more than " << kMaxIntervals
         << " sub-intervals of the mesh period (its jumps and kinks are cuts); use method='dop853'";
      refuse_model(os.str());
    }
    P->piece.resize(static_cast<size_t>(P->M));
    P->cut_is_jump.assign(static_cast<size_t>(P->M) + 1, 0);
    for (int k = 0; k < P->M; ++k) {
      const double mid = 0.5 * (P->cut[static_cast<size_t>(k)] + P->cut[static_cast<size_t>(k) + 1]);
      P->piece[static_cast<size_t>(k)] = model.piece_at(mid);
    }
    for (int i = 0; i < model.n_pieces(); ++i) {
      if (!model.is_jump(i)) continue;
      const auto it = std::lower_bound(P->cut.begin(), P->cut.end(), model.boundary(i) - 1e-12);
      if (it != P->cut.end()) P->cut_is_jump[static_cast<size_t>(it - P->cut.begin())] = 1;
    }
    clear_blocks(*P);
    fill(*P, o, eager);
    // The inverse series only seed a Newton step on the forward ones (prop_load): they need not
    // match the forward accuracy, only be close enough for that step to reach rounding.
    if ((P->fit_error <= fit_tol && P->inverse_fit_error <= 1e-8) || !automatic) break;
    if (P->M >= kMaxIntervals) {
      std::ostringstream os;
      os << "the Chebyshev series of degree " << P->D << " miss the flow by " << P->fit_error << " (more than "
         << fit_tol << ") even on " << P->M
         << " sub-intervals of the mesh period: the stiffness waveform is too rough; use method='dop853'";
      refuse_model(os.str());
    }
    m0 = std::min(kMaxIntervals, 2 * std::max(m0, P->M));
  }
  P->build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return P;
}

void extend_propagator(PropagatorTable& P, int mode) {
  if (P.block(mode) >= 0) return;
  const auto t0 = std::chrono::steady_clock::now();
  fill(P, P.options, {mode});
  P.build_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- Flow's stepping with the table -------------------------------------------------------------

double Flow::prop_u(double t) const {
  const PropagatorTable& P = *ptab_;
  const double a = P.cut[static_cast<size_t>(pk_)], b = P.cut[static_cast<size_t>(pk_) + 1];
  const double ph = model_->params().Omega * t - kTwoPi * static_cast<double>(sys_.period);
  return 2.0 * (ph - a) / (b - a) - 1.0;
}

double Flow::prop_time(double u) const {
  const PropagatorTable& P = *ptab_;
  const double a = P.cut[static_cast<size_t>(pk_)], b = P.cut[static_cast<size_t>(pk_) + 1];
  return time_at(sys_.period, a + 0.5 * (u + 1.0) * (b - a));
}

namespace {

// The stepping kernels, at the state dimension N fixed at compile time (2 or 6) so that the small
// products unroll and vectorise; matrices are column-major n x (n + 1) [Phi | gamma].
template <int N>
void series_k(const double* C, int D, const double* T, double* Pu) {
  constexpr int NE = N * (N + 1);
  double acc[NE];
  for (int e = 0; e < NE; ++e) acc[e] = T[0] * C[e];
  for (int j = 1; j <= D; ++j)
    for (int e = 0; e < NE; ++e) acc[e] += T[j] * C[j * NE + e];
  for (int e = 0; e < NE; ++e) Pu[e] = acc[e];
}

// out = sum_j T_j C_j [z; last]: the series applied to one vector (no tangents). The D + 1
// matrices of a sub-interval are one contiguous N x (N + 1)(D + 1) column-major matrix, so this is
// one matrix-vector product with N accumulators (where the matrix sum keeps N (N + 1) of them, more
// than the registers hold, and then applies it).
template <int N>
void apply_k(const double* C, int D, const double* T, const double* z, double last, double* out) {
  double acc[N] = {};
  for (int j = 0; j <= D; ++j) {
    const double* Cj = C + j * N * (N + 1);
    for (int c = 0; c < N; ++c) {
      const double v = T[j] * z[c];
      for (int r = 0; r < N; ++r) acc[r] += Cj[c * N + r] * v;
    }
    for (int r = 0; r < N; ++r) acc[r] += Cj[N * N + r] * (T[j] * last);
  }
  for (int r = 0; r < N; ++r) out[r] = acc[r];
}

template <int N>
void affine_k(const double* E, const double* z, double* x) {
  double acc[N];
  for (int r = 0; r < N; ++r) acc[r] = E[N * N + r];
  for (int c = 0; c < N; ++c)
    for (int r = 0; r < N; ++r) acc[r] += E[c * N + r] * z[c];
  for (int r = 0; r < N; ++r) x[r] = acc[r];
}

template <int N>
void linear_cols(const double* E, const double* Z, int m, double* X) {
  for (int q = 0; q < m; ++q) {
    double acc[N] = {};
    for (int c = 0; c < N; ++c)
      for (int r = 0; r < N; ++r) acc[r] += E[c * N + r] * Z[q * N + c];
    for (int r = 0; r < N; ++r) X[q * N + r] = acc[r];
  }
}

// The full tangent matrix (Lyapunov spectrum, monodromy) at a compile-time column count.
template <int N>
void linear_k(const double* E, const double* Z, int m, double* X) {
  if (m == N) linear_cols<N>(E, Z, N, X);
  else linear_cols<N>(E, Z, m, X);
}

// W holds the w3 row's coefficients column by column ((D + 1) per column of [Phi | gamma]), so
// that the D + 1 coefficients are formed side by side (vectorised over j).
template <int N>
void w3_k(const double* W, int D, const double* z, double* w) {
  const int L = D + 1;
  for (int j = 0; j < L; ++j) w[j] = W[N * L + j];
  for (int c = 0; c < N; ++c) {
    const double zc = z[c];
    const double* col = W + c * L;
    for (int j = 0; j < L; ++j) w[j] += col[j] * zc;
  }
}

// The same kernels at a run-time dimension (a train's state other than 2 or 6), the same sums in
// the same order. The outputs never alias the inputs.
constexpr int kMaxDim = 2 * kMaxTrainCoordinates;

void series_d(int n, const double* C, int D, const double* T, double* Pu) {
  const int ne = n * (n + 1);
  for (int e = 0; e < ne; ++e) Pu[e] = T[0] * C[e];
  for (int j = 1; j <= D; ++j)
    for (int e = 0; e < ne; ++e) Pu[e] += T[j] * C[j * ne + e];
}

void apply_d(int n, const double* C, int D, const double* T, const double* z, double last, double* out) {
  double acc[kMaxDim] = {};
  for (int j = 0; j <= D; ++j) {
    const double* Cj = C + j * n * (n + 1);
    for (int c = 0; c < n; ++c) {
      const double v = T[j] * z[c];
      for (int r = 0; r < n; ++r) acc[r] += Cj[c * n + r] * v;
    }
    for (int r = 0; r < n; ++r) acc[r] += Cj[n * n + r] * (T[j] * last);
  }
  for (int r = 0; r < n; ++r) out[r] = acc[r];
}

void affine_d(int n, const double* E, const double* z, double* x) {
  double acc[kMaxDim];
  for (int r = 0; r < n; ++r) acc[r] = E[n * n + r];
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r) acc[r] += E[c * n + r] * z[c];
  for (int r = 0; r < n; ++r) x[r] = acc[r];
}

void linear_d(int n, const double* E, const double* Z, int m, double* X) {
  for (int q = 0; q < m; ++q) {
    double acc[kMaxDim] = {};
    for (int c = 0; c < n; ++c)
      for (int r = 0; r < n; ++r) acc[r] += E[c * n + r] * Z[q * n + c];
    for (int r = 0; r < n; ++r) X[q * n + r] = acc[r];
  }
}

void w3_d(int n, const double* W, int D, const double* z, double* w) {
  const int L = D + 1;
  for (int j = 0; j < L; ++j) w[j] = W[n * L + j];
  for (int c = 0; c < n; ++c) {
    const double zc = z[c];
    const double* col = W + c * L;
    for (int j = 0; j < L; ++j) w[j] += col[j] * zc;
  }
}

void series_n(int n, const double* C, int D, const double* T, double* Pu) {
  if (n == 6) series_k<6>(C, D, T, Pu);
  else if (n == 2) series_k<2>(C, D, T, Pu);
  else series_d(n, C, D, T, Pu);
}
void affine_n(int n, const double* E, const double* z, double* x) {
  if (n == 6) affine_k<6>(E, z, x);
  else if (n == 2) affine_k<2>(E, z, x);
  else affine_d(n, E, z, x);
}
void linear_n(int n, const double* E, const double* Z, int m, double* X) {
  if (m <= 0) return;
  if (n == 6) linear_k<6>(E, Z, m, X);
  else if (n == 2) linear_k<2>(E, Z, m, X);
  else linear_d(n, E, Z, m, X);
}
void w3_n(int n, const double* W, int D, const double* z, double* w) {
  if (n == 6) w3_k<6>(W, D, z, w);
  else if (n == 2) w3_k<2>(W, D, z, w);
  else w3_d(n, W, D, z, w);
}
void apply_n(int n, const double* C, int D, const double* T, const double* z, double last, double* out) {
  if (n == 6) apply_k<6>(C, D, T, z, last, out);
  else if (n == 2) apply_k<2>(C, D, T, z, last, out);
  else apply_d(n, C, D, T, z, last, out);
}

// The virtual start z (and Z) of a sub-interval for the state y (and tangents Y) at u, from Pu and
// Pi, the forward and inverse maps' series at u: z = Pi [y; 1], then one Newton step on the forward
// series, so that Pu carries z to y to rounding, Z = Pi Y. Without the Newton step the inverse
// series would leave their mismatch with the forward ones (about 1e-12): w3 right after a crossing
// a hair on the wrong side of the boundary, and a bias at every crossing that a slowly contracting
// attractor adds up (15 times the Poincare error at the bench point). The step replaces the LU
// solve of the forward series that this took before, at a third of its cost.
template <int N>
void start_k(const double* Pu, const double* Pi, const double* y, int m, double* z) {
  double z0[N], r[N], d[N];
  affine_k<N>(Pi, y, z0);
  affine_k<N>(Pu, z0, r);
  for (int i = 0; i < N; ++i) r[i] = y[i] - r[i];
  linear_cols<N>(Pi, r, 1, d);
  for (int i = 0; i < N; ++i) z[i] = z0[i] + d[i];
  if (m > 0) linear_k<N>(Pi, y + N, m, z + N);
}

template <int N>
void start_vec(const double* C, const double* CI, int D, const double* T, const double* y, double* z) {
  double z0[N], r[N], d[N];
  apply_k<N>(CI, D, T, y, 1.0, z0);
  apply_k<N>(C, D, T, z0, 1.0, r);
  for (int i = 0; i < N; ++i) r[i] = y[i] - r[i];
  apply_k<N>(CI, D, T, r, 0.0, d);
  for (int i = 0; i < N; ++i) z[i] = z0[i] + d[i];
}

void start_d(int n, const double* Pu, const double* Pi, const double* y, int m, double* z) {
  double z0[kMaxDim], r[kMaxDim], d[kMaxDim];
  affine_d(n, Pi, y, z0);
  affine_d(n, Pu, z0, r);
  for (int i = 0; i < n; ++i) r[i] = y[i] - r[i];
  linear_d(n, Pi, r, 1, d);
  for (int i = 0; i < n; ++i) z[i] = z0[i] + d[i];
  if (m > 0) linear_d(n, Pi, y + n, m, z + n);
}

void start_vec_d(int n, const double* C, const double* CI, int D, const double* T, const double* y, double* z) {
  double z0[kMaxDim], r[kMaxDim], d[kMaxDim];
  apply_d(n, CI, D, T, y, 1.0, z0);
  apply_d(n, C, D, T, z0, 1.0, r);
  for (int i = 0; i < n; ++i) r[i] = y[i] - r[i];
  apply_d(n, CI, D, T, r, 0.0, d);
  for (int i = 0; i < n; ++i) z[i] = z0[i] + d[i];
}

}  // namespace

void Flow::prop_need() {
  ptrain_ = ptab_->model->is_train();
  if (pblock() < 0) extend_propagator(*ptab_, sys_.mode);
}

// out = state (and tangents) at u from the virtual start z on block b; Pu receives the
// n x (n + 1) propagator [Phi(u) | gamma(u)].
void Flow::prop_eval(int b, double u, const double* z, double* out, double* Pu) const {
  const PropagatorTable& P = *ptab_;
  const int n = P.n, D = P.D;
  double T[41];
  cheb::basis(u, D, T);
  const double* C = &P.C[P.cidx(b, pk_)];
  if (sys_.ntangent() == 0) {
    apply_n(n, C, D, T, z, 1.0, out);
    return;
  }
  series_n(n, C, D, T, Pu);
  affine_n(n, Pu, z, out);
  linear_n(n, Pu, z + n, sys_.ntangent(), out + n);
}

// The virtual start of sub-interval pk_ on the current branch: the state at its start that the
// propagator carries to y_ at pu_ (y_ itself at a cut).
void Flow::prop_load() {
  if (pu_ <= -1.0) {
    std::copy(y_.begin(), y_.end(), pz_.begin());
    return;
  }
  const PropagatorTable& P = *ptab_;
  const int n = P.n, m = sys_.ntangent(), D = P.D;
  double T[41];
  cheb::basis(pu_, D, T);
  const size_t c = P.cidx(pblock(), pk_);
  if (m == 0) {
    // start_k's steps on the series applied to vectors: z0 = Pi [y; 1], r = y - Pu [z0; 1],
    // z = z0 + Pi [r; 0].
    if (n == 6) start_vec<6>(&P.C[c], &P.CI[c], D, T, y_.data(), pz_.data());
    else if (n == 2) start_vec<2>(&P.C[c], &P.CI[c], D, T, y_.data(), pz_.data());
    else start_vec_d(n, &P.C[c], &P.CI[c], D, T, y_.data(), pz_.data());
    return;
  }
  if (n == 6 || n == 2) {
    double Pu[42], Pi[42];
    series_n(n, &P.C[c], D, T, Pu);
    series_n(n, &P.CI[c], D, T, Pi);
    if (n == 6) start_k<6>(Pu, Pi, y_.data(), m, pz_.data());
    else start_k<2>(Pu, Pi, y_.data(), m, pz_.data());
    return;
  }
  const size_t ne = static_cast<size_t>(n * (n + 1));
  pload_.resize(2 * ne);
  series_d(n, &P.C[c], D, T, pload_.data());
  series_d(n, &P.CI[c], D, T, pload_.data() + ne);
  start_d(n, pload_.data(), pload_.data() + ne, y_.data(), m, pz_.data());
}

// The pair's first crossing (its hot path, kept apart from the trains' loop over meshes): w3
// against +-1 on the series of w3 for the virtual start pz_.
double Flow::prop_pair_crossing(double lo, double hi, int& mesh, int& to, double& theta) const {
  const PropagatorTable& P = *ptab_;
  if (!model_->params().backlash) return NAN;
  const int n = P.n, D = P.D, mode = sys_.mode;
  const double* W = &P.W[P.widx(mode + 1, pk_)];
  const double* S = &P.S[P.sidx(mode + 1, pk_)];
  const double* z = pz_.data();
  // The cheap certificate first (3 n + 3 FMAs): w3 at both ends and a bound of its distance from
  // the chord between them; w3 then stays within [min end - spread, max end + spread].
  const int n1 = n + 1;
  double wm = S[n], wp = S[n1 + n], spread = S[2 * n1 + n];
  for (int c = 0; c < n; ++c) {
    wm += S[c] * z[c];
    wp += S[n1 + c] * z[c];
    spread += S[2 * n1 + c] * std::fabs(z[c]);
  }
  const double lo_w = std::min(wm, wp) - spread, hi_w = std::max(wm, wp) + spread;
  if (mode == kDriveContact ? lo_w > 1.0 : mode == kBackContact ? hi_w < -1.0 : (hi_w < 1.0 && lo_w > -1.0))
    return NAN;
  double w[41], a[41] = {};
  w3_n(n, W, D, z, w);
  // h > 0 inside the branch: drive w3 - 1, back -w3 - 1, separated 1 - w3 and w3 + 1.
  double best = NAN;
  auto try_one = [&](double sign, double offset, int target, double th) {
    for (int j = 0; j <= D; ++j) a[j] = sign * w[j];
    a[0] += offset;
    if (cheb::certainly_positive(a, D)) return;
    const double u = cheb::first_crossing(a, D, lo, hi);
    if (!std::isnan(u) && (std::isnan(best) || u < best)) {
      best = u;
      to = target;
      theta = th;
    }
  };
  mesh = 0;
  if (mode == kDriveContact) try_one(1.0, -1.0, kSeparated, 1.0);
  else if (mode == kBackContact) try_one(-1.0, -1.0, kSeparated, -1.0);
  else {
    try_one(-1.0, 1.0, kDriveContact, 1.0);
    try_one(1.0, 1.0, kBackContact, -1.0);
  }
  return best;
}

// The first crossing in [lo, hi] that changes a mesh's branch, on the series of each watched
// mesh's deflection for the virtual start pz_: its u (NaN if none), the mesh, the branch it enters
// and the boundary value of the deflection there (the earliest over the meshes).
double Flow::prop_first_crossing(double lo, double hi, int& mesh, int& to, double& theta) const {
  const PropagatorTable& P = *ptab_;
  if (!ptrain_) return prop_pair_crossing(lo, hi, mesh, to, theta);
  const int nwatch = static_cast<int>(P.watch.size());
  if (nwatch == 0) return NAN;
  const int n = P.n, D = P.D, blk = pblock();
  const double* z = pz_.data();
  const int n1 = n + 1;
  double best = NAN;
  double w[41], a[41] = {};
  for (int q = 0; q < nwatch; ++q) {
    const int mi = P.watch[static_cast<size_t>(q)];
    const int mode = branch_of(sys_.mode, mi);
    const double c = model_->half_backlash(mi);
    const double* W = &P.W[P.widx(blk, pk_) + static_cast<size_t>(q * (D + 1) * n1)];
    const double* S = &P.S[P.sidx(blk, pk_) + static_cast<size_t>(q * 3 * n1)];
    // The cheap certificate first (3 n + 3 FMAs): the deflection at both ends and a bound of its
    // distance from the chord between them; it then stays within [min end - spread, max end +
    // spread].
    double wm = S[n], wp = S[n1 + n], spread = S[2 * n1 + n];
    for (int i = 0; i < n; ++i) {
      wm += S[i] * z[i];
      wp += S[n1 + i] * z[i];
      spread += S[2 * n1 + i] * std::fabs(z[i]);
    }
    const double lo_w = std::min(wm, wp) - spread, hi_w = std::max(wm, wp) + spread;
    if (mode == kDriveContact ? lo_w > c : mode == kBackContact ? hi_w < -c : (hi_w < c && lo_w > -c)) continue;
    w3_n(n, W, D, z, w);
    // h > 0 inside the branch: drive w - c, back -w - c, separated c - w and w + c.
    auto try_one = [&](double sign, double offset, int target, double th) {
      for (int j = 0; j <= D; ++j) a[j] = sign * w[j];
      a[0] += offset;
      if (cheb::certainly_positive(a, D)) return;
      const double u = cheb::first_crossing(a, D, lo, hi);
      if (!std::isnan(u) && (std::isnan(best) || u < best)) {
        best = u;
        mesh = mi;
        to = target;
        theta = th;
      }
    };
    if (mode == kDriveContact) try_one(1.0, -c, kSeparated, c);
    else if (mode == kBackContact) try_one(-1.0, -c, kSeparated, -c);
    else {
      try_one(-1.0, c, kDriveContact, c);
      try_one(1.0, c, kBackContact, -c);
    }
  }
  return best;
}

// Switches mesh `mesh` to branch `to` at u, where its deflection = theta: the state there on the
// old combination's series (the deflection set exactly on the boundary, as Flow::handle_root
// does), then the virtual start of the new combination that reaches it (tabulated now if it is
// met for the first time). The tangents pass unchanged (the mesh force is continuous: the
// saltation matrix is identity).
void Flow::prop_cross(double u, int mesh, int to, double theta) {
  // y_ holds the state at the crossing until the sub-interval's end (or run_to's) replaces it.
  pmat_.resize(static_cast<size_t>(ptab_->n * (ptab_->n + 1)));
  prop_eval(pblock(), u, pz_.data(), y_.data(), pmat_.data());
  y_[static_cast<size_t>(model_->mesh_index(mesh))] = theta;
  sys_.mode = with_branch(sys_.mode, mesh, to);
  prop_need();
  ++impacts_;
  ++pcross_;
  ++entries_[to + 1];
  pu_ = u;
  prop_load();
}

void Flow::prop_run_to(double t_end, const double* times, int ntimes, SampleSink* sink) {
  const PropagatorTable& P = *ptab_;
  const int n = P.n, m = sys_.ntangent(), ne = n * (n + 1);
  const size_t N = y_.size();
  pbuf_.resize(N);
  pmat_.resize(static_cast<size_t>(ne));
  int si = 0;
  double kb[kMaxMeshes];
  auto emit_until = [&](double t) {
    while (si < ntimes && times[si] <= t + tiny(t)) {
      if (sink) {
        model_->kbars(t_, sys_.period, sys_.piece, kb);
        sink->sample(times[si], y_.data(), sys_.mode, kb);
      }
      ++si;
    }
  };
  emit_until(t_);
  long cuts_since_poll = 0;
  while (t_ < t_end - tiny(t_end)) {
    if (interrupt_ && ++cuts_since_poll >= 64) {
      cuts_since_poll = 0;
      if (interrupt_->poll()) throw Interrupted();
    }
    const double te = time_at(sys_.period, P.cut[static_cast<size_t>(pk_) + 1]);
    if (std::fabs(te - t_end) <= tiny(t_end)) t_end = te;
    const bool at_end = te <= t_end;
    const double t_stop = at_end ? te : t_end;
    const double u_stop = at_end ? 1.0 : std::min(1.0, prop_u(t_stop));
    int crossings = 0;
    for (;;) {
      int to = 0, mesh = 0;
      double theta = 0.0;
      // Right after a crossing the search starts a rounding step later (no re-detection).
      const double lo = crossings > 0 ? std::min(u_stop, pu_ + 1e-13) : pu_;
      const double uc = pu_ < u_stop ? (ptrain_ ? prop_first_crossing(lo, u_stop, mesh, to, theta)
                                                       : prop_pair_crossing(lo, u_stop, mesh, to, theta)) : NAN;
      const double t_lim = std::isnan(uc) ? t_stop : prop_time(uc);
      while (si < ntimes && times[si] < t_stop - tiny(t_stop) && times[si] < t_lim) {
        prop_eval(pblock(), prop_u(times[si]), pz_.data(), pbuf_.data(), pmat_.data());
        if (sink) {
          model_->kbars(times[si], sys_.period, sys_.piece, kb);
          sink->sample(times[si], pbuf_.data(), sys_.mode, kb);
        }
        ++si;
      }
      if (std::isnan(uc)) break;
      if (++crossings > 64) {
        std::ostringstream os;
        os << "propagator: more than 64 branch changes within one sub-interval at tau = " << prop_time(uc)
           << " (chattering at the backlash boundary)";
        throw SolverError(-4, os.str());
      }
      prop_cross(uc, mesh, to, theta);
    }
    ++psteps_;
    if (at_end) {
      const double* E = &P.E[P.eidx(pblock(), pk_)];
      affine_n(n, E, pz_.data(), y_.data());
      linear_n(n, E, pz_.data() + n, m, y_.data() + n);
      if (++pk_ == P.M) {
        pk_ = 0;
        ++sys_.period;
      }
      if (P.cut_is_jump[static_cast<size_t>(pk_)]) ++stops_;
      sys_.piece = P.piece[static_cast<size_t>(pk_)];
      pu_ = -1.0;
      for (size_t i = 0; i < N; ++i) pz_[i] = y_[i];
    } else {
      prop_eval(pblock(), u_stop, pz_.data(), y_.data(), pmat_.data());
      pu_ = u_stop;
    }
    t_ = t_stop;
    check_bound();
    emit_until(t_);
  }
  emit_until(t_end);
}

}  // namespace gearcore
