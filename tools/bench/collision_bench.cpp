// Collision pass cost per step for a gas of N spheres in a box of six planes
// (N = 10^3, 10^4, 10^5 at the same density and speeds), beside two baselines
// measured in the same run: the plain drift loop x += h v over the same
// particles (the least any per-step pass costs) and, up to N = 10^4, the
// all-pairs swept test that the grid broad phase replaces.
//
// The pass is what sim/ runs after each step of a fixed-step run: detection
// (planes, grid broad phase, swept spheres), the first event's time, impulses,
// and re-stepping to the end of the step until no event is left. Free flight is
// integrated exactly (the probe moves particles on straight lines), so the
// figures are the collision pass alone. Prints one JSON object per N.
//
// usage: collision_bench [steps]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "physim/collision/geometry.hpp"
#include "physim/sim/collision_events.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using physim::Index;
using physim::Vec3;
using physim::VectorXd;

/// Straight-line motion from the step start: the exact flight without forces.
class DriftProbe final : public physim::sim::StepProbe {
 public:
  explicit DriftProbe(Index n) : n_(n) {}
  void begin(double t0, const VectorXd& y0) { t0_ = t0; y0_ = &y0; }
  physim::Status state_at(double t, VectorXd& y) override {
    y = *y0_;
    y.head(3 * n_) += (t - t0_) * y0_->tail(3 * n_);
    return physim::Status::ok();
  }
  physim::Status derivative(double, const VectorXd& y, VectorXd& dydt) override {
    dydt.setZero(y.size());
    return physim::Status::ok();
  }

 private:
  Index n_;
  double t0_ = 0.0;
  const VectorXd* y0_ = nullptr;
};

struct Gas {
  physim::Model model;
  VectorXd y;
};

/// n^3 spheres (r = 1 cm) on a 0.1 m lattice in a box of side 0.1 n, velocities
/// uniform in [-3, 3]^3 m/s (fixed LCG): the density and speeds of scenes/gas_box.yaml.
Gas make_gas(int per_side) {
  Gas gas;
  const Index n = static_cast<Index>(per_side) * per_side * per_side;
  const double side = 0.1 * per_side;
  physim::Model& m = gas.model;
  m.layout.particle_count = n;
  m.particles.mass.assign(static_cast<size_t>(n), 0.001);
  m.particles.inv_mass.assign(static_cast<size_t>(n), 1000.0);
  m.particles.radius.assign(static_cast<size_t>(n), 0.01);
  m.particles.charge.assign(static_cast<size_t>(n), 0.0);
  for (int axis = 0; axis < 3; ++axis) {
    for (int upper = 0; upper < 2; ++upper) {
      Vec3 point = Vec3::Zero(), normal = Vec3::Zero();
      point[axis] = upper ? side : 0.0;
      normal[axis] = upper ? -1.0 : 1.0;
      m.planes.push_back(physim::collision::make_plane(point, normal, 1.0, 0.0, false, 0, 0, Vec3::Zero()));
    }
  }
  physim::CollisionModel& c = m.collisions.emplace();
  c.spheres = true;
  c.restitution.assign(static_cast<size_t>(n), 1.0);
  c.friction.assign(static_cast<size_t>(n), 0.0);
  gas.y.resize(6 * n);
  std::uint64_t state = 2024;
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  Index p = 0;
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; j < per_side; ++j) {
      for (int k = 0; k < per_side; ++k, ++p) {
        gas.y.segment<3>(3 * p) = Vec3((i + 0.5) * 0.1, (j + 0.5) * 0.1, (k + 0.5) * 0.1);
        gas.y.segment<3>(3 * n + 3 * p) = Vec3(6 * uniform() - 3, 6 * uniform() - 3, 6 * uniform() - 3);
      }
    }
  }
  return gas;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 11;
  const double h = 1.0e-2;  // [s] as in scenes/gas_box.yaml: the fastest move 5 radii per step
  for (int per_side : {10, 22, 47}) {
    Gas gas = make_gas(per_side);
    const Index n = gas.model.particle_count();
    physim::sim::CollisionEvents events(gas.model);
    DriftProbe probe(n);
    VectorXd y0 = gas.y, y1;
    std::vector<double> pass, drift, detect;
    std::size_t candidates = 0;
    long long impulses = 0;
    double t = 0.0;
    const int run_steps = n > 5000 ? std::max(3, steps / 4) : steps;
    for (int s = 0; s < run_steps; ++s) {
      // Baseline: the drift loop alone.
      auto start = Clock::now();
      y1 = y0;
      y1.head(3 * n) += h * y0.tail(3 * n);
      drift.push_back(std::chrono::duration<double>(Clock::now() - start).count());

      // Detection alone: one pass over planes, the grid and the swept tests.
      start = Clock::now();
      candidates += events.detect(y0, y1);
      detect.push_back(std::chrono::duration<double>(Clock::now() - start).count());

      // The collision pass: resolve, re-step to the end, until no event is left
      // (events are resolved one at a time, in time order: not for N = 10^5).
      if (n > 20000) {
        y0 = y1;
        t += h;
        continue;
      }
      start = Clock::now();
      double ta = t;
      VectorXd ya = y0;
      for (;;) {
        probe.begin(ta, ya);
        double tb = t + h;
        bool changed = false;
        physim::sim::ContactTotals totals;
        events.resolve(ta, ya, tb, y1, t + h - ta, probe, changed, totals);
        impulses += totals.count;
        events.maintain(y1);
        if (!(tb < t + h)) break;
        ta = tb;
        ya = y1;
        probe.begin(ta, ya);
        probe.state_at(t + h, y1);
      }
      pass.push_back(std::chrono::duration<double>(Clock::now() - start).count());
      y0 = y1;
      t += h;
    }

    // The all-pairs swept test the broad phase replaces (one step, N <= 10^4).
    double brute = -1.0;
    if (n <= 12000) {
      const auto start = Clock::now();
      int hits = 0;
      for (Index i = 0; i < n; ++i) {
        for (Index j = i + 1; j < n; ++j) {
          const Vec3 d0 = gas.y.segment<3>(3 * i) - gas.y.segment<3>(3 * j);
          const Vec3 d1 = d0 + h * (gas.y.segment<3>(3 * n + 3 * i) - gas.y.segment<3>(3 * n + 3 * j));
          hits += physim::collision::sweep_spheres(d0, d1, 0.02) >= 0.0;
        }
      }
      brute = std::chrono::duration<double>(Clock::now() - start).count();
      if (hits < 0) std::printf("unreachable\n");
    }

    const double detect_s = median(detect), drift_s = median(drift);
    const double pass_s = pass.empty() ? -1.0 : median(pass);
    std::printf("{\"particles\": %lld, \"steps\": %d, \"candidates_per_step\": %.1f, "
                "\"detect_seconds_per_step\": %.4g, \"detect_ns_per_particle_step\": %.4g, "
                "\"detect_particle_steps_per_second\": %.4g, \"drift_seconds_per_step\": %.4g, "
                "\"detect_over_drift\": %.4g, \"all_pairs_swept_seconds\": %.4g, \"all_pairs_over_detect\": %.4g, "
                "\"impulses_per_step\": %.1f, \"pass_seconds_per_step\": %.4g, \"pass_particle_steps_per_second\": %.4g}\n",
                static_cast<long long>(n), run_steps, static_cast<double>(candidates) / run_steps, detect_s,
                1e9 * detect_s / static_cast<double>(n), static_cast<double>(n) / detect_s, drift_s, detect_s / drift_s,
                brute, brute > 0 ? brute / detect_s : -1.0, pass.empty() ? -1.0 : static_cast<double>(impulses) / static_cast<double>(pass.size()),
                pass_s, pass.empty() ? -1.0 : static_cast<double>(n) / pass_s);
    std::fflush(stdout);
  }
  return 0;
}
