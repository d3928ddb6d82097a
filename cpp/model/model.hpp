// The nondimensional gear model: the paper's lateral-torsional pair (eq. 3 in the energy-consistent
// form of docs/errata.md items 1-3) or a general train of meshes (train.hpp). Parameters, validation,
// right-hand side and Jacobian for fixed contact branches and fixed stiffness values, so that each
// smooth piece of the flow is a linear ODE; the schedule of stiffness pieces over the period.
#pragma once
#include <memory>
#include <vector>
#include <cmath>

#include "gearcore/model/stiffness.hpp"
#include "gearcore/model/train.hpp"

namespace gearcore {

// Contact branch of the backlash dead zone, held fixed while integrating. A train's mode codes the
// branch b_m of every mesh m in balanced base 3, mode = sum_m b_m 3^m, so that a one-mesh model's
// mode is its branch.
enum Mode : int { kBackContact = -1, kSeparated = 0, kDriveContact = 1 };

// Branch of mesh m in a mode code, and the code with that branch replaced.
inline int branch_of(int mode, int m) {
  for (int i = 0; i < m; ++i) {
    const int d = ((mode % 3) + 3) % 3;
    mode = (mode - (d == 2 ? -1 : d)) / 3;
  }
  const int d = ((mode % 3) + 3) % 3;
  return d == 2 ? -1 : d;
}
inline int with_branch(int mode, int m, int b) {
  int p = 1;
  for (int i = 0; i < m; ++i) p *= 3;
  return mode + (b - branch_of(mode, m)) * p;
}

struct ModelParams {
  double c11 = 0.0, c22 = 0.0, c33 = 0.05;
  double k11 = 0.0, k22 = 0.0;
  double mass_ratio1 = 0.0, mass_ratio2 = 0.0;  // me/m1, me/m2
  double Pm = 0.0, Pa = 0.0, Ea = 0.0;
  double Omega = 1.0;
  int dof = 3;
  bool backlash = true;
};

class Model {
 public:
  // Throws InvalidArgument naming the parameter for any bad value.
  Model(const ModelParams& p, Stiffness stiffness);
  // A general train (train.hpp); one stiffness per mesh.
  Model(const TrainParams& p, std::vector<Stiffness> stiffness);

  bool is_train() const { return static_cast<bool>(train_); }
  // The paper model's parameters (a train's: its Omega, everything else default).
  const ModelParams& params() const { return p_; }
  const TrainData* train() const { return train_.get(); }
  // The first mesh's stiffness (the paper model's only one).
  const Stiffness& stiffness() const { return k_; }
  const Stiffness& stiffness(int m) const { return train_ ? train_->stiffness[static_cast<size_t>(m)] : k_; }
  int dim() const { return dim_; }
  int n_meshes() const { return train_ ? static_cast<int>(train_->p.meshes.size()) : 1; }
  // State index of mesh m's deflection (w3 for the paper model).
  int mesh_index(int m) const { return train_ ? 2 * train_->p.meshes[static_cast<size_t>(m)].coordinate : w3_index(); }
  int w3_index() const { return train_ ? mesh_index(0) : (p_.dof == 3 ? 4 : 0); }
  bool mesh_backlash(int m) const { return train_ ? train_->p.meshes[static_cast<size_t>(m)].backlash : p_.backlash; }
  double half_backlash(int m) const {
    return train_ ? train_->p.meshes[static_cast<size_t>(m)].half_backlash : 1.0;
  }
  double period() const { return kTwoPi / p_.Omega; }
  // Amplitude of the harmonic forcing, Pa + Ea Omega^2 (the paper model).
  double forcing_amplitude() const { return amp_; }

  // Root functions g_r = y[root_component(r)] - root_offset(r): w3 -+ 1 for the paper model, and
  // q_i -+ beta for every train mesh with backlash (r = 2j: the drive-flank boundary, 2j+1: the back).
  int n_roots() const { return train_ ? static_cast<int>(train_->root_mesh.size()) : (p_.backlash ? 2 : 0); }
  int root_mesh(int r) const { return train_ ? train_->root_mesh[static_cast<size_t>(r)] : 0; }
  int root_component(int r) const { return mesh_index(root_mesh(r)); }
  double root_offset(int r) const {
    return train_ ? train_->root_offset[static_cast<size_t>(r)] : (r == 0 ? 1.0 : -1.0);
  }

  // The schedule of smooth pieces over the period (phase Omega tau mod 2 pi): the stiffness's own
  // pieces for the paper model, the meshes' merged for a train.
  int n_pieces() const { return train_ ? static_cast<int>(train_->bounds.size()) : k_.n_pieces(); }
  double boundary(int i) const {
    if (!train_) return k_.boundary(i);
    return i >= n_pieces() ? kTwoPi : train_->bounds[static_cast<size_t>(i)];
  }
  bool is_jump(int i) const { return train_ ? train_->is_jump[static_cast<size_t>(i)] != 0 : k_.is_jump(i); }
  int piece_at(double phase) const;
  // Every mesh's stiffness value at time tau in piece `piece` of period `period`.
  void kbars(double tau, long period, int piece, double* kb) const {
    const double ph = p_.Omega * tau - kTwoPi * static_cast<double>(period);
    if (!train_) {
      kb[0] = k_.value_in_piece(ph, piece);
      return;
    }
    const int M = n_meshes();
    for (int m = 0; m < M; ++m) {
      const TrainMesh& me = train_->p.meshes[static_cast<size_t>(m)];
      const size_t at = static_cast<size_t>(piece * M + m);
      const double local = me.harmonic * ph + me.phase - kTwoPi * train_->mesh_cycle[at];
      kb[m] = train_->stiffness[static_cast<size_t>(m)].value_in_piece(local, train_->mesh_piece[at]);
    }
  }

  // Dead zone f(w3) on the given branch; the linear model ignores the branch.
  double dead_zone(double w3, int mode) const {
    if (!p_.backlash) return w3;
    return mode == kDriveContact ? w3 - 1.0 : (mode == kBackContact ? w3 + 1.0 : 0.0);
  }
  // d f / d w3 on the given branch.
  double dead_zone_slope(int mode) const { return (!p_.backlash || mode != kSeparated) ? 1.0 : 0.0; }
  // The branch (mode code) a state lies on (exactly on a boundary: decided by the velocity).
  int mode_from_state(const double* y) const;
  // InvalidArgument naming `name` unless y is empty or a finite state of dim() components.
  void check_state(const std::vector<double>& y, const char* name) const;

  // Nondimensional force of mesh m, c w' + kbar f(w), on its branch within `mode`.
  double mesh_force(const double* y, int m, int mode, double kbar) const {
    if (!train_) {
      const int i = w3_index();
      return p_.c33 * y[i + 1] + kbar * dead_zone(y[i], mode);
    }
    const TrainMesh& me = train_->p.meshes[static_cast<size_t>(m)];
    const double w = y[2 * me.coordinate];
    double f = w;
    if (me.backlash) {
      const int b = branch_of(mode, m);
      f = b == kDriveContact ? w - me.half_backlash : (b == kBackContact ? w + me.half_backlash : 0.0);
    }
    return me.damping * y[2 * me.coordinate + 1] + kbar * f;
  }
  double mesh_force(const double* y, int mode, double kbar) const { return mesh_force(y, 0, mode, kbar); }

  // dy/dtau for branches `mode` and stiffness values kb (one per mesh) at time tau.
  void rhs(double tau, const double* y, double* dy, int mode, const double* kb) const {
    if (train_) return train_rhs(tau, y, dy, mode, kb);
    pair_rhs(tau, y, dy, mode, kb[0]);
  }
  void rhs(double tau, const double* y, double* dy, int mode, double kbar) const { rhs(tau, y, dy, mode, &kbar); }
  // The paper pair's right-hand side (not a train).
  void pair_rhs(double tau, const double* y, double* dy, int mode, double kbar) const {
    const double P = p_.Pm + amp_ * std::cos(p_.Omega * tau);
    const int i = w3_index();
    const double Fn = p_.c33 * y[i + 1] + kbar * dead_zone(y[i], mode);
    if (p_.dof == 1) {
      dy[0] = y[1];
      dy[1] = P - Fn;
      return;
    }
    const double a1 = -p_.c11 * y[1] - p_.k11 * y[0] - p_.mass_ratio1 * Fn;
    const double a2 = -p_.c22 * y[3] - p_.k22 * y[2] + p_.mass_ratio2 * Fn;
    dy[0] = y[1];
    dy[1] = a1;
    dy[2] = y[3];
    dy[3] = a2;
    dy[4] = y[5];
    dy[5] = P - Fn + a1 - a2;
  }

  // Jacobian d(dy)/dy, column-major dim x dim, for branches `mode` and stiffness values kb. It does
  // not depend on the state: each smooth piece is linear.
  void jacobian(double* J, int mode, const double* kb) const;
  void jacobian(double* J, int mode, double kbar) const { jacobian(J, mode, &kbar); }

  // Mean trace of the Jacobian, -(c11 + c22 + (1 + me/m1 + me/m2) c33) (-c33 for dof = 1); for a
  // train -(trace A + sum_m gain_m[i_m] damping_m).
  double jacobian_trace() const;

  static constexpr double kTwoPi = 6.283185307179586476925286766559;

 private:
  // Inline, like the pair's, so that the integrators' fixed-size steppers compile it into their
  // stages. Small trains run a kernel of fixed size (dense couplings, unrolled); larger ones visit
  // only the nonzero couplings.
  void train_rhs(double tau, const double* y, double* dy, int mode, const double* kb) const {
    // Only the commonest shape is inlined: every kernel inlined into each of a stepper's stages
    // (flattened) made the pair itself, written as a train, 1.6x slower through the code's size.
    if (compact_.n == 3) return compact_rhs<3>(tau, y, dy, mode, kb[0]);
    train_rhs_other(tau, y, dy, mode, kb);
  }
  [[gnu::noinline]] void train_rhs_other(double tau, const double* y, double* dy, int mode, const double* kb) const {
    if (compact_.n > 0) {
      switch (compact_.n) {
        case 1: return compact_rhs<1>(tau, y, dy, mode, kb[0]);
        case 2: return compact_rhs<2>(tau, y, dy, mode, kb[0]);
        default: return compact_rhs<4>(tau, y, dy, mode, kb[0]);
      }
    }
    switch (train_->p.n) {
      case 1: return train_rhs_fixed<1>(tau, y, dy, mode, kb);
      case 2: return train_rhs_fixed<2>(tau, y, dy, mode, kb);
      case 3: return train_rhs_fixed<3>(tau, y, dy, mode, kb);
      case 4: return train_rhs_fixed<4>(tau, y, dy, mode, kb);
      default: return train_rhs_sparse(tau, y, dy, mode, kb);
    }
  }
  // One mesh, at most four coordinates and one cosine forcing at the excitation frequency (a pair
  // with its bearings, or with a motor): every coefficient held in the model itself, as the pair's
  // are, rather than behind the train's vectors.
  struct Compact {
    int n = 0;  // 0: not compact
    int coordinate = 0;
    bool backlash = true;
    double beta = 1.0, damping = 0.0;
    double f0[4] = {}, fc[4] = {}, g[4] = {};
    int nterms = 0;
    int row[32] = {}, index[32] = {};
    double coef[32] = {};
  };
  template <int N>
  void compact_rhs(double tau, const double* y, double* dy, int mode, double kb) const {
    const Compact& c = compact_;
    const int i0 = 2 * c.coordinate;
    const double w = y[i0];
    double f = w;
    if (c.backlash) f = mode == kDriveContact ? w - c.beta : (mode == kBackContact ? w + c.beta : 0.0);
    const double F = c.damping * y[i0 + 1] + kb * f;
    const double cs = std::cos(p_.Omega * tau);
    double a[N];
    for (int i = 0; i < N; ++i) a[i] = c.f0[i] + c.fc[i] * cs - c.g[i] * F;
    // The couplings' nonzeros only: a pair's bearings couple 4 of the 9 entries of A and of B.
    for (int k = 0; k < c.nterms; ++k) a[c.row[k]] += c.coef[k] * y[c.index[k]];
    for (int i = 0; i < N; ++i) {
      dy[2 * i] = y[2 * i + 1];
      dy[2 * i + 1] = a[i];
    }
  }
  template <int N>
  void train_rhs_fixed(double tau, const double* y, double* dy, int mode, const double* kb) const {
    const TrainData& d = *train_;
    const TrainParams& t = d.p;
    double a[N];
    const double* A = t.A.data();
    const double* B = t.B.data();
    const double* f0 = t.f0.data();
    for (int i = 0; i < N; ++i) {
      double s = f0[i];
      for (int j = 0; j < N; ++j) s -= A[i * N + j] * y[2 * j + 1] + B[i * N + j] * y[2 * j];
      a[i] = s;
    }
    add_forcing(tau, a, N);
    const int M = static_cast<int>(t.meshes.size());
    for (int m = 0; m < M; ++m) {
      const double F = mesh_force(y, m, mode, kb[m]);
      const double* g = t.meshes[static_cast<size_t>(m)].gain.data();
      for (int i = 0; i < N; ++i) a[i] -= g[i] * F;
    }
    for (int i = 0; i < N; ++i) {
      dy[2 * i] = y[2 * i + 1];
      dy[2 * i + 1] = a[i];
    }
  }
  void add_forcing(double tau, double* a, int n) const {
    const TrainData& d = *train_;
    const TrainParams& t = d.p;
    if (!d.rotated_order.empty()) {
      add_rotated_forcing(tau, a, n);
      return;
    }
    const size_t H = t.forcing.size();
    for (size_t h = 0; h < H; ++h) {
      const TrainHarmonic& f = t.forcing[h];
      const double x = f.order * t.Omega * tau;
      if (d.has_cos[h]) {
        const double c = std::cos(x);
        const double* v = f.cos.data();
        for (int i = 0; i < n; ++i) a[i] += v[i] * c;
      }
      if (d.has_sin[h]) {
        const double sn = std::sin(x);
        const double* v = f.sin.data();
        for (int i = 0; i < n; ++i) a[i] += v[i] * sn;
      }
    }
  }
  // cos and sin of order k from those of the previous order by rotation through Omega tau (a few
  // roundings per step, at most kRotations steps before a direct evaluation); a gap of more than
  // four orders is evaluated directly too.
  void add_rotated_forcing(double tau, double* a, int n) const {
    const TrainData& d = *train_;
    const double W = d.p.Omega;
    const double x1 = W * tau;
    const double c1 = std::cos(x1), s1 = std::sin(x1);
    double c = 1.0, s = 0.0;
    int k = 0, steps = TrainData::kRotations;
    const int* order = d.rotated_order.data();
    const double* v = d.rotated_coef.data();
    const size_t H = d.rotated_order.size();
    for (size_t h = 0; h < H; ++h, v += 2 * n) {
      const int gap = order[h] - k;
      if (gap <= 4 && steps + gap <= TrainData::kRotations) {
        for (int r = 0; r < gap; ++r) {
          const double cn = c * c1 - s * s1;
          s = s * c1 + c * s1;
          c = cn;
        }
        steps += gap;
      } else {
        const double x = order[h] * W * tau;
        c = std::cos(x);
        s = std::sin(x);
        steps = 0;
      }
      k = order[h];
      for (int i = 0; i < n; ++i) a[i] += v[i] * c + v[n + i] * s;
    }
  }
  void train_rhs_sparse(double tau, const double* y, double* dy, int mode, const double* kb) const {
    const TrainData& d = *train_;
    const TrainParams& t = d.p;
    const int n = t.n;
    double a[kMaxTrainCoordinates];  // q'' gathered first, then interleaved (n is at most this)
    const double* f0 = t.f0.data();
    for (int i = 0; i < n; ++i) a[i] = f0[i];
    for (const TrainData::Term& e : d.terms) a[e.row] += e.coef * y[e.index];
    add_forcing(tau, a, n);
    const int M = static_cast<int>(t.meshes.size());
    const TrainData::Gain* g = d.gains.data();
    const int* first = d.gain_first.data();
    for (int m = 0; m < M; ++m) {
      const double F = mesh_force(y, m, mode, kb[m]);
      for (int k = first[m]; k < first[m + 1]; ++k) a[g[k].row] -= g[k].value * F;
    }
    for (int i = 0; i < n; ++i) {
      dy[2 * i] = y[2 * i + 1];
      dy[2 * i + 1] = a[i];
    }
  }

  ModelParams p_;
  Stiffness k_;
  double amp_ = 0.0;
  int dim_ = 0;
  std::shared_ptr<const TrainData> train_;
  Compact compact_;
};

}  // namespace gearcore
