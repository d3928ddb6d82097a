// Validation and the state-independent Jacobian of the nondimensional gear model.
#include "gearcore/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gearcore/common/errors.hpp"

namespace gearcore {
namespace {

void require_nonnegative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream os;
    os << name << " must be finite and non-negative, got " << v;
    throw InvalidArgument(os.str());
  }
}

}  // namespace

Model::Model(const ModelParams& p, Stiffness stiffness) : p_(p), k_(std::move(stiffness)) {
  if (p.dof != 1 && p.dof != 3) {
    std::ostringstream os;
    os << "dof must be 1 (torsional) or 3 (lateral-torsional), got " << p.dof;
    throw InvalidArgument(os.str());
  }
  require_nonnegative(p.c11, "c11");
  require_nonnegative(p.c22, "c22");
  require_nonnegative(p.c33, "c33");
  require_nonnegative(p.k11, "k11");
  require_nonnegative(p.k22, "k22");
  require_nonnegative(p.mass_ratio1, "mass_ratio1");
  require_nonnegative(p.mass_ratio2, "mass_ratio2");
  require_nonnegative(p.Pm, "Pm");
  require_nonnegative(p.Pa, "Pa");
  require_nonnegative(p.Ea, "Ea");
  if (!std::isfinite(p.Omega) || !(p.Omega > 0.0)) {
    std::ostringstream os;
    os << "Omega must be finite and positive, got " << p.Omega;
    throw InvalidArgument(os.str());
  }
  amp_ = p.Pa + p.Ea * p.Omega * p.Omega;
  if (!std::isfinite(amp_)) throw InvalidArgument("Pa + Ea*Omega^2 overflows");
  dim_ = 2 * p.dof;
}

Model::Model(const TrainParams& p, std::vector<Stiffness> stiffness)
    : k_(stiffness.empty() ? Stiffness::constant(1.0) : stiffness.front()) {
  train_ = make_train(p, std::move(stiffness));
  p_.Omega = p.Omega;
  p_.backlash = !train_->root_mesh.empty();
  dim_ = 2 * p.n;
  const bool one_cosine = p.forcing.empty() || (p.forcing.size() == 1 && p.forcing[0].order == 1 && !train_->has_sin[0]);
  if (p.n <= 4 && p.meshes.size() == 1 && one_cosine) {
    const TrainMesh& me = p.meshes[0];
    compact_.n = p.n;
    compact_.coordinate = me.coordinate;
    compact_.backlash = me.backlash;
    compact_.beta = me.half_backlash;
    compact_.damping = me.damping;
    for (int i = 0; i < p.n; ++i) {
      compact_.f0[i] = p.f0[static_cast<size_t>(i)];
      compact_.g[i] = me.gain[static_cast<size_t>(i)];
      if (!p.forcing.empty()) compact_.fc[i] = p.forcing[0].cos[static_cast<size_t>(i)];
    }
    for (const TrainData::Term& e : train_->terms) {
      compact_.row[compact_.nterms] = e.row;
      compact_.index[compact_.nterms] = e.index;
      compact_.coef[compact_.nterms] = e.coef;
      ++compact_.nterms;
    }
  }
}

int Model::piece_at(double phase) const {
  if (!train_) return k_.piece_at(phase);
  const auto& b = train_->bounds;
  const int i = static_cast<int>(std::upper_bound(b.begin(), b.end(), phase) - b.begin()) - 1;
  return std::max(0, std::min(i, n_pieces() - 1));
}

void Model::check_state(const std::vector<double>& y, const char* name) const {
  if (y.empty()) return;
  if (y.size() != static_cast<size_t>(dim())) {
    std::ostringstream os;
    os << name << " must have " << dim() << " components (2*dof), got " << y.size();
    fail(os.str());
  }
  for (size_t i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i])) {
      std::ostringstream os;
      os << name << " must be finite, " << name << "[" << i << "] = " << y[i];
      fail(os.str());
    }
}

int Model::mode_from_state(const double* y) const {
  if (train_) {
    int mode = 0, p3 = 1;
    for (int m = 0; m < n_meshes(); ++m, p3 *= 3) {
      const TrainMesh& me = train_->p.meshes[static_cast<size_t>(m)];
      int b = kDriveContact;
      if (me.backlash) {
        const double w = y[2 * me.coordinate], v = y[2 * me.coordinate + 1], c = me.half_backlash;
        b = (w > c || (w == c && v > 0.0)) ? kDriveContact : (w < -c || (w == -c && v < 0.0)) ? kBackContact : kSeparated;
      }
      mode += b * p3;
    }
    return mode;
  }
  if (!p_.backlash) return kDriveContact;
  const double w = y[w3_index()], v = y[w3_index() + 1];
  if (w > 1.0 || (w == 1.0 && v > 0.0)) return kDriveContact;
  if (w < -1.0 || (w == -1.0 && v < 0.0)) return kBackContact;
  return kSeparated;
}

void Model::jacobian(double* J, int mode, const double* kb) const {
  const int n = dim();
  for (int i = 0; i < n * n; ++i) J[i] = 0.0;
  auto at = [J, n](int row, int col) -> double& { return J[row + n * col]; };
  if (train_) {
    const TrainParams& t = train_->p;
    const int q = t.n;
    for (int i = 0; i < q; ++i) {
      at(2 * i, 2 * i + 1) = 1.0;
      for (int j = 0; j < q; ++j) {
        at(2 * i + 1, 2 * j) = -t.B[static_cast<size_t>(i * q + j)];
        at(2 * i + 1, 2 * j + 1) = -t.A[static_cast<size_t>(i * q + j)];
      }
    }
    for (int m = 0; m < n_meshes(); ++m) {
      const TrainMesh& me = t.meshes[static_cast<size_t>(m)];
      const double slope = (!me.backlash || branch_of(mode, m) != kSeparated) ? kb[m] : 0.0;
      const int c = me.coordinate;
      for (int i = 0; i < q; ++i) {
        const double g = me.gain[static_cast<size_t>(i)];
        at(2 * i + 1, 2 * c) -= g * slope;
        at(2 * i + 1, 2 * c + 1) -= g * me.damping;
      }
    }
    return;
  }
  const double kbar = kb[0];
  const double ks = kbar * dead_zone_slope(mode);  // dFn/dw3
  const double cs = p_.c33;                        // dFn/dw3'
  if (p_.dof == 1) {
    at(0, 1) = 1.0;
    at(1, 0) = -ks;
    at(1, 1) = -cs;
    return;
  }
  const double r1 = p_.mass_ratio1, r2 = p_.mass_ratio2;
  at(0, 1) = 1.0;
  at(2, 3) = 1.0;
  at(4, 5) = 1.0;
  // a1 = -c11 w1' - k11 w1 - r1 Fn
  at(1, 0) = -p_.k11;
  at(1, 1) = -p_.c11;
  at(1, 4) = -r1 * ks;
  at(1, 5) = -r1 * cs;
  // a2 = -c22 w2' - k22 w2 + r2 Fn
  at(3, 2) = -p_.k22;
  at(3, 3) = -p_.c22;
  at(3, 4) = r2 * ks;
  at(3, 5) = r2 * cs;
  // a3 = P - Fn + a1 - a2
  at(5, 0) = -p_.k11;
  at(5, 1) = -p_.c11;
  at(5, 2) = p_.k22;
  at(5, 3) = p_.c22;
  at(5, 4) = -(1.0 + r1 + r2) * ks;
  at(5, 5) = -(1.0 + r1 + r2) * cs;
}

double Model::jacobian_trace() const {
  if (train_) return train_->trace;
  if (p_.dof == 1) return -p_.c33;
  return -(p_.c11 + p_.c22 + (1.0 + p_.mass_ratio1 + p_.mass_ratio2) * p_.c33);
}

}  // namespace gearcore
