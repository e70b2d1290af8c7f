#include "physim/integrators/bs32_integrator.hpp"

namespace physim::integrators {
namespace {

// The tableau of the header comment, row s holding a_{s+1, 1..s}.
constexpr double kC[4] = {0.0, 1.0 / 2.0, 3.0 / 4.0, 1.0};
constexpr double kA[4][3] = {
    {},
    {1.0 / 2.0},
    {0.0, 3.0 / 4.0},
    {2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0},
};

// b - b^: the 3rd-order weights minus the embedded 2nd-order ones.
// (2/9 - 7/24, 1/3 - 1/4, 4/9 - 1/3, 0 - 1/8) in lowest terms.
constexpr double kE[4] = {-5.0 / 72.0, 1.0 / 12.0, 1.0 / 9.0, -1.0 / 8.0};

constexpr auto kRows = tableau_rows(kA);

// The 3rd-order solution's weights b: row 4 of the tableau (FSAL).
constexpr std::span<const double> kB(kA[3], 3);

constexpr EmbeddedRkMethod kMethod{
    .c = kC,
    .a = kRows,
    .step_stages = 3,
    .b = kB,
    .error_weights = kE,
    .end_slope = EndSlope::kInStep,
    .error_order = 2,
    .beta_weight = 0.75,
    .hinit_order = 3,  // the error estimate scales as h^3
    .dense_terms = 4,
};

constexpr EmbeddedRkKernels kKernels = EmbeddedRungeKuttaIntegrator::compile_kernels<kMethod>();

}  // namespace

Bs32Integrator::Bs32Integrator() : EmbeddedRungeKuttaIntegrator(kMethod, kKernels) {}

}  // namespace physim::integrators
