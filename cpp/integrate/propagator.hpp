// The piecewise-affine propagator of the gear model (the paper pair or a train of meshes): within
// one combination of contact branches the flow is
// x' = A_b(phase) x + g_b(phase), periodic in the excitation phase, so the transition matrix and affine
// term of every branch and every sub-interval of the mesh period are computed once (by the dop853
// backend at the caller's tolerance) and the flow is then a product of small matrices. The whole
// propagator is also kept as a Chebyshev series in phase on each sub-interval, so that each mesh deflection is a
// polynomial with coefficients linear in the sub-interval's start state: a coefficient bound
// certifies that no backlash boundary is crossed, and crossings, grazes and samples are found
// and evaluated on the polynomial. Flow (method "propagator") steps with it.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "gearcore/common/errors.hpp"
#include "gearcore/integrate/integrator.hpp"
#include "gearcore/model/model.hpp"

namespace gearcore {

// The propagator does not apply to this model (its stiffness waveform needs more sub-intervals than
// the table allows): an InvalidArgument that IntegratorOptions::propagator_fallback may turn into
// a dop853 integration. Bad options are plain InvalidArguments, never fallen back from.
struct PropagatorRefused : InvalidArgument {
  using InvalidArgument::InvalidArgument;
};

struct PropagatorTable {
  std::unique_ptr<Model> model;  // a copy: the table serves models with the same parameters only
  int n = 0;    // state dimension
  int M = 0;    // sub-intervals of the excitation period
  int D = 0;    // Chebyshev degree
  std::vector<double> cut;         // M + 1 phases, 0 .. 2 pi; every stiffness boundary is one
  std::vector<char> cut_is_jump;   // the stiffness jumps at cut k
  std::vector<int> piece;          // schedule piece (the model's merged one) of sub-interval k
  // Branch combinations: the mode code (balanced base 3 over the meshes) plus `offset` indexes
  // slot[], the combination's block in the arrays below, -1 while it is not tabulated. The pair's
  // three branches sit in blocks 0, 1, 2 (mode + 1); a train's combinations get a block the first
  // time the flow meets them (Flow::prop_need), since a train of M meshes has 3^M of them.
  int offset = 1;
  std::vector<int> slot;
  int blocks = 0;
  // Meshes with backlash (their deflection's row is watched for crossings), in mesh order; the
  // pair's w3 row is always kept.
  std::vector<int> watch;
  int nw = 1;
  // Per block b and sub-interval k, n x (n + 1) column-major [Phi | gamma]:
  // x(end of k) = Phi x(start of k) + gamma.
  std::vector<double> E;
  // Chebyshev coefficients of [Phi(t) | gamma(t)] on sub-interval k, t in [-1, 1]: D + 1 matrices
  // n x (n + 1) per (b, k).
  std::vector<double> C;
  // Chebyshev coefficients of the inverse map [Phi(t)^-1 | -Phi(t)^-1 gamma(t)] (same layout as C):
  // the virtual start of a sub-interval from a state inside it (after a crossing) without a solve.
  std::vector<double> CI;
  // The watched rows of C, contiguous: per (b, k) and watched mesh, (n + 1) x (D + 1), the D + 1
  // coefficients of each column of [Phi | gamma] together (what the certificate reads).
  std::vector<double> W;
  // The cheap certificate's rows per (b, k) and watched mesh, 3 (n + 1) values: the row at t = -1
  // and t = +1 acting on [z; 1], then S_i = sum_j |R_ji| for the remainder R of the series after
  // its chord, so that |w(t) - chord(t)| <= sum_i S_i |z_i| + S_n for the start state z.
  std::vector<double> S;
  double fit_error = 0.0;      // largest measured deviation of the series from the integration
  double inverse_fit_error = 0.0;  // the same for the inverse map's series CI
  double build_seconds = 0.0;  // wall time of the precomputation (lazy blocks included)
  long rhs_evals = 0;          // right-hand-side evaluations of the precomputation
  IntegratorOptions options;   // the precomputation's options (for the lazy blocks)

  // Block of mode code `mode` (-1 when not tabulated yet).
  int block(int mode) const { return slot[static_cast<size_t>(mode + offset)]; }
  size_t eidx(int b, int k) const { return (static_cast<size_t>(b) * M + k) * n * (n + 1); }
  size_t cidx(int b, int k) const { return (static_cast<size_t>(b) * M + k) * (D + 1) * n * (n + 1); }
  size_t widx(int b, int k) const { return (static_cast<size_t>(b) * M + k) * nw * (D + 1) * (n + 1); }
  size_t sidx(int b, int k) const { return (static_cast<size_t>(b) * M + k) * nw * 3 * (n + 1); }
  // Bytes held by the matrices (E, C, CI, W, S) and the cuts.
  size_t bytes() const;
  // Bytes touched by a sub-interval taken whole (E and W): the hot working set.
  size_t hot_bytes() const;  // E and S
};

// Tabulates the branch combination `mode` of a train's table (a no-op when it is there). The
// table belongs to the one Flow that built it (Flow::set_model builds one per flow, a sweep one
// flow per thread), so the lazy blocks need no lock.
void extend_propagator(PropagatorTable& table, int mode);

// Builds the table for `model` (the paper pair or a train: sub-intervals cut at every change of
// any mesh's stiffness piece) with the precomputation tolerance options.rtol / options.atol and
// options.propagator_intervals / propagator_degree (0 intervals: chosen from the fastest mode of
// the model so that it turns by about one radian per sub-interval). Doubles the number of
// sub-intervals until the series reproduces the integration to max(100 rtol, 1e-12); throws
// InvalidArgument naming `method` when that needs more than 4096 sub-intervals (a stiffness
// waveform too rough for polynomials) and for bad options.
std::shared_ptr<PropagatorTable> build_propagator(const Model& model, const IntegratorOptions& options);

// True when two models have the same parameters and stiffness waveform (the table of one serves
// the other).
bool same_model(const Model& a, const Model& b);

}  // namespace gearcore
