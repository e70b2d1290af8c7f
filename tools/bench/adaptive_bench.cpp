// Adaptive-method benchmarks: physim's dopri5 and dop853 driven the way
// Hairer's codes drive themselves, on an eccentric Kepler orbit and a softened
// 20-body problem, for the work-per-accuracy comparison with SciPy's DOP codes
// (tools/bench/hairer_compare.py runs those and joins the tables), and wall time
// per accuracy beside Boost.Odeint's controlled runge_kutta_dopri5 on the very
// same right-hand side, compiled into this binary when Boost's headers exist.
//
// usage: adaptive_bench problems
//        adaptive_bench counts
//        adaptive_bench timing [--repeats N] [--min-sample-ms MS]
//        adaptive_bench profile kepler|nbody20 TOL RUNS [physim|odeint]
// Every mode prints one JSON object per line on stdout.
//
// `problems` prints each problem's definition (initial state to 17 digits, so
// another program integrates the same bits), its reference end state and how far
// that reference can be trusted; `counts` prints Hairer's statistics (nfcn,
// nstep, naccpt, nrejct) and the end-point error for every method, tolerance and
// controller variant; `timing` prints median wall times; `profile` repeats one
// integration RUNS times, untimed, for an instruction count under
// `valgrind --tool=callgrind --toggle-collect='*profile_runs*'` (a count does not
// depend on the machine's load, a wall time does), and prints the last run's
// counts and end state so two builds can be checked to agree bit for bit.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "physim/core/types.hpp"
#include "physim/integrators/dop853_integrator.hpp"
#include "physim/integrators/dopri5_integrator.hpp"
#include "physim/integrators/integrator.hpp"

#if PHYSIM_BENCH_HAVE_ODEINT
// Boost 1.74's odeint pulls in boost/bind, which otherwise announces that its
// global placeholders are deprecated.
#define BOOST_BIND_GLOBAL_PLACEHOLDERS
#include <boost/numeric/odeint.hpp>
#endif

namespace {

using physim::Index;
using physim::Status;
using physim::VectorXd;
using physim::integrators::Dop853Integrator;
using physim::integrators::Dopri5Integrator;
using physim::integrators::ErrorControl;
using physim::integrators::Integrator;
using physim::integrators::OdeSystem;
using physim::integrators::StepResult;
using Clock = std::chrono::steady_clock;

/// The tolerances of the sweep, rtol = atol = 10^-k.
constexpr int kTightestExponent = 12;
constexpr int kLoosestExponent = 4;

// ---------------------------------------------------------------------------
// Problems. Each right-hand side is a plain function of raw arrays, so physim
// (through its DerivativeFn) and odeint (through a functor) call the same code.

/// f(y) -> dydt for an autonomous system of size n; both arrays hold n doubles.
using RawRhs = std::function<void(const double* y, double* dydt)>;

struct Problem {
  std::string name;
  std::string description;
  double t0 = 0.0;
  double t_end = 0.0;
  VectorXd y0;
  Index position_size = 0;
  RawRhs rhs;
  VectorXd reference;               ///< y(t_end)
  double reference_uncertainty = 0; ///< max-norm bound on the reference's own error
  std::string reference_kind;
  std::string parameters_json;      ///< problem-specific parameters, a JSON object body
};

// Kepler problem, DETEST class D (Hull et al. 1972): GM = 1, a = 1, starting at
// pericentre, y = (x, y, x', y').

constexpr double kKeplerEccentricity = 0.9;
constexpr double kKeplerEnd = 20.0;

void kepler_rhs(const double* y, double* dydt) {
  const double r2 = y[0] * y[0] + y[1] * y[1];
  const double r3 = r2 * std::sqrt(r2);
  dydt[0] = y[2];
  dydt[1] = y[3];
  dydt[2] = -y[0] / r3;
  dydt[3] = -y[1] / r3;
}

/// Exact state at time t from the eccentric anomaly u, u - e sin u = t (mean
/// motion 1), solved by Newton's iteration in long double so the reference is
/// good to the last bit of a double.
VectorXd kepler_exact(double t, double e) {
  const long double pi = 3.141592653589793238462643383279502884L;
  long double m = std::fmod(static_cast<long double>(t), 2.0L * pi);
  long double u = (e < 0.8) ? m : pi;  // the safe start for high eccentricity
  for (int iteration = 0; iteration < 100; ++iteration) {
    const long double du = (u - e * std::sin(u) - m) / (1.0L - e * std::cos(u));
    u -= du;
    if (std::fabs(du) <= 1e-19L) break;
  }
  const long double b = std::sqrt(1.0L - static_cast<long double>(e) * e);
  const long double rate = 1.0L / (1.0L - e * std::cos(u));  // du/dt
  VectorXd y(4);
  y[0] = static_cast<double>(std::cos(u) - e);
  y[1] = static_cast<double>(b * std::sin(u));
  y[2] = static_cast<double>(-std::sin(u) * rate);
  y[3] = static_cast<double>(b * std::cos(u) * rate);
  return y;
}

Problem kepler_problem() {
  Problem p;
  p.name = "kepler_e0.9";
  p.description = "Kepler orbit e = 0.9 (DETEST D5), GM = 1, a = 1, t in [0, 20]";
  p.t0 = 0.0;
  p.t_end = kKeplerEnd;
  p.y0 = kepler_exact(0.0, kKeplerEccentricity);  // (0.1, 0, 0, sqrt(19))
  p.position_size = 2;
  p.rhs = kepler_rhs;
  p.reference = kepler_exact(kKeplerEnd, kKeplerEccentricity);
  p.reference_uncertainty = 1.0e-15;
  p.reference_kind = "analytic (Kepler's equation in long double)";
  p.parameters_json = "\"eccentricity\": 0.9, \"GM\": 1.0, \"a\": 1.0";
  return p;
}

// Softened gravitation of N equal masses, G = 1, y = [x_0 y_0 z_0 x_1 ... | v].

constexpr int kBodies = 20;
constexpr double kSoftening = 0.01;
constexpr double kNBodyEnd = 2.0;
constexpr std::uint64_t kNBodySeed = 20240613;

/// splitmix64 (Steele, Lea, Flood 2014): a tiny generator whose stream is the same
/// on every platform, unlike std's distributions.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [-1, 1).
  double symmetric() { return static_cast<double>(next() >> 11) * 0x1.0p-52 - 1.0; }
};

/// Softened accelerations a_i = sum_j G m_j (x_j - x_i) / (|x_j - x_i|^2 + eps^2)^(3/2):
/// the same formula SciPy's side evaluates (hairer_compare.py).
void nbody_rhs(const double* y, double* dydt, const std::vector<double>& mass, double eps2) {
  const int n = static_cast<int>(mass.size());
  const double* x = y;
  const double* v = y + 3 * n;
  double* a = dydt + 3 * n;
  std::memcpy(dydt, v, sizeof(double) * 3 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    double ax = 0.0, ay = 0.0, az = 0.0;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = x[3 * j] - x[3 * i];
      const double dy = x[3 * j + 1] - x[3 * i + 1];
      const double dz = x[3 * j + 2] - x[3 * i + 2];
      const double r2 = dx * dx + dy * dy + dz * dz + eps2;
      const double w = mass[static_cast<size_t>(j)] / (r2 * std::sqrt(r2));  // G = 1
      ax += w * dx;
      ay += w * dy;
      az += w * dz;
    }
    a[3 * i] = ax;
    a[3 * i + 1] = ay;
    a[3 * i + 2] = az;
  }
}

/// The 20-body initial state: positions uniform in the unit ball, velocities
/// uniform in a ball, both moved to the centre-of-mass frame, then velocities
/// scaled to virial equilibrium (kinetic energy = |potential energy| / 2, with the
/// softened potential), so the cluster neither collapses nor flies apart and close
/// encounters happen on their own time.
VectorXd nbody_initial_state(const std::vector<double>& mass, double eps2) {
  const int n = static_cast<int>(mass.size());
  SplitMix64 rng{kNBodySeed};
  VectorXd y = VectorXd::Zero(6 * n);
  auto draw_in_ball = [&rng](double* out) {
    double s;
    do {
      out[0] = rng.symmetric();
      out[1] = rng.symmetric();
      out[2] = rng.symmetric();
      s = out[0] * out[0] + out[1] * out[1] + out[2] * out[2];
    } while (s > 1.0);
  };
  for (int i = 0; i < n; ++i) draw_in_ball(&y[3 * i]);
  for (int i = 0; i < n; ++i) draw_in_ball(&y[3 * n + 3 * i]);
  // Centre-of-mass frame for positions and velocities.
  double total = 0.0;
  for (const double m : mass) total += m;
  for (int block = 0; block < 2; ++block) {
    for (int c = 0; c < 3; ++c) {
      double mean = 0.0;
      for (int i = 0; i < n; ++i) mean += mass[static_cast<size_t>(i)] * y[3 * n * block + 3 * i + c];
      mean /= total;
      for (int i = 0; i < n; ++i) y[3 * n * block + 3 * i + c] -= mean;
    }
  }
  // Virial scaling of the velocities.
  double kinetic = 0.0, potential = 0.0;
  for (int i = 0; i < n; ++i) {
    const double* v = &y[3 * n + 3 * i];
    kinetic += 0.5 * mass[static_cast<size_t>(i)] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int j = i + 1; j < n; ++j) {
      const double dx = y[3 * j] - y[3 * i], dy = y[3 * j + 1] - y[3 * i + 1], dz = y[3 * j + 2] - y[3 * i + 2];
      potential -= mass[static_cast<size_t>(i)] * mass[static_cast<size_t>(j)] /
                   std::sqrt(dx * dx + dy * dy + dz * dz + eps2);
    }
  }
  const double scale = std::sqrt(0.5 * std::abs(potential) / kinetic);
  y.tail(3 * n) *= scale;
  return y;
}

/// Statistics of a run driven like Hairer's codes (his IWORK(17..20)).
struct DrivenRun {
  bool ok = true;
  std::string failure;
  long nfcn = 0;
  long nstep = 0;
  long naccpt = 0;
  long nrejct = 0;
  VectorXd y;
};

/// The problem as physim's OdeSystem (y = [q | v]); `problem` must outlive it.
/// Evaluations are counted by the integrator (StepResult::rhs_evaluations).
OdeSystem make_system(const Problem& problem) {
  OdeSystem system;
  system.position_size = problem.position_size;
  const RawRhs* rhs = &problem.rhs;
  system.derivative = [rhs](double, const VectorXd& y, VectorXd& dydt) {
    (*rhs)(y.data(), dydt.data());
    return Status::ok();
  };
  return system;
}

/// scipy.integrate.ode's 'dop853' passes dfactor = 0.3 as WORK(3), where dop853.f's
/// own default (and physim's) is 0.333: the smallest ratio h_new / h.
constexpr double kScipyDop853Dfactor = 0.3;

/// Controller variants of the counts comparison.
enum class Variant {
  kPhysimDefault,     ///< the method's default_error_control() (Hairer's documented defaults)
  kScipyFactor,       ///< DOP853 with SciPy's dfactor = 0.3 instead of 0.333
  kScipyFactorCReject ///< ... and SciPy's C rejection rule h_new = h * dfactor (see below)
};

const char* variant_name(Variant variant) {
  switch (variant) {
    case Variant::kPhysimDefault: return "physim_default";
    case Variant::kScipyFactor: return "scipy_dfactor";
    case Variant::kScipyFactorCReject: return "scipy_dfactor_c_reject";
  }
  return "?";
}

/// Hairer's outer loop (dopri5.f DOPCOR / dop853.f DP86CO), against physim's
/// Integrator interface:
///   h = HINIT bounded by h_max = t_end - t0 (2 evaluations, counted in nfcn);
///   every attempt: stop if nstep > nmax or 0.1 |h| <= |t| uround; if
///   t + 1.01 h > t_end, h = t_end - t (land on t_end); nstep += 1; attempt;
///   accepted: naccpt += 1, stop after the last step; rejected: nrejct += 1 once a
///   step has been accepted; h = the controller's proposal.
/// c_rejection_factor > 0 replaces the proposal after a rejection by
/// h / (1 / c_rejection_factor), c_rejection_factor being the controller's min_factor:
/// what SciPy's C translation of DP86CO computes (its line reads
/// min(facc1, facc1 / safe) where dop853.f has min(facc1, fac11 / safe), so the
/// rejected step always shrinks by the largest factor), to test that this is the
/// difference that remains.
DrivenRun drive_like_hairer(Integrator& integrator, const OdeSystem& system, const Problem& problem,
                            double c_rejection_factor = 0.0, long max_steps = 10000000) {
  constexpr double kUround = 2.3e-16;  // dopri5.f's default WORK(1)
  DrivenRun run;
  run.y = problem.y0;
  double t = problem.t0;
  const double t_end = problem.t_end;
  const bool c_rejection = c_rejection_factor > 0.0;
  const double inverse_min_factor = c_rejection ? 1.0 / c_rejection_factor : 0.0;
  int hinit_evaluations = 0;
  double h = integrator.initial_step(system, t, run.y, t_end - t, hinit_evaluations);
  run.nfcn += hinit_evaluations;
  bool last = false;
  while (true) {
    if (run.nstep > max_steps) {
      run.ok = false;
      run.failure = "more than nmax steps";
      break;
    }
    if (0.1 * std::abs(h) <= std::abs(t) * kUround) {
      run.ok = false;
      run.failure = "step size too small";
      break;
    }
    if (t + 1.01 * h - t_end > 0.0) {
      h = t_end - t;
      last = true;
    }
    ++run.nstep;
    const StepResult result = integrator.step(system, t, h, run.y);
    run.nfcn += result.rhs_evaluations;
    if (!result.status.is_ok()) {
      run.ok = false;
      run.failure = result.status.message();
      break;
    }
    if (result.accepted) {
      ++run.naccpt;
      if (last) break;
      h = result.h_next;
    } else {
      if (run.naccpt >= 1) ++run.nrejct;
      last = false;
      h = c_rejection ? h / inverse_min_factor : result.h_next;
    }
  }
  return run;
}

/// A fresh integrator of `method` with rtol = atol = tol, h_max = the span, and the
/// variant's controller constants. DOP853 runs without dense output, like SciPy's
/// (iout = 0): 11 evaluations per attempt plus 1 per accepted step.
std::unique_ptr<Integrator> make_method(const std::string& method, double tol, const Problem& problem,
                                        Variant variant) {
  std::unique_ptr<Integrator> integrator;
  if (method == "dopri5") {
    integrator = std::make_unique<Dopri5Integrator>();
  } else {
    integrator = std::make_unique<Dop853Integrator>(false);
  }
  ErrorControl control = integrator->default_error_control();
  control.rtol = tol;
  control.atol = tol;
  control.dt_max = problem.t_end - problem.t0;  // Hairer's HMAX default, XEND - X
  if (variant != Variant::kPhysimDefault) control.min_factor = kScipyDop853Dfactor;
  integrator->set_error_control(control);
  return integrator;
}

double max_distance(const VectorXd& a, const VectorXd& b) { return (a - b).cwiseAbs().maxCoeff(); }

Problem nbody_problem() {
  Problem p;
  p.name = "nbody20";
  p.description = "20 bodies, equal masses 1/20, G = 1, softening 0.01, virialised cluster, t in [0, 2]";
  p.t0 = 0.0;
  p.t_end = kNBodyEnd;
  auto mass = std::make_shared<std::vector<double>>(kBodies, 1.0 / kBodies);
  const double eps2 = kSoftening * kSoftening;
  p.y0 = nbody_initial_state(*mass, eps2);
  p.position_size = 3 * kBodies;
  p.rhs = [mass, eps2](const double* y, double* dydt) { nbody_rhs(y, dydt, *mass, eps2); };
  // Reference: physim's DOP853 at 1e-14; its own error is bounded by its distance
  // to the 1e-13 run (DOP853 is tolerance-proportional, so the 1e-14 run is about
  // ten times closer to the truth than that distance).
  auto tight = [&p](double tol) {
    auto integrator = make_method("dop853", tol, p, Variant::kPhysimDefault);
    return drive_like_hairer(*integrator, make_system(p), p);
  };
  const DrivenRun reference = tight(1.0e-14);
  const DrivenRun check = tight(1.0e-13);
  p.reference = reference.y;
  p.reference_uncertainty = max_distance(reference.y, check.y);
  p.reference_kind = "physim dop853 at rtol = atol = 1e-14 (uncertainty: distance to the 1e-13 run)";
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "\"bodies\": %d, \"G\": 1.0, \"softening\": %.17g, \"seed\": %llu, \"mass\": %.17g",
                kBodies, kSoftening, static_cast<unsigned long long>(kNBodySeed), 1.0 / kBodies);
  p.parameters_json = buffer;
  return p;
}

std::vector<Problem> all_problems() {
  std::vector<Problem> problems;
  problems.push_back(kepler_problem());
  problems.push_back(nbody_problem());
  return problems;
}

// ---------------------------------------------------------------------------
// JSON output (one object per line).

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string json_array(const VectorXd& y) {
  std::string out = "[";
  for (Index i = 0; i < y.size(); ++i) {
    if (i > 0) out += ", ";
    out += json_number(y[i]);
  }
  return out + "]";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

double tolerance(int exponent) { return std::pow(10.0, -exponent); }

// ---------------------------------------------------------------------------
// Modes.

int print_problems() {
  for (const Problem& p : all_problems()) {
    std::printf(
        "{\"problem\": %s, \"description\": %s, \"t0\": %s, \"t_end\": %s, \"position_size\": %lld, "
        "\"parameters\": {%s}, \"y0\": %s, \"reference\": %s, \"reference_kind\": %s, "
        "\"reference_uncertainty\": %s}\n",
        json_string(p.name).c_str(), json_string(p.description).c_str(), json_number(p.t0).c_str(),
        json_number(p.t_end).c_str(), static_cast<long long>(p.position_size), p.parameters_json.c_str(),
        json_array(p.y0).c_str(), json_array(p.reference).c_str(), json_string(p.reference_kind).c_str(),
        json_number(p.reference_uncertainty).c_str());
  }
  return 0;
}

int print_counts() {
  for (const Problem& p : all_problems()) {
    for (const std::string method : {"dopri5", "dop853"}) {
      std::vector<Variant> variants{Variant::kPhysimDefault};
      if (method == "dop853") {
        variants.push_back(Variant::kScipyFactor);
        variants.push_back(Variant::kScipyFactorCReject);
      }
      for (const Variant variant : variants) {
        for (int k = kLoosestExponent; k <= kTightestExponent; ++k) {
          const double tol = tolerance(k);
          auto integrator = make_method(method, tol, p, variant);
          const double c_rejection_factor =
              variant == Variant::kScipyFactorCReject ? kScipyDop853Dfactor : 0.0;
          const DrivenRun run = drive_like_hairer(*integrator, make_system(p), p, c_rejection_factor);
          std::printf(
              "{\"mode\": \"counts\", \"problem\": %s, \"method\": %s, \"variant\": %s, \"tol\": %s, "
              "\"ok\": %s, \"failure\": %s, \"nfcn\": %ld, \"nstep\": %ld, \"naccpt\": %ld, \"nrejct\": %ld, "
              "\"error\": %s, \"y_end\": %s}\n",
              json_string(p.name).c_str(), json_string(method).c_str(), json_string(variant_name(variant)).c_str(),
              json_number(tol).c_str(), run.ok ? "true" : "false", json_string(run.failure).c_str(), run.nfcn,
              run.nstep, run.naccpt, run.nrejct, json_number(max_distance(run.y, p.reference)).c_str(),
              json_array(run.y).c_str());
          std::fflush(stdout);
        }
      }
    }
  }
  return 0;
}

/// One timed implementation: runs the integration once and reports its counts.
struct TimedRun {
  long evaluations = 0;
  long steps = 0;      ///< accepted steps
  long attempts = 0;   ///< all attempts (-1 when the implementation does not say)
  VectorXd y;
};

/// A timed subject: one call runs one whole integration.
struct Subject {
  explicit Subject(std::function<void()> fn) : run(std::move(fn)) {}
  std::function<void()> run;
  int inner = 1;                ///< runs per timed sample
  std::vector<double> seconds;  ///< per-run wall time of each sample [s]
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/// Times the subjects in alternation: after a warm-up run that also calibrates
/// how many runs make a sample of at least min_sample seconds (so short
/// integrations are not dominated by the clock), round r takes one sample of
/// each subject, in forward order on even rounds and backward on odd ones. On a
/// shared machine, load that comes and goes then hits both subjects alike, and
/// the ratio of the samples of one round (paired_ratio_median) is steadier than
/// the ratio of the medians.
void time_alternating(std::vector<Subject*> subjects, int repeats, double min_sample) {
  for (Subject* subject : subjects) {
    const auto start = Clock::now();
    subject->run();
    const double once = std::chrono::duration<double>(Clock::now() - start).count();
    subject->inner = std::max(1, static_cast<int>(std::ceil(min_sample / std::max(once, 1e-9))));
    subject->seconds.clear();
  }
  for (int r = 0; r < repeats; ++r) {
    for (size_t k = 0; k < subjects.size(); ++k) {
      Subject* subject = subjects[r % 2 == 0 ? k : subjects.size() - 1 - k];
      const auto begin = Clock::now();
      for (int i = 0; i < subject->inner; ++i) subject->run();
      subject->seconds.push_back(std::chrono::duration<double>(Clock::now() - begin).count() /
                                 subject->inner);
    }
  }
}

/// Median over rounds of a.seconds[r] / b.seconds[r].
[[maybe_unused]] double paired_ratio_median(const Subject& a, const Subject& b) {
  std::vector<double> ratios;
  for (size_t r = 0; r < a.seconds.size() && r < b.seconds.size(); ++r) ratios.push_back(a.seconds[r] / b.seconds[r]);
  return ratios.empty() ? std::nan("") : median(ratios);
}

TimedRun run_physim_dopri5(const Problem& p, double tol) {
  auto integrator = make_method("dopri5", tol, p, Variant::kPhysimDefault);
  const DrivenRun run = drive_like_hairer(*integrator, make_system(p), p);
  return {run.nfcn, run.naccpt, run.nstep, run.y};
}

#if PHYSIM_BENCH_HAVE_ODEINT
namespace odeint = boost::numeric::odeint;
using OdeintState = std::vector<double>;

/// The problem's right-hand side in odeint's system signature, counting calls.
struct OdeintSystem {
  const RawRhs* rhs;
  long* evaluations;
  void operator()(const OdeintState& x, OdeintState& dxdt, double /*t*/) const {
    ++*evaluations;
    (*rhs)(x.data(), dxdt.data());
  }
};

/// physim's starting step (Hairer's HINIT) for `p` at rtol = atol = tol, which
/// odeint starts from.
double hinit_step(const Problem& p, double tol) {
  Dopri5Integrator hinit;
  ErrorControl control;
  control.rtol = tol;
  control.atol = tol;
  hinit.set_error_control(control);
  int unused = 0;
  return hinit.initial_step(make_system(p), p.t0, p.y0, p.t_end - p.t0, unused);
}

/// odeint's controlled Dormand-Prince 5(4), integrate_adaptive from t0 to t_end
/// (it clips the last step to land there) with the given first step. Its error
/// check is a max norm, err = max_i |e_i| / (atol + rtol (|x_i| + h |x'_i|)), where
/// physim (and Hairer) use an RMS over sk = atol + rtol max(|y0_i|, |y1_i|).
TimedRun run_odeint_dopri5(const Problem& p, double tol, double h0) {
  TimedRun result;
  OdeintState x(p.y0.data(), p.y0.data() + p.y0.size());
  auto stepper = odeint::make_controlled(tol, tol, odeint::runge_kutta_dopri5<OdeintState>());
  result.steps = static_cast<long>(
      odeint::integrate_adaptive(stepper, OdeintSystem{&p.rhs, &result.evaluations}, x, p.t0, p.t_end, h0));
  result.attempts = -1;
  result.y = Eigen::Map<const VectorXd>(x.data(), static_cast<Index>(x.size()));
  return result;
}
#endif

void print_timing_line(const Problem& p, const char* implementation, double tol, const Subject& subject,
                       const TimedRun& run, const std::string& extra) {
  std::printf(
      "{\"mode\": \"timing\", \"problem\": %s, \"implementation\": \"%s\", \"tol\": %s, \"seconds\": %s, "
      "\"seconds_min\": %s, \"repeats\": %zu, \"runs_per_sample\": %d, \"evaluations\": %ld, \"accepted\": %ld, "
      "\"attempts\": %s, \"error\": %s%s}\n",
      json_string(p.name).c_str(), implementation, json_number(tol).c_str(), json_number(median(subject.seconds)).c_str(),
      json_number(*std::min_element(subject.seconds.begin(), subject.seconds.end())).c_str(), subject.seconds.size(),
      subject.inner, run.evaluations, run.steps, run.attempts < 0 ? "null" : std::to_string(run.attempts).c_str(),
      json_number(max_distance(run.y, p.reference)).c_str(), extra.c_str());
}

int print_timing(int repeats, double min_sample) {
#if !PHYSIM_BENCH_HAVE_ODEINT
  std::printf(
      "{\"mode\": \"timing\", \"odeint\": \"skipped\", \"reason\": \"boost/numeric/odeint.hpp not found at "
      "configure time (Debian: apt-get install libboost-dev, then reconfigure)\"}\n");
#endif
  for (const Problem& p : all_problems()) {
    for (int k = kLoosestExponent; k <= kTightestExponent; ++k) {
      const double tol = tolerance(k);
      TimedRun physim_run;
      Subject physim([&] { physim_run = run_physim_dopri5(p, tol); });
#if PHYSIM_BENCH_HAVE_ODEINT
      // odeint starts from physim's HINIT step, computed once outside the timing
      // (physim's runs pay HINIT's 2 evaluations; odeint's do not).
      const double h0 = hinit_step(p, tol);
      TimedRun odeint_run;
      Subject odeint_subject([&] { odeint_run = run_odeint_dopri5(p, tol, h0); });
      time_alternating({&physim, &odeint_subject}, repeats, min_sample);
      print_timing_line(p, "physim_dopri5", tol, physim, physim_run,
                        ", \"paired_ratio_to_odeint\": " + json_number(paired_ratio_median(physim, odeint_subject)));
      print_timing_line(p, "odeint_dopri5", tol, odeint_subject, odeint_run, ", \"h0\": " + json_number(h0));
#else
      time_alternating({&physim}, repeats, min_sample);
      print_timing_line(p, "physim_dopri5", tol, physim, physim_run, "");
#endif
      std::fflush(stdout);
    }
  }
  return 0;
}

/// RUNS integrations of `p` at rtol = atol = tol by one implementation, the
/// function callgrind collects in (noinline, so it keeps its name).
[[gnu::noinline]] TimedRun profile_runs(const Problem& p, double tol, int runs, bool odeint_side) {
  TimedRun run;
#if PHYSIM_BENCH_HAVE_ODEINT
  double h0 = 0.0;
  if (odeint_side) h0 = hinit_step(p, tol);
  for (int r = 0; r < runs; ++r) run = odeint_side ? run_odeint_dopri5(p, tol, h0) : run_physim_dopri5(p, tol);
#else
  (void)odeint_side;
  for (int r = 0; r < runs; ++r) run = run_physim_dopri5(p, tol);
#endif
  return run;
}

int print_profile(const std::string& problem, double tol, int runs, const std::string& side) {
  const Problem p = problem == "kepler" ? kepler_problem() : nbody_problem();
#if !PHYSIM_BENCH_HAVE_ODEINT
  if (side == "odeint") {
    std::fprintf(stderr, "adaptive_bench: built without boost/numeric/odeint.hpp\n");
    return 2;
  }
#endif
  const TimedRun run = profile_runs(p, tol, runs, side == "odeint");
  std::printf(
      "{\"mode\": \"profile\", \"problem\": %s, \"implementation\": \"%s_dopri5\", \"tol\": %s, "
      "\"runs\": %d, \"evaluations\": %ld, \"accepted\": %ld, \"error\": %s, \"y_end\": %s}\n",
      json_string(p.name).c_str(), side.c_str(), json_number(tol).c_str(), runs, run.evaluations, run.steps,
      json_number(max_distance(run.y, p.reference)).c_str(), json_array(run.y).c_str());
  return 0;
}

int usage() {
  std::fprintf(stderr,
               "usage: adaptive_bench problems | counts | timing [--repeats N] [--min-sample-ms MS]\n"
               "       adaptive_bench profile kepler|nbody20 TOL RUNS [physim|odeint]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string mode = argv[1];
  if (mode == "problems") return print_problems();
  if (mode == "counts") return print_counts();
  if (mode == "profile") {
    if (argc < 5 || argc > 6) return usage();
    const std::string problem = argv[2];
    const std::string side = argc == 6 ? argv[5] : "physim";
    if ((problem != "kepler" && problem != "nbody20") || (side != "physim" && side != "odeint")) return usage();
    return print_profile(problem, std::atof(argv[3]), std::max(1, std::atoi(argv[4])), side);
  }
  if (mode == "timing") {
    int repeats = 11;
    double min_sample_ms = 20.0;
    for (int i = 2; i < argc; ++i) {
      const std::string option = argv[i];
      if (option == "--repeats" && i + 1 < argc) {
        repeats = std::max(1, std::atoi(argv[++i]));
      } else if (option == "--min-sample-ms" && i + 1 < argc) {
        min_sample_ms = std::atof(argv[++i]);
      } else {
        return usage();
      }
    }
    return print_timing(repeats, 1e-3 * min_sample_ms);
  }
  return usage();
}
