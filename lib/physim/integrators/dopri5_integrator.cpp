#include "physim/integrators/dopri5_integrator.hpp"

namespace physim::integrators {
namespace {

// The tableau of the header comment, row s holding a_{s+1, 1..s}.
constexpr double kC[7] = {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
constexpr double kA[7][6] = {
    {},
    {1.0 / 5.0},
    {3.0 / 40.0, 9.0 / 40.0},
    {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
    {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
    {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0},
    {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0},
};

// b - b^: the 5th-order weights minus the embedded 4th-order ones.
constexpr double kE[7] = {71.0 / 57600.0,       0.0,          -71.0 / 16695.0, 71.0 / 1920.0,
                          -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};

// Shampine's dense-output weights d_i of r5 = h sum d_i k_i.
constexpr double kD[7] = {-12715105075.0 / 11282082432.0, 0.0,
                          87487479700.0 / 32700410799.0,  -10690763975.0 / 1880347072.0,
                          701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0,
                          69997945.0 / 29380423.0};

constexpr SlopeTerms kDenseTerms{kD};

constexpr auto kRows = tableau_rows(kA);

// The 5th-order solution's weights b: row 7 of the tableau (FSAL).
constexpr std::span<const double> kB(kA[6], 6);

constexpr EmbeddedRkMethod kMethod{
    .c = kC,
    .a = kRows,
    .step_stages = 6,
    .b = kB,
    .error_weights = kE,
    .end_slope = EndSlope::kInStep,
    .error_order = 4,
    .beta_weight = 0.75,
    .hinit_order = 5,  // the error estimate scales as h^5
    .dense_terms = 5,
    .fold_h_into_a21 = true,  // dopri5.f's association: end states match it bit for bit
};

constexpr EmbeddedRkKernels kKernels = EmbeddedRungeKuttaIntegrator::compile_kernels<kMethod>();

}  // namespace

Dopri5Integrator::Dopri5Integrator() : EmbeddedRungeKuttaIntegrator(kMethod, kKernels) {}

void Dopri5Integrator::form_dense_output(std::span<const VectorXd> k, double h,
                                         const VectorXd& y0, const VectorXd& y1,
                                         std::span<VectorXd> terms) const {
  // From y_n, y_{n+1}, k1 and k7, and Shampine's r5 = h sum d_i k_i.
  hermite_terms(k, h, y0, y1, terms);
  scaled_slope_sum<kDenseTerms>(k, h, terms[4]);
}

}  // namespace physim::integrators
