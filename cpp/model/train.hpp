// The general train form of the model: any number of coordinates and gear meshes, each mesh's
// deflection (transmission error included) one coordinate with its own stiffness waveform, backlash
// and damping, all excited with one common period. Parameters, validation and the merged schedule of
// the meshes' stiffness pieces over that period; Model (model.hpp) evaluates it.
#pragma once
#include <memory>
#include <utility>
#include <vector>

#include "gearcore/model/stiffness.hpp"

namespace gearcore {

// The most meshes a train may have: contact branches are coded in base 3 in an int, and every
// mesh with backlash adds two root functions.
constexpr int kMaxMeshes = 12;
// Trains up to this many coordinates evaluate without allocating.
constexpr int kMaxTrainCoordinates = 64;

// One mesh of a train: F = damping q_i' + kbar(harmonic Omega tau + phase) f(q_i), with f the dead
// zone of half width half_backlash (f(w) = w without backlash); q'' gets -gain F.
struct TrainMesh {
  int coordinate = 0;
  double damping = 0.0;
  double half_backlash = 1.0;
  bool backlash = true;
  int harmonic = 1;
  double phase = 0.0;
  std::vector<double> gain;
};

// A forcing term cos * cos(order Omega tau) + sin * sin(order Omega tau).
struct TrainHarmonic {
  int order = 1;
  std::vector<double> cos, sin;
};

// q'' = -A q' - B q - sum_m gain_m F_m + f0 + sum_h (...), state y = (q0, q0', q1, q1', ...).
struct TrainParams {
  int n = 1;
  std::vector<double> A, B;  // n x n, row-major
  std::vector<double> f0;
  std::vector<TrainHarmonic> forcing;
  std::vector<TrainMesh> meshes;
  double Omega = 1.0;
};

// The validated train with its stiffness waveforms and the schedule of their smooth pieces merged
// over the common period: piece p spans common phases [bounds[p], bounds[p+1]) and holds mesh m in
// its piece mesh_piece[p*M + m], whose local phase there is harmonic (Omega tau - 2 pi k) + phase -
// 2 pi mesh_cycle[p*M + m] in period k.
struct TrainData {
  TrainParams p;
  std::vector<Stiffness> stiffness;
  std::vector<double> bounds;
  std::vector<char> is_jump;
  std::vector<int> mesh_piece, mesh_cycle;
  // The nonzero couplings, so that sparse trains (every real one) cost what their terms cost:
  // q''_row += coef * y[index] for -A (index 2j+1) and -B (index 2j); gain_terms[m]: (row, gain).
  struct Term {
    int row, index;
    double coef;
  };
  std::vector<Term> terms;
  struct Gain {
    int row;
    double value;
  };
  std::vector<Gain> gains;        // every mesh's nonzero gains, mesh after mesh
  std::vector<int> gain_first;    // mesh m's are gains[gain_first[m] .. gain_first[m+1])
  std::vector<char> has_cos, has_sin;  // per forcing harmonic
  // A long series (a loaded TE over a pinion revolution: 8 lines a mesh cycle) takes its cosines and
  // sines by rotation from order to order, restarted from std::cos/std::sin every kRotations
  // rotations; its nonzero harmonics in increasing order. Empty below kMinRotated harmonics, whose
  // terms keep the direct evaluation (and their bits).
  static constexpr int kMinRotated = 8, kRotations = 16;
  std::vector<int> rotated_order;      // orders increasing
  std::vector<double> rotated_coef;    // per harmonic, contiguous: its n cos then n sin coefficients
  std::vector<int> root_mesh;     // per root function: its mesh (two per mesh with backlash)
  std::vector<double> root_offset;
  double trace = 0.0;
};

// Throws InvalidArgument naming the parameter (n, A, B, f0, forcing[h].order, meshes[m].gain, ...).
std::shared_ptr<const TrainData> make_train(const TrainParams& p, std::vector<Stiffness> stiffness);

}  // namespace gearcore
