// Cost of the rigid-body part of f(t, y): eval_derivative on B free boxes
// (gravity, angular damping; each body: a quaternion to rotation matrix,
// omega = R I^-1 R^T L, q' = 1/2 omega (x) q) and on a chain of B boxes joined by
// off-centre body springs, against baselines measured in the same run:
//   particles        B particles under gravity (the same count, 6 vs 13 numbers each)
//   particle_chain   a chain of B particles joined by B - 1 springs
// Prints one JSON object per size: medians over `repeats` timed calls [ns per call]
// and the ratio body / particle.
//
// usage: rigid_bench [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "physim/dynamics/eval_derivative.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"

namespace {

using Clock = std::chrono::steady_clock;

template <class Fn>
double median_seconds(int repeats, Fn&& fn) {
  std::vector<double> times;
  fn();  // warm-up
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    fn();
    times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

// Built with a stream: GCC 12 warns falsely (-Wrestrict) on chains of string operator+.
std::string scene_text(int n, bool bodies, bool chain) {
  std::ostringstream s;
  s << "duration: 1\ngravity: [0, 0, -9.81]\n" << (bodies ? "rigid_bodies:\n" : "particles:\n");
  for (int i = 0; i < n; ++i) {
    if (bodies) {
      s << "  - {name: b" << i << ", shape: box, size: [0.3, 0.2, 0.1], mass: 1, position: [" << 0.5 * i
        << ", 0, 1], angular_velocity: [1, 2, 3], angular_damping: 0.01}\n";
    } else {
      s << "  - {name: b" << i << ", position: [" << 0.5 * i << ", 0, 1], velocity: [0, 0, 1]}\n";
    }
  }
  if (chain && n > 1) {
    s << "springs:\n";
    for (int i = 0; i + 1 < n; ++i) {
      if (bodies) {
        s << "  - {between: [{body: b" << i << ", anchor: [0.15, 0, 0.05]}, {body: b" << i + 1
          << ", anchor: [-0.15, 0, 0.05]}], stiffness: 100, damping: 0.1}\n";
      } else {
        s << "  - {between: [b" << i << ", b" << i + 1 << "], stiffness: 100, damping: 0.1}\n";
      }
    }
  }
  return s.str();
}

double eval_ns(int n, bool bodies, bool chain, int repeats) {
  const physim::scene::SceneDesc desc = physim::scene::load_scene_text(scene_text(n, bodies, chain), "bench.yaml");
  const physim::Model model = physim::scene::build_model(desc);
  const physim::State state = physim::scene::initial_state(desc, model);
  physim::dynamics::Workspace ws(model, 1);
  physim::VectorXd dydt(state.y.size());
  const int calls = std::max(1, 200000 / n);
  const double seconds = median_seconds(repeats, [&] {
    for (int c = 0; c < calls; ++c) {
      (void)physim::dynamics::eval_derivative(model, 0.0, state.y, dydt, ws);
    }
  });
  return 1e9 * seconds / calls;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 9;
  for (const int n : {10, 100, 1000}) {
    const double bodies = eval_ns(n, true, false, repeats);
    const double particles = eval_ns(n, false, false, repeats);
    const double body_chain = eval_ns(n, true, true, repeats);
    const double particle_chain = eval_ns(n, false, true, repeats);
    std::printf(
        "{\"bench\": \"rigid_eval\", \"bodies\": %d, \"repeats\": %d, \"free_bodies_ns\": %.1f, \"particles_ns\": %.1f, "
        "\"ratio_free\": %.2f, \"ns_per_body\": %.1f, \"body_chain_ns\": %.1f, \"particle_chain_ns\": %.1f, "
        "\"ratio_chain\": %.2f}\n",
        n, repeats, bodies, particles, bodies / particles, bodies / n, body_chain, particle_chain,
        body_chain / particle_chain);
  }
  return 0;
}
