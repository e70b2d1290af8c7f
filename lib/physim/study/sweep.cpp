#include "physim/study/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "physim/core/errors.hpp"
#include "physim/integrators/registry.hpp"
#include "physim/scene/did_you_mean.hpp"

namespace physim::study {

namespace {

constexpr std::string_view kDoublingSuffix = "+doubling";

/// Significant digits kept in the interior values of a range.
constexpr int kSignificantDigits = 12;

std::string format_value(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

/// `value` rounded to kSignificantDigits digits, so 1e-2:1.25e-3:4 gives 0.005
/// rather than 0.004999999999999999 (a relative change below 1e-12).
double round_significant(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*e", kSignificantDigits - 1, value);
  return std::strtod(buffer, nullptr);
}

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(trim(text.substr(start, end == std::string_view::npos ? end : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

/// A whole token as a finite positive number, else UsageError.
double parse_positive(std::string_view token, std::string_view option, std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || error != std::errc() || end != token.data() + token.size()) {
    throw UsageError(std::string(option) + " '" + std::string(text) + "': '" + std::string(token) +
                     "' is not a number; write a range A:B:N or a list a,b,c");
  }
  if (!std::isfinite(value) || value <= 0.0) {
    throw UsageError(std::string(option) + " '" + std::string(text) + "': every value must be finite and > 0 (got " +
                     std::string(token) + ")");
  }
  return value;
}

std::vector<std::string_view> registered_names() {
  std::vector<std::string_view> names;
  for (const auto& info : integrators::registry()) names.push_back(info.name);
  return names;
}

/// The registry entry of `spec`, checked by parse_methods(), or a bug.
const integrators::IntegratorInfo& info_of(const MethodSpec& spec) {
  const integrators::IntegratorInfo* info = integrators::find_integrator(spec.integrator);
  if (info == nullptr) throw UsageError("unknown integrator '" + spec.integrator + "'");
  return *info;
}

}  // namespace

const char* control_name(Control control) {
  switch (control) {
    case Control::kEmbedded: return "embedded";
    case Control::kDoubling: return "doubling";
    case Control::kFixed: break;
  }
  return "none";
}

std::string RunConfig::method_label() const {
  switch (control) {
    case Control::kDoubling: return integrator + std::string(kDoublingSuffix);
    case Control::kFixed: {
      const integrators::IntegratorInfo* info = integrators::find_integrator(integrator);
      return info != nullptr && info->embedded ? integrator + " (fixed)" : integrator;
    }
    case Control::kEmbedded: break;
  }
  return integrator;
}

std::string RunConfig::setting_label() const {
  return adaptive() ? "tol=" + format_value(tolerance) : "dt=" + format_value(dt);
}

std::vector<double> log_space(double a, double b, int n) {
  std::vector<double> values(static_cast<std::size_t>(std::max(n, 0)));
  if (n <= 0) return values;
  values.front() = a;
  if (n == 1) return values;
  // Exponent i (log b - log a) / (n - 1): an integer multiple before the
  // division, so equal decades give exact integer exponents.
  const double log_a = std::log10(a);
  const double span = std::log10(b) - log_a;
  for (int i = 1; i + 1 < n; ++i) {
    const double value = std::pow(10.0, log_a + (static_cast<double>(i) * span) / (n - 1));
    values[static_cast<std::size_t>(i)] = round_significant(value);
  }
  values.back() = b;
  return values;
}

std::vector<double> parse_values(std::string_view text, std::string_view option) {
  const std::string_view body = trim(text);
  if (body.empty()) throw UsageError(std::string(option) + " is empty; write a range A:B:N or a list a,b,c");
  std::vector<double> values;

  // A range A:B:N.
  if (body.find(':') != std::string_view::npos) {
    const std::vector<std::string_view> parts = split(body, ':');
    if (parts.size() != 3 || body.find(',') != std::string_view::npos) {
      throw UsageError(std::string(option) + " '" + std::string(text) +
                       "': a range has three parts A:B:N (N values log-spaced from A to B)");
    }
    const double a = parse_positive(parts[0], option, text);
    const double b = parse_positive(parts[1], option, text);
    int n = 0;
    const auto [end, error] = std::from_chars(parts[2].data(), parts[2].data() + parts[2].size(), n);
    if (parts[2].empty() || error != std::errc() || end != parts[2].data() + parts[2].size() || n < 1 ||
        n > kMaxRangeCount) {
      throw UsageError(std::string(option) + " '" + std::string(text) + "': the count N must be an integer from 1 to " +
                       std::to_string(kMaxRangeCount) + " (got '" + std::string(parts[2]) + "')");
    }
    if (n == 1 && a != b) {
      throw UsageError(std::string(option) + " '" + std::string(text) +
                       "': a range of one value needs A = B; give N >= 2, or a single value");
    }
    if (n > 1 && a == b) {
      throw UsageError(std::string(option) + " '" + std::string(text) + "': A = B gives " + std::to_string(n) +
                       " equal values; use N = 1");
    }
    return log_space(a, b, n);
  }

  // A list a,b,c.
  for (const std::string_view token : split(body, ',')) {
    const double value = parse_positive(token, option, text);
    if (std::find(values.begin(), values.end(), value) != values.end()) {
      throw UsageError(std::string(option) + " '" + std::string(text) + "': " + std::string(token) +
                       " is listed twice");
    }
    values.push_back(value);
  }
  return values;
}

std::vector<double> parse_tolerances(std::string_view text) {
  std::vector<double> values = parse_values(text, "--tolerances");
  for (const double value : values) {
    if (value >= 1.0) {
      throw UsageError("--tolerances '" + std::string(text) + "': a tolerance must be < 1 (got " +
                       format_value(value) + ")");
    }
  }
  return values;
}

std::vector<MethodSpec> parse_methods(std::string_view text) {
  std::vector<MethodSpec> methods;
  const std::vector<std::string_view> names = registered_names();
  for (std::string_view token : split(text, ',')) {
    if (token.empty()) {
      throw UsageError("--integrators '" + std::string(text) + "': empty name; write a list such as rk4,dopri5");
    }
    // NAME or NAME+doubling.
    MethodSpec spec;
    if (token.size() > kDoublingSuffix.size() && token.ends_with(kDoublingSuffix)) {
      spec.doubling = true;
      token.remove_suffix(kDoublingSuffix.size());
    }
    spec.integrator = std::string(token);
    const integrators::IntegratorInfo* info = integrators::find_integrator(token);
    if (info == nullptr) {
      throw UsageError("--integrators: unknown integrator '" + spec.integrator + "'" +
                       scene::did_you_mean(token, names) + "; registered: " + scene::join_names(names, names.size()));
    }
    if (spec.doubling && (info->embedded || info->implicit)) {
      throw UsageError("--integrators: step doubling wraps fixed-step explicit methods, not '" + spec.integrator +
                       "'" + (info->embedded ? "; " + spec.integrator + " has its own error estimate" : ""));
    }
    const bool repeated = std::any_of(methods.begin(), methods.end(), [&](const MethodSpec& m) {
      return m.integrator == spec.integrator && m.doubling == spec.doubling;
    });
    if (repeated) throw UsageError("--integrators: '" + std::string(token) + "' is listed twice");
    methods.push_back(std::move(spec));
  }
  return methods;
}

std::vector<MethodSpec> default_methods() {
  std::vector<MethodSpec> methods;
  for (const auto& info : integrators::registry()) {
    // Position-based methods are in the registry but do not integrate f(t, y).
    if (info.implicit || info.position_based) continue;
    methods.push_back({std::string(info.name), false});
  }
  return methods;
}

std::vector<double> default_tolerances() { return log_space(1.0e-3, 1.0e-10, 8); }

std::vector<double> default_dts(double scene_dt, double sample_interval) {
  const double largest = sample_interval / std::ceil(sample_interval / (4.0 * scene_dt));
  std::vector<double> dts;
  for (int k = 0; k < 6; ++k) dts.push_back(largest / static_cast<double>(1 << k));
  return dts;
}

std::vector<RunConfig> expand_sweep(const SweepRequest& request) {
  if (!std::isfinite(request.atol_scale) || request.atol_scale < 0.0) {
    throw UsageError("--atol-scale must be finite and >= 0 (got " + format_value(request.atol_scale) + ")");
  }

  // The axes: what was given, or both defaults when neither was.
  const bool neither = request.tolerances.empty() && request.dts.empty();
  const std::vector<double> tolerances = neither ? default_tolerances() : request.tolerances;
  const std::vector<double> dts = neither ? default_dts(request.scene_dt, request.sample_interval) : request.dts;
  const bool named = !request.methods.empty();
  const std::vector<MethodSpec> methods = named ? request.methods : default_methods();

  std::vector<RunConfig> runs;
  for (const MethodSpec& spec : methods) {
    const integrators::IntegratorInfo& info = info_of(spec);
    const bool error_controlled = info.embedded || spec.doubling;
    // Embedded pairs run fixed steps too, but only when --dts asks for them.
    const bool fixed = !spec.doubling && (neither ? !info.embedded : !dts.empty());
    const std::size_t before = runs.size();

    // Adaptive runs across the tolerances.
    if (error_controlled) {
      for (const double tol : tolerances) {
        RunConfig run;
        run.integrator = spec.integrator;
        run.order = info.order;
        run.control = spec.doubling ? Control::kDoubling : Control::kEmbedded;
        run.tolerance = tol;
        run.atol = tol * request.atol_scale;
        runs.push_back(run);
      }
    }

    // Fixed-step runs across the steps.
    if (fixed) {
      for (const double dt : dts) {
        RunConfig run;
        run.integrator = spec.integrator;
        run.order = info.order;
        run.control = Control::kFixed;
        run.dt = dt;
        runs.push_back(run);
      }
    }

    // A method named on the command line must get at least one run.
    if (runs.size() == before && named) {
      const std::string label = spec.integrator + (spec.doubling ? std::string(kDoublingSuffix) : "");
      if (spec.doubling) {
        throw UsageError("--integrators " + label + ": step doubling is error-controlled and needs --tolerances");
      }
      throw UsageError("--integrators " + label + ": " + spec.integrator +
                       " has no embedded error estimate, so --tolerances does not apply to it; give --dts for "
                       "fixed steps, or sweep " + spec.integrator + std::string(kDoublingSuffix) +
                       " across the tolerances");
    }
  }
  if (runs.empty()) {
    throw UsageError("no run to make: no integrator" + std::string(named ? " named" : " registered") +
                     " takes the given " + (request.dts.empty() ? "--tolerances" : "--dts") +
                     " (tolerances apply to embedded pairs and NAME+doubling, steps to the others)");
  }
  return runs;
}

ReferenceChoice default_reference(const std::vector<RunConfig>& sweep, const SweepRequest& request) {
  ReferenceChoice choice;
  const integrators::IntegratorInfo* dop853 = integrators::find_integrator(kReferenceIntegrator);
  RunConfig& reference = choice.config;

  // dop853, a hundred times tighter than the tightest swept tolerance.
  if (dop853 != nullptr && dop853->embedded) {
    double tightest = std::numeric_limits<double>::infinity();
    for (const RunConfig& run : sweep) {
      if (run.adaptive()) tightest = std::min(tightest, run.tolerance);
    }
    const double tol = std::isfinite(tightest) ? std::max(tightest / kReferenceTighten, kReferenceTolFloor)
                                               : kReferenceTolFloor;
    reference.integrator = std::string(kReferenceIntegrator);
    reference.order = dop853->order;
    reference.control = Control::kEmbedded;
    reference.tolerance = tol;
    reference.atol = std::isfinite(tightest) ? tol * request.atol_scale : tol;
    choice.description = reference.integrator + " rtol=" + format_value(reference.tolerance) +
                         " atol=" + format_value(reference.atol);
    return choice;
  }

  // Fallback: rk4 with a step well below every swept one.
  double smallest = request.scene_dt;
  for (const RunConfig& run : sweep) {
    if (!run.adaptive()) smallest = std::min(smallest, run.dt);
  }
  const integrators::IntegratorInfo* rk4 = integrators::find_integrator("rk4");
  reference.integrator = "rk4";
  reference.order = rk4 != nullptr ? rk4->order : 4;
  reference.control = Control::kFixed;
  reference.dt = smallest / kFallbackStepDivisor;
  choice.fallback = true;
  choice.description = "rk4 dt=" + format_value(reference.dt) + " (fallback: " +
                       std::string(kReferenceIntegrator) + " is not registered)";
  return choice;
}

}  // namespace physim::study
