// Stability at the extremes: stiffness 1 to 1e9 N/m with masses of
// 1e-6 and 1e6 kg in one scene, steps from 1e-9 to 1 s, runs of up to 10^6
// steps, for every registered integrator. Each run must either give an answer
// within the error its method promises, or fail cleanly: exit code 5, nothing
// non-finite written, and a reason naming the stiffest spring and the stable
// step estimate 2/omega.
#include <catch2/catch.hpp>
#include <cmath>

#include "physim/integrators/registry.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/sim/simulator.hpp"
#include "support/sanitizers.hpp"

using namespace physim;

namespace {

constexpr double kLight = 1.0e-6;    ///< [kg]
constexpr double kHeavy = 1.0e6;     ///< [kg]
constexpr double kRest = 1.0;        ///< [m] rest length
constexpr double kAmplitude = 1.0e-3;  ///< [m] initial stretch A
/// Runs of up to 10^6 steps, adaptive ones cut to 200 periods so the stiffest
/// cases stay quick; both 100 times shorter under the sanitizers
/// (support/sanitizers.hpp): there every step runs the
/// same instrumented code, and the full runs took 27 min (61 s in Release),
/// which CI cannot afford. Every bound below holds for any duration, so the
/// cut runs are checked as strictly; only the long round-off accumulation is not
/// reached there.
double run_scale() { return test::under_sanitizers() ? 1.0e-2 : 1.0; }
double max_steps() { return 1.0e6 * run_scale(); }
double max_periods() { return 200.0 * run_scale(); }
constexpr double kTolerance = 1.0e-8;  ///< rtol = atol of the adaptive runs

class Recorder : public sim::Recorder {
 public:
  std::vector<double> times, separation, energy;
  bool finite = true;
  void sample(const Model&, std::int64_t, double t, const VectorXd& y, const output::Observables& o) override {
    finite = finite && y.allFinite();
    times.push_back(t);
    separation.push_back(y[0] - y[3]);  // light minus heavy, along x
    energy.push_back(o.total_energy);
  }
  void solver_row(const output::SolverRow&) override {}
};

/// Global error a p-th order method promises on an oscillator, as a fraction of
/// the amplitude: amplitude and phase errors of (omega h)^p per unit of omega t
/// (leading constants 1/2 for euler, 1/6 midpoint, 1/120 rk4, 1/24 for the
/// symplectic methods' phase; their O(h) shape error adds (omega h)/2 for
/// symplectic_euler): (omega h)^p (1 + omega T) covers each with a factor >= 2.
double promised_relative_error(int order, double omega_h, double omega_t) {
  return std::pow(omega_h, order) * (1.0 + omega_t);
}

}  // namespace

TEST_CASE("every integrator is accurate or fails cleanly at the extremes", "[sim][extremes]") {
  const double stiffness = GENERATE(1.0, 1.0e3, 1.0e6, 1.0e9);
  const double dt = GENERATE(1.0e-9, 1.0e-6, 1.0e-3, 1.0);
  const double omega = std::sqrt(stiffness * (1.0 / kLight + 1.0 / kHeavy));
  const double period = 2.0 * M_PI / omega;

  for (const integrators::IntegratorInfo& info : integrators::registry()) {
    if (info.position_based) continue;  // springs are constraints there: tests/pbd/
    const bool adaptive = info.embedded;
    const double duration = std::min({1.0, max_steps() * dt, adaptive ? max_periods() * period : 1.0});
    scene::SceneDesc s;
    s.duration = duration;
    s.output.rate = 4.0 / duration;  // five samples
    scene::ParticleDesc light, heavy;
    light.name = "light";
    light.mass = kLight;
    light.position = Vec3(kRest + kAmplitude, 0, 0);
    heavy.name = "heavy";
    heavy.mass = kHeavy;
    s.particles = {light, heavy};
    s.springs.push_back({0, 1, stiffness, 0.0, kRest});

    sim::SimulationSettings settings;
    settings.integrator = std::string(info.name);
    settings.control = adaptive ? sim::StepControl::kEmbedded : sim::StepControl::kFixed;
    settings.dt = dt;
    settings.dt_given = true;
    settings.rtol = settings.atol = kTolerance;
    settings.rate = s.output.rate;
    settings.duration = duration;
    const Model model = scene::build_model(s);
    sim::Simulator simulator(model, scene::initial_state(s, model), settings);
    Recorder r;
    const sim::RunResult result = simulator.run(&r);

    INFO(info.name << ": stiffness " << stiffness << " N/m, dt " << dt << " s, omega*dt " << omega * dt
                   << ", duration " << duration << " s; " << result.reason);
    CHECK(r.finite);  // nothing non-finite is ever written
    if (result.status != output::RunStatus::kComplete) {
      CHECK(result.exit_code == ExitCode::kNumerical);
      CHECK_THAT(result.reason, Catch::Contains("stiffest spring, springs[0] between 'light' and 'heavy'") &&
                                    Catch::Contains("2/omega"));
      continue;
    }
    // Completed: the answer is what the method promises. The heavy end moves
    // by kLight/kHeavy of the light one's motion: its share is below round-off.
    const double error = std::abs(r.separation.back() - (kRest + kAmplitude * std::cos(omega * duration)));
    // Round-off: each step rounds positions of size ~1 m, N steps of eps.
    const double round_off = (duration / dt + 10.0) * 2.3e-16 * kRest;
    if (info.implicit) {
      // Implicit Euler damps: the energy never rises and the stretch only shrinks.
      // The stretch s comes from positions of ~1 m, so it carries ~2 eps m of
      // rounding and U = ks s^2 / 2 about ks A (2 eps m): the energy's noise floor.
      const double energy_noise = stiffness * kAmplitude * 2.0 * 2.3e-16 * kRest;
      for (size_t k = 1; k < r.energy.size(); ++k) CHECK(r.energy[k] <= r.energy[k - 1] + energy_noise);
      CHECK(std::abs(r.separation.back() - kRest) <= kAmplitude + round_off);
    } else if (adaptive) {
      // Tolerance-controlled: error per period ~ tol per unit of solution (1 m here).
      CHECK(error <= 100.0 * kTolerance * (1.0 + duration / period) * kRest + round_off);
    } else {
      const double promised = promised_relative_error(info.order, omega * dt, omega * duration) * kAmplitude;
      CHECK(error <= promised + round_off);
    }
  }
}
