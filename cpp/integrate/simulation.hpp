// simulate(): a transient, then recorded periods sampled uniformly in time, with the Poincare
// section at mesh phase 0 of every recorded period.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "gearcore/integrate/flow.hpp"

namespace gearcore {

struct SimulationOptions {
  long transient = 200;          // mesh periods integrated and discarded
  long periods = 100;            // mesh periods recorded
  long samples_per_period = 32;  // uniform samples per recorded period
  std::vector<double> y0;        // empty: the default start (static deflection)
  IntegratorOptions integrator;  // with the bound on |state| beyond which the run diverged
};

enum class Status : int { success = 0, diverged = 1 };

struct SimulationResult {
  std::vector<double> t;         // nsamples
  std::vector<double> y;         // nsamples x dim, row-major
  // nsamples x meshes row-major: nondimensional mesh force c33 w3' + kbar f(w3) (a train: each
  // mesh's c q_i' + kbar f(q_i)), and its branch, +1 drive flank, 0 separated, -1 back flank.
  std::vector<double> force;
  std::vector<std::int8_t> contact;
  int meshes = 1;
  std::vector<double> poincare;  // periods x dim, state at phase 0 of each recorded period
  std::vector<double> y_final;   // dim, state at the end
  int dim = 0;
  long nsamples = 0;
  long npoincare = 0;
  Status status = Status::success;
  std::string message;
  long impacts = 0;  // branch changes over the whole run
  long stops = 0;    // restarts at stiffness jumps
  IntegratorStats stats;
  std::string backend;
};

// The default initial state: at rest with the mean static mesh deflection, w3 = 1 + Pm/mean(kbar)
// with backlash (Pm/mean(kbar) without), every other component zero; a train: at rest in its
// static equilibrium with every mesh in drive contact at its mean stiffness.
std::vector<double> default_initial_state(const Model& model);

// Validates the options (InvalidArgument naming the option) before any integration.
void validate(const Model& model, const SimulationOptions& options);

// Runs on a caller-provided flow (reused between calls: one per thread).
SimulationResult simulate(const Model& model, const SimulationOptions& options, Flow& flow,
                          Interrupt* interrupt = nullptr);
SimulationResult simulate(const Model& model, const SimulationOptions& options,
                          Interrupt* interrupt = nullptr);

}  // namespace gearcore
