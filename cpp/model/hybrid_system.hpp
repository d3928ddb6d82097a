// The gear model seen by an integrator: one smooth piece at a time. The contact branches and the
// stiffness piece are fixed between restarts, so the right-hand side is a smooth (linear) ODE;
// optional tangent columns (variational equations) ride along for Lyapunov and Floquet analyses.
#pragma once
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "gearcore/model/model.hpp"

namespace gearcore {

class HybridSystem {
 public:
  // Root functions: two per mesh with backlash (q_i - beta, q_i + beta), none without.
  static constexpr int kMaxRoots = 2 * kMaxMeshes;

  void bind(const Model* model, int ntangent) {
    model_ = model;
    ntangent_ = ntangent;
    jbuf_.assign(static_cast<size_t>(model->dim() * model->dim()), 0.0);
  }
  const Model& model() const { return *model_; }
  int n() const { return model_->dim(); }
  int ntangent() const { return ntangent_; }
  int size() const { return n() * (1 + ntangent_); }
  int nroots() const { return model_->n_roots(); }

  // The current smooth piece: contact branches (mode code), schedule piece, and period index k
  // (phase origin).
  int mode = kDriveContact;
  int piece = 0;
  long period = 0;

  double phase(double t) const {
    return model_->params().Omega * t - Model::kTwoPi * static_cast<double>(period);
  }
  // Every mesh's stiffness value at t on the current piece.
  void kbars(double t, double* kb) const {
    if (!model_->is_train()) kb[0] = kbar(t);
    else model_->kbars(t, period, piece, kb);
  }
  // The first mesh's.
  double kbar(double t) const {
    if (!model_->is_train()) return model_->stiffness().value_in_piece(phase(t), piece);
    double kb[kMaxMeshes];
    model_->kbars(t, period, piece, kb);
    return kb[0];
  }

  // State derivative, then for each tangent column dPhi = J Phi (J is state independent).
  void rhs(double t, const double* y, double* dy) const {
    double kb[kMaxMeshes];
    kbars(t, kb);
    model_->rhs(t, y, dy, mode, kb);
    if (ntangent_ == 0) return;
    const int nn = n();
    model_->jacobian(jbuf_.data(), mode, kb);
    Eigen::Map<const Eigen::MatrixXd> J(jbuf_.data(), nn, nn);
    Eigen::Map<const Eigen::MatrixXd> Phi(y + nn, nn, ntangent_);
    Eigen::Map<Eigen::MatrixXd> dPhi(dy + nn, nn, ntangent_);
    dPhi.noalias() = J * Phi;
  }

  // Dense Jacobian of the whole (augmented) system, column-major size x size: block diagonal.
  void jacobian(double t, double* Jfull, int ld) const {
    const int nn = n(), N = size();
    double kb[kMaxMeshes];
    kbars(t, kb);
    model_->jacobian(jbuf_.data(), mode, kb);
    for (int c = 0; c < N; ++c)
      for (int r = 0; r < N; ++r) Jfull[r + ld * c] = 0.0;
    for (int b = 0; b <= ntangent_; ++b)
      for (int c = 0; c < nn; ++c)
        for (int r = 0; r < nn; ++r) Jfull[(b * nn + r) + ld * (b * nn + c)] = jbuf_[static_cast<size_t>(r + nn * c)];
  }

  // Backlash boundaries g_r = y[root_component(r)] - root_offset(r) (w3 - 1 and w3 + 1 for the
  // paper's pair). A backend that locates roots on interpolated components asks for these instead
  // of probing roots().
  double root_offset(int r) const { return model_->root_offset(r); }
  int root_component(int r) const { return model_->root_component(r); }
  void roots(double /*t*/, const double* y, double* g) const {
    const int nr = nroots();
    for (int r = 0; r < nr; ++r) g[r] = y[model_->root_component(r)] - model_->root_offset(r);
  }

 private:
  const Model* model_ = nullptr;
  int ntangent_ = 0;
  mutable std::vector<double> jbuf_;
};

}  // namespace gearcore
