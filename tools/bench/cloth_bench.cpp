// Cloth throughput: an n x n sheet (structural + shear springs, k = 1000 N/m,
// 10 g per particle, top edge pinned, gravity), dt = 1/960 s, in particle-steps
// per second, for physim's symplectic_euler and xpbd (1 and 2 threads) beside a
// plain hand-written C++ symplectic-Euler spring loop (structure-of-arrays, one
// thread) in this same binary with the same flags. Each figure is the median of
// `repeats` timed runs of Simulator::run (no file output) or of the loop, in
// wall time and in process CPU time: on a shared machine a run waits for a core
// for part of its wall time, which the CPU time leaves out (for one thread it
// is the throughput a free core gives; for two it also counts the spinning of
// the pool, so there only the wall time is a throughput). First, per size, the
// kernels alone in thread CPU time (kernel_rows): the plain loop's forces, the
// run-organised spring pass (physim_runs: what the simulator uses for a
// generated cloth), the serial spring pass (physim) and the XPBD sweep.
//
// usage: cloth_bench [repeats]     prints one JSON object per configuration
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <ctime>

#include "physim/forces/spring_force.hpp"
#include "physim/forces/spring_runs.hpp"
#include "physim/pbd/distance_projector.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/sim/simulator.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDt = 1.0 / 960.0;

std::string cloth_scene(int n, double duration) {
  const double mass = 0.01 * n * n;  // 10 g per particle: omega_max dt ~ 0.66, stable for symplectic Euler
  return "duration: " + std::to_string(duration) +
         "\noutput: {rate: 60}\ngravity: [0, 0, -9.81]\ncloth:\n  - {name: c, corner: [0, 0, 0], size: [1, 1], "
         "resolution: [" + std::to_string(n) + ", " + std::to_string(n) + "], axes: [[1, 0, 0], [0, 0, 1]], mass: " +
         std::to_string(mass) + ", stiffness: {stretch: 1000, shear: 1000}, damping: 0.01, pin: [top_edge]}\n";
}

/// CPU time of this thread [s]: under the load of a shared machine wall time
/// also counts the time the thread waits for a core; the kernel rows use this.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time of the whole process [s] (all threads, spinning included).
double process_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Medians of wall time and of process CPU time over `repeats` runs.
struct Timing {
  double wall, cpu;
};
template <class Fn>
Timing median_timing(int repeats, Fn&& fn) {
  std::vector<double> walls, cpus;
  fn();  // warm-up
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    const double cpu_start = process_seconds();
    fn();
    cpus.push_back(process_seconds() - cpu_start);
    walls.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(walls.begin(), walls.end());
  std::sort(cpus.begin(), cpus.end());
  return {walls[walls.size() / 2], cpus[cpus.size() / 2]};
}

template <class Fn>
double median_cpu_seconds(int repeats, Fn&& fn) {
  std::vector<double> times;
  fn();  // warm-up
  for (int r = 0; r < repeats; ++r) {
    const double start = thread_seconds();
    fn();
    times.push_back(thread_seconds() - start);
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

/// The two kernels alone, one thread, beside a hand-written fused spring loop:
/// ns of thread CPU time per spring force and per constraint projection.
void kernel_rows(int n, int repeats, const physim::Model& model, const physim::State& initial) {
  const physim::Index particles = model.particle_count();
  const physim::ConstParticleView view(model.layout, initial.y);
  const physim::Matrix3Xd x0 = view.x;
  physim::Matrix3Xd v(3, particles), f(3, particles);
  for (physim::Index i = 0; i < particles; ++i) v.col(i) = physim::Vec3(0.01 * (i % 7), -0.02 * (i % 5), 0.003 * (i % 3));
  constexpr int kPasses = 20;
  {
    // Baseline in the same run: the hand-written fused scalar loop, forces only.
    const auto& sp = model.springs;
    const double plain_s = median_cpu_seconds(repeats, [&] {
      for (int r = 0; r < kPasses; ++r) {
        f.setZero();
        for (std::size_t k = 0; k < sp.i.size(); ++k) {
          const int i = sp.i[k], j = sp.j[k];
          const double dx = x0(0, i) - x0(0, j), dy = x0(1, i) - x0(1, j), dz = x0(2, i) - x0(2, j);
          const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
          const double inv = 1.0 / len;
          const double ux = dx * inv, uy = dy * inv, uz = dz * inv;
          const double rate = (v(0, i) - v(0, j)) * ux + (v(1, i) - v(1, j)) * uy + (v(2, i) - v(2, j)) * uz;
          const double m = sp.stiffness[k] * (len - sp.rest_length[k]) + sp.damping[k] * rate;
          f(0, i) -= m * ux; f(1, i) -= m * uy; f(2, i) -= m * uz;
          f(0, j) += m * ux; f(1, j) += m * uy; f(2, j) += m * uz;
        }
      }
    });
    std::printf("{\"cloth\": %d, \"kernel\": \"spring_force\", \"path\": \"plain_loop\", \"ns_per_spring\": %.4g}\n", n,
                1e9 * plain_s / (static_cast<double>(sp.i.size()) * kPasses));
  }
  const double spring_s = median_cpu_seconds(repeats, [&] {
    for (int r = 0; r < kPasses; ++r) {
      f.setZero();
      physim::forces::accumulate_springs(model.springs, x0, v, f);
    }
  });
  physim::forces::SpringRunKernel runs(model.springs, particles);
  const double runs_s = median_cpu_seconds(repeats, [&] {
    for (int r = 0; r < kPasses; ++r) {
      f.setZero();
      if (!runs.accumulate(x0.data(), v.data(), f.data(), nullptr)) std::abort();
    }
  });
  std::printf("{\"cloth\": %d, \"kernel\": \"spring_force\", \"path\": \"physim_runs\", \"runs\": %zu, "
              "\"ns_per_spring\": %.4g}\n",
              n, runs.run_count(), 1e9 * runs_s / (static_cast<double>(model.springs.size()) * kPasses));
  physim::pbd::DistanceProjector projector(model, physim::pbd::Method::kXpbd, kPasses, nullptr);
  std::vector<double> p(x0.data(), x0.data() + x0.size());
  const std::vector<double> start = p;
  const double project_s = median_cpu_seconds(repeats, [&] {
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = start[k] + 1e-3 * static_cast<double>(k % 11);
    projector.project(kDt, start.data(), p.data());
  });
  const double springs = static_cast<double>(model.springs.size()) * kPasses;
  const double projections = static_cast<double>(projector.constraint_count()) * kPasses;
  std::printf("{\"cloth\": %d, \"kernel\": \"spring_force\", \"path\": \"physim\", \"ns_per_spring\": %.4g}\n", n,
              1e9 * spring_s / springs);
  std::printf("{\"cloth\": %d, \"kernel\": \"xpbd_sweep\", \"path\": \"physim\", \"ns_per_constraint\": %.4g}\n", n,
              1e9 * project_s / projections);
  std::fflush(stdout);
}

/// The baseline: symplectic Euler over SoA arrays, what one would write by hand.
struct PlainCloth {
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz, inv_mass;
  std::vector<int> a, b;
  std::vector<double> rest, ks, kd;
  double gz = -9.81;

  explicit PlainCloth(const physim::Model& model, const physim::State& state) {
    const auto n = static_cast<std::size_t>(model.particle_count());
    const physim::ConstParticleView p(model.layout, state.y);
    for (std::size_t i = 0; i < n; ++i) {
      x.push_back(p.x(0, static_cast<physim::Index>(i)));
      y.push_back(p.x(1, static_cast<physim::Index>(i)));
      z.push_back(p.x(2, static_cast<physim::Index>(i)));
    }
    vx.assign(n, 0.0); vy.assign(n, 0.0); vz.assign(n, 0.0);
    fx.assign(n, 0.0); fy.assign(n, 0.0); fz.assign(n, 0.0);
    inv_mass = model.particles.inv_mass;
    a = model.springs.i; b = model.springs.j;
    rest = model.springs.rest_length; ks = model.springs.stiffness; kd = model.springs.damping;
  }

  void step(double h, const std::vector<double>& mass) {
    const std::size_t n = x.size();
    for (std::size_t i = 0; i < n; ++i) { fx[i] = 0.0; fy[i] = 0.0; fz[i] = mass[i] * gz; }
    for (std::size_t k = 0; k < a.size(); ++k) {
      const int i = a[k], j = b[k];
      const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
      const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double inv = 1.0 / len;
      const double ux = dx * inv, uy = dy * inv, uz = dz * inv;
      const double rate = (vx[i] - vx[j]) * ux + (vy[i] - vy[j]) * uy + (vz[i] - vz[j]) * uz;
      const double m = ks[k] * (len - rest[k]) + kd[k] * rate;
      fx[i] -= m * ux; fy[i] -= m * uy; fz[i] -= m * uz;
      fx[j] += m * ux; fy[j] += m * uy; fz[j] += m * uz;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double w = inv_mass[i] * h;
      vx[i] += w * fx[i]; vy[i] += w * fy[i]; vz[i] += w * fz[i];
      x[i] += h * vx[i]; y[i] += h * vy[i]; z[i] += h * vz[i];
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  for (const int n : {32, 64, 128}) {
    // About 1.5e7 particle-steps per timed run: 15 s simulated for 32^2, 0.9 s for 128^2.
    const double steps_wanted = 1.5e7 / (n * n);
    const double duration = std::max(1.0 / 60.0, std::round(steps_wanted / 16.0) / 60.0);
    const physim::scene::SceneDesc scene = physim::scene::load_scene_text(cloth_scene(n, duration), "bench.yaml");
    const physim::Model model = physim::scene::build_model(scene);
    const physim::State initial = physim::scene::initial_state(scene, model);
    const double steps = std::round(duration / kDt);
    const double particle_steps = steps * static_cast<double>(n) * n;

    kernel_rows(n, repeats, model, initial);
    if (std::getenv("CLOTH_BENCH_KERNELS_ONLY") != nullptr) continue;

    // The hand-written loop.
    const Timing plain_t = median_timing(repeats, [&] {
      PlainCloth cloth(model, initial);
      for (long s = 0; s < static_cast<long>(steps); ++s) cloth.step(kDt, model.particles.mass);
      if (!std::isfinite(cloth.z[0])) std::abort();
    });
    const double plain = plain_t.wall;
    const double plain_rate = particle_steps / plain;
    std::printf("{\"cloth\": %d, \"springs\": %ld, \"steps\": %.0f, \"method\": \"plain_loop\", \"threads\": 1, "
                "\"seconds\": %.4g, \"particle_steps_per_s\": %.4g, \"ratio_to_plain\": 1.0, "
                "\"cpu_seconds\": %.4g, \"particle_steps_per_cpu_s\": %.4g, \"cpu_ratio_to_plain\": 1.0}\n",
                n, static_cast<long>(model.springs.size()), steps, plain, plain_rate, plain_t.cpu,
                particle_steps / plain_t.cpu);
    std::fflush(stdout);

    struct Config { const char* integrator; int threads, substeps, iterations; };
    const Config configs[] = {{"symplectic_euler", 1, 1, 1}, {"symplectic_euler", 2, 1, 1},
                              {"xpbd", 1, 1, 1}, {"xpbd", 2, 1, 1}, {"xpbd", 1, 1, 4}, {"xpbd", 2, 1, 4}};
    for (const Config& c : configs) {
      physim::sim::SimulationSettings settings;
      settings.integrator = c.integrator;
      settings.dt = kDt;
      settings.rate = scene.output.rate;
      settings.duration = duration;
      settings.threads = c.threads;
      settings.substeps = c.substeps;
      settings.iterations = c.iterations;
      bool ok = true;
      const Timing timing = median_timing(repeats, [&] {
        physim::sim::Simulator simulator(model, initial, settings);
        ok = ok && simulator.run(nullptr).exit_code == physim::ExitCode::kSuccess;
      });
      const double seconds = timing.wall;
      std::printf("{\"cloth\": %d, \"springs\": %ld, \"steps\": %.0f, \"method\": \"%s\", \"threads\": %d, "
                  "\"substeps\": %d, \"iterations\": %d, \"ok\": %s, \"seconds\": %.4g, "
                  "\"particle_steps_per_s\": %.4g, \"ratio_to_plain\": %.3g, \"cpu_seconds\": %.4g, "
                  "\"particle_steps_per_cpu_s\": %.4g, \"cpu_ratio_to_plain\": %.3g}\n",
                  n, static_cast<long>(model.springs.size()), steps, c.integrator, c.threads, c.substeps,
                  c.iterations, ok ? "true" : "false", seconds, particle_steps / seconds, plain / seconds, timing.cpu,
                  particle_steps / timing.cpu, plain_t.cpu / timing.cpu);
      std::fflush(stdout);
    }
  }
  return 0;
}
