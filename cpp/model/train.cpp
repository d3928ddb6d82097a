// Validation of a train's parameters and the merged schedule of its meshes' stiffness pieces.
#include "gearcore/model/train.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gearcore/common/errors.hpp"

namespace gearcore {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
// More merged pieces than this is a schedule no integration could afford.
constexpr size_t kMaxPieces = 200000;

[[noreturn]] void bad(const std::string& what) { throw InvalidArgument(what); }

void finite_vector(const std::vector<double>& v, size_t size, const std::string& name) {
  if (v.size() != size) {
    std::ostringstream os;
    os << name << " must have " << size << " values, got " << v.size();
    bad(os.str());
  }
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) {
      std::ostringstream os;
      os << name << "[" << i << "] must be finite, got " << v[i];
      bad(os.str());
    }
}

std::string mesh_name(size_t m, const char* field) {
  std::ostringstream os;
  os << "meshes[" << m << "]." << field;
  return os.str();
}

}  // namespace

std::shared_ptr<const TrainData> make_train(const TrainParams& p, std::vector<Stiffness> stiffness) {
  if (p.n < 1 || p.n > kMaxTrainCoordinates) {
    std::ostringstream os;
    os << "n (coordinates) must lie in [1, " << kMaxTrainCoordinates << "], got " << p.n;
    bad(os.str());
  }
  const size_t n = static_cast<size_t>(p.n);
  finite_vector(p.A, n * n, "A");
  finite_vector(p.B, n * n, "B");
  finite_vector(p.f0, n, "f0");
  if (!std::isfinite(p.Omega) || !(p.Omega > 0.0)) {
    std::ostringstream os;
    os << "Omega must be finite and positive, got " << p.Omega;
    bad(os.str());
  }
  for (size_t h = 0; h < p.forcing.size(); ++h) {
    std::ostringstream name;
    name << "forcing[" << h << "]";
    if (p.forcing[h].order < 1) bad(name.str() + ".order must be a positive integer");
    finite_vector(p.forcing[h].cos, n, name.str() + ".cos");
    finite_vector(p.forcing[h].sin, n, name.str() + ".sin");
  }
  const size_t M = p.meshes.size();
  if (M < 1 || M > static_cast<size_t>(kMaxMeshes)) {
    std::ostringstream os;
    os << "meshes must hold 1 to " << kMaxMeshes << " meshes, got " << M;
    bad(os.str());
  }
  if (stiffness.size() != M) {
    std::ostringstream os;
    os << "stiffness must hold one waveform per mesh (" << M << "), got " << stiffness.size();
    bad(os.str());
  }
  auto d = std::make_shared<TrainData>();
  std::vector<char> used(n, 0);
  double trace = 0.0;
  for (size_t i = 0; i < n; ++i) trace -= p.A[i * n + i];
  for (size_t m = 0; m < M; ++m) {
    const TrainMesh& me = p.meshes[m];
    if (me.coordinate < 0 || me.coordinate >= p.n) bad(mesh_name(m, "coordinate") + " must lie in [0, n)");
    if (used[static_cast<size_t>(me.coordinate)]) bad(mesh_name(m, "coordinate") + " is another mesh's already");
    used[static_cast<size_t>(me.coordinate)] = 1;
    if (!std::isfinite(me.damping) || me.damping < 0.0) bad(mesh_name(m, "damping") + " must be finite and non-negative");
    if (me.backlash && !(std::isfinite(me.half_backlash) && me.half_backlash > 0.0))
      bad(mesh_name(m, "half_backlash") + " must be finite and positive");
    if (me.harmonic < 1 || me.harmonic > 100000) bad(mesh_name(m, "harmonic") + " must be an integer in [1, 100000]");
    if (!std::isfinite(me.phase)) bad(mesh_name(m, "phase") + " must be finite");
    finite_vector(me.gain, n, mesh_name(m, "gain"));
    trace -= me.gain[static_cast<size_t>(me.coordinate)] * me.damping;
    if (stiffness[m].min_value() < 0.0) bad(mesh_name(m, "stiffness") + " must not be negative");
    if (me.backlash) {
      d->root_mesh.push_back(static_cast<int>(m));
      d->root_offset.push_back(me.half_backlash);
      d->root_mesh.push_back(static_cast<int>(m));
      d->root_offset.push_back(-me.half_backlash);
    }
  }
  d->trace = trace;

  // Every piece boundary of every mesh, in the common phase: mesh m's local phase is
  // harmonic * theta + phase, so its boundary b in cycle c sits at theta = (2 pi c + b - phase) / h.
  struct Cut {
    double theta;
    bool jump;
  };
  std::vector<Cut> cuts{{0.0, false}};
  for (size_t m = 0; m < M; ++m) {
    const TrainMesh& me = p.meshes[m];
    const Stiffness& s = stiffness[m];
    if (static_cast<size_t>(me.harmonic) * static_cast<size_t>(s.n_pieces()) > kMaxPieces)
      bad(mesh_name(m, "harmonic") + " times the stiffness's pieces is too many pieces per period");
    const double off = std::fmod(me.phase, kTwoPi);
    for (int c = -1; c <= me.harmonic; ++c)
      for (int i = 0; i < s.n_pieces(); ++i) {
        const double th = (kTwoPi * c + s.boundary(i) - off) / me.harmonic;
        if (th < 0.0 || th >= kTwoPi) continue;
        cuts.push_back({th, s.is_jump(i)});
      }
  }
  std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.theta < b.theta; });
  // Boundaries closer than rounding are one: a piece of zero width would be skipped anyway.
  const double tiny = 64.0 * std::numeric_limits<double>::epsilon() * kTwoPi;
  for (const Cut& c : cuts) {
    if (!d->bounds.empty() && c.theta - d->bounds.back() <= tiny) {
      d->is_jump.back() = static_cast<char>(d->is_jump.back() || c.jump);
      continue;
    }
    if (kTwoPi - c.theta <= tiny) {  // the end of the period is its start
      d->is_jump.front() = static_cast<char>(d->is_jump.front() || c.jump);
      continue;
    }
    d->bounds.push_back(c.theta);
    d->is_jump.push_back(static_cast<char>(c.jump));
  }
  if (d->bounds.size() > kMaxPieces) bad("the meshes' stiffness pieces are too many per period");
  const size_t P = d->bounds.size();
  d->mesh_piece.resize(P * M);
  d->mesh_cycle.resize(P * M);
  for (size_t k = 0; k < P; ++k) {
    const double hi = k + 1 < P ? d->bounds[k + 1] : kTwoPi;
    const double mid = 0.5 * (d->bounds[k] + hi);
    for (size_t m = 0; m < M; ++m) {
      const TrainMesh& me = p.meshes[m];
      const double raw = me.harmonic * mid + me.phase;
      const double cyc = std::floor(raw / kTwoPi);
      double local = raw - kTwoPi * cyc;
      local = std::min(std::max(local, 0.0), std::nextafter(kTwoPi, 0.0));
      d->mesh_piece[k * M + m] = stiffness[m].piece_at(local);
      d->mesh_cycle[k * M + m] = static_cast<int>(cyc);
    }
  }
  for (int i = 0; i < p.n; ++i)
    for (int j = 0; j < p.n; ++j) {
      const double a = p.A[static_cast<size_t>(i * p.n + j)], b = p.B[static_cast<size_t>(i * p.n + j)];
      if (a != 0.0) d->terms.push_back({i, 2 * j + 1, -a});
      if (b != 0.0) d->terms.push_back({i, 2 * j, -b});
    }
  for (size_t m = 0; m < M; ++m) {
    d->gain_first.push_back(static_cast<int>(d->gains.size()));
    for (int i = 0; i < p.n; ++i)
      if (p.meshes[m].gain[static_cast<size_t>(i)] != 0.0) d->gains.push_back({i, p.meshes[m].gain[static_cast<size_t>(i)]});
  }
  d->gain_first.push_back(static_cast<int>(d->gains.size()));
  for (const TrainHarmonic& h : p.forcing) {
    bool c = false, sn = false;
    for (int i = 0; i < p.n; ++i) {
      c = c || h.cos[static_cast<size_t>(i)] != 0.0;
      sn = sn || h.sin[static_cast<size_t>(i)] != 0.0;
    }
    d->has_cos.push_back(static_cast<char>(c));
    d->has_sin.push_back(static_cast<char>(sn));
  }
  if (p.forcing.size() >= static_cast<size_t>(TrainData::kMinRotated)) {
    std::vector<int> idx;
    for (size_t h = 0; h < p.forcing.size(); ++h)
      if (d->has_cos[h] || d->has_sin[h]) idx.push_back(static_cast<int>(h));
    std::stable_sort(idx.begin(), idx.end(),
                     [&p](int a, int b) { return p.forcing[static_cast<size_t>(a)].order < p.forcing[static_cast<size_t>(b)].order; });
    // Contiguous, so that a series of thousands of lines (a hunting period) streams through the
    // cache instead of chasing two heap blocks per line.
    for (int h : idx) {
      const TrainHarmonic& f = p.forcing[static_cast<size_t>(h)];
      d->rotated_order.push_back(f.order);
      d->rotated_coef.insert(d->rotated_coef.end(), f.cos.begin(), f.cos.end());
      d->rotated_coef.insert(d->rotated_coef.end(), f.sin.begin(), f.sin.end());
    }
  }
  d->p = p;
  d->stiffness = std::move(stiffness);
  return d;
}

}  // namespace gearcore
