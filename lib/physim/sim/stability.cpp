#include "physim/sim/stability.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "physim/forces/field_table.hpp"
#include "physim/integrators/registry.hpp"

namespace physim::sim {

double mode_growth(const std::string& integrator, double omega, double gamma, double h) {
  // The oscillator as a [q | v] system, so the symplectic methods apply too.
  integrators::OdeSystem system;
  system.position_size = 1;
  system.derivative = [omega, gamma](double, const VectorXd& y, VectorXd& dydt) {
    dydt[0] = y[1];
    dydt[1] = -omega * omega * y[0] - 2.0 * gamma * y[1];
    return Status::ok();
  };
  system.inverse_mass = VectorXd::Ones(1);
  system.linearisation = [omega, gamma](double, const VectorXd& y, VectorXd& force, SparseMatrix& dfdq,
                                        SparseMatrix& dfdv) {
    force.resize(1);
    force[0] = -omega * omega * y[0] - 2.0 * gamma * y[1];
    dfdq.resize(1, 1);
    dfdq.coeffRef(0, 0) = -omega * omega;
    dfdv.resize(1, 1);
    dfdv.coeffRef(0, 0) = -2.0 * gamma;
    return Status::ok();
  };

  // Columns of the one-step matrix: the images of (1, 0) and (0, 1).
  double m[2][2];
  for (int column = 0; column < 2; ++column) {
    auto method = integrators::make_integrator(integrator);
    VectorXd y = VectorXd::Zero(2);
    y[column] = 1.0;
    double t = 0.0;
    const integrators::StepResult r = method->step(system, t, h, y);
    if (!r.status.is_ok() || !y.allFinite()) return std::numeric_limits<double>::infinity();
    m[0][column] = y[0];
    m[1][column] = y[1];
  }
  // Spectral radius of the 2 x 2 matrix.
  const double trace = m[0][0] + m[1][1];
  const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  const std::complex<double> root = std::sqrt(std::complex<double>(trace * trace / 4.0 - det, 0.0));
  return std::max(std::abs(trace / 2.0 + root), std::abs(trace / 2.0 - root));
}

SpringMode stiffest_mode(const Model& model) {
  SpringMode mode;
  // The drag on a particle: the scene's and every wind's (a region may spare some: an upper bound).
  double drag = model.drag;
  for (const ForceField& field : model.fields) drag += forces::field_kind(field.type).drag(field);
  for (Index k = 0; k < model.springs.size(); ++k) {
    const auto s = static_cast<size_t>(k);
    const double wa = model.particles.inv_mass[static_cast<size_t>(model.springs.i[s])];
    const double wb = model.particles.inv_mass[static_cast<size_t>(model.springs.j[s])];
    const double omega = std::sqrt(model.springs.stiffness[s] * (wa + wb));
    if (omega > mode.omega) {
      mode.spring = k;
      mode.omega = omega;
      mode.gamma = 0.5 * (model.springs.damping[s] * (wa + wb) + drag * std::max(wa, wb));
    }
  }
  return mode;
}

}  // namespace physim::sim
