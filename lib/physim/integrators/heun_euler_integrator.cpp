#include "physim/integrators/heun_euler_integrator.hpp"

namespace physim::integrators {
namespace {

// The tableau of the header comment: stage 2 at the Euler point y + h k1.
constexpr double kC[2] = {0.0, 1.0};
constexpr double kA[2][1] = {{}, {1.0}};
constexpr auto kRows = tableau_rows(kA);

// Heun's weights b and b - b^ (b^ = explicit Euler).
constexpr double kB[2] = {0.5, 0.5};
constexpr double kE[2] = {-0.5, 0.5};

constexpr EmbeddedRkMethod kMethod{
    .c = kC,
    .a = kRows,
    .step_stages = 2,
    .b = kB,
    .error_weights = kE,
    .end_slope = EndSlope::kNone,  // k2 is f at the Euler point, not at y_{n+1}
    .error_order = 1,
    .beta_weight = 0.75,
    .hinit_order = 2,  // the error estimate scales as h^2
    .dense_terms = 0,
};

constexpr EmbeddedRkKernels kKernels = EmbeddedRungeKuttaIntegrator::compile_kernels<kMethod>();

}  // namespace

HeunEulerIntegrator::HeunEulerIntegrator() : EmbeddedRungeKuttaIntegrator(kMethod, kKernels) {}

}  // namespace physim::integrators
