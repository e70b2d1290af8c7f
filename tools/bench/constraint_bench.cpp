// Constraint solve per derivative evaluation on chains of 10, 100 and 1000 rigid
// links (distance constraints from a fixed anchor; random link directions, or
// all along x as in scenes/constrained_chain.yaml, where J W J^T is worst
// conditioned; velocities projected onto the constraints), against baselines measured in the
// same run on the same matrix:
//   spring_eval       eval_derivative of the same chain with springs instead of
//                     rods (the cost of the unconstrained model)
//   physim_solve      add_constraint_forces: rows, assembly of J W J^T in place,
//                     numeric LDL^T (pattern and AMD order analysed once), solve
//   physim_eval       the whole eval_derivative with constraints
//   cg_solve          Eigen's ConjugateGradient (Jacobi preconditioner) on the same
//                     J W J^T to a relative residual of 1e-12: iterations and time
//   dense_ldlt        Eigen's dense LDLT of the same matrix (factor + solve)
// Prints one JSON object per chain: medians over `repeats` timed calls.
//
// usage: constraint_bench [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>

#include "physim/dynamics/eval_derivative.hpp"
#include "physim/state/state.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using physim::Index;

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

/// A chain of `links` rods of 2 cm from a fixed anchor, 1 g per bead, gravity.
physim::Model chain_model(Index links, bool rods) {
  physim::Model model;
  model.layout.particle_count = links + 1;
  for (Index i = 0; i <= links; ++i) {
    model.particles.mass.push_back(0.001);
    model.particles.inv_mass.push_back(i == 0 ? 0.0 : 1000.0);
    model.particles.radius.push_back(0.0);
    model.particles.charge.push_back(0.0);
    std::string name = "b";
    name += std::to_string(i);
    model.particle_names.push_back(name);
  }
  model.gravity = physim::Vec3(0, 0, -9.81);
  model.has_gravity = true;
  for (Index k = 0; k < links; ++k) {
    if (rods) {
      model.constraints.distances.a.push_back(static_cast<int>(k));
      model.constraints.distances.b.push_back(static_cast<int>(k + 1));
      model.constraints.distances.anchor.push_back(physim::Vec3::Zero());
      model.constraints.distances.length.push_back(0.02);
      model.constraints.distances.source.push_back(static_cast<int>(k));
      std::string label = "constraints[";
      label += std::to_string(k);
      label += "]";
      model.constraints.labels.push_back(label);
    } else {
      model.springs.i.push_back(static_cast<int>(k));
      model.springs.j.push_back(static_cast<int>(k + 1));
      model.springs.rest_length.push_back(0.02);
      model.springs.stiffness.push_back(100.0);
      model.springs.damping.push_back(0.1);
    }
  }
  return model;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 51;
  for (const bool straight : {false, true}) {
  for (const Index links : {10, 100, 1000}) {
    const physim::Model rods = chain_model(links, true);
    const physim::Model springs = chain_model(links, false);

    // A random configuration on the constraints, with velocities projected onto C' = 0.
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    physim::VectorXd y(rods.layout.size());
    physim::ParticleView p(rods.layout, y);
    p.x.col(0).setZero();
    for (Index i = 1; i <= links; ++i) {
      const physim::Vec3 direction =
          straight ? physim::Vec3::UnitX() : physim::Vec3(normal(rng), normal(rng), normal(rng)).normalized();
      p.x.col(i) = p.x.col(i - 1) + 0.02 * direction;
      p.v.col(i) = physim::Vec3(normal(rng), normal(rng), normal(rng));
    }
    p.v.col(0).setZero();
    physim::dynamics::Workspace ws(rods, 1);
    if (!ws.constraints->project(p.x, p.v, 1e-12, 5).is_ok()) return 1;

    physim::VectorXd dydt(y.size());
    physim::dynamics::Workspace spring_ws(springs, 1);
    const double spring_eval = median_seconds(repeats, [&] {
      (void)physim::dynamics::eval_derivative(springs, 0.0, y, dydt, spring_ws);
    });
    const double physim_eval = median_seconds(repeats, [&] {
      (void)physim::dynamics::eval_derivative(rods, 0.0, y, dydt, ws);
    });
    const double physim_solve = median_seconds(repeats, [&] {
      physim::dynamics::accumulate_forces(rods, 0.0, y, ws);
      (void)physim::dynamics::add_constraint_forces(rods, y, ws);
    });
    const physim::VectorXd lambda = ws.constraints->multipliers();

    // The same J W J^T and right-hand side for the baselines, assembled here.
    const physim::constraints::RowValues& rows = ws.constraints->rows();
    const Index m = links;
    std::vector<physim::Triplet> entries;
    for (Index r = 0; r < m; ++r) {
      for (Index s = std::max<Index>(0, r - 1); s <= std::min(m - 1, r + 1); ++s) {
        // Rows r and s share particle max(r, s) (row k joins beads k and k + 1).
        double value = 0.0;
        if (s == r) {
          value = rods.particles.inv_mass[static_cast<size_t>(r + 1)] * rows.jb.col(r).squaredNorm() +
                  rods.particles.inv_mass[static_cast<size_t>(r)] * rows.ja.col(r).squaredNorm();
        } else {
          const Index shared = std::max(r, s);
          const auto jr = shared == r + 1 ? rows.jb.col(r) : rows.ja.col(r);
          const auto js = shared == s + 1 ? rows.jb.col(s) : rows.ja.col(s);
          value = rods.particles.inv_mass[static_cast<size_t>(shared)] * jr.dot(js);
        }
        entries.emplace_back(r, s, value);
      }
    }
    physim::SparseMatrix a(m, m);
    a.setFromTriplets(entries.begin(), entries.end());
    const physim::VectorXd rhs = a * lambda;  // the system physim solved

    int cg_iterations = 0;
    physim::VectorXd x(m);
    const double cg = median_seconds(repeats, [&] {
      Eigen::ConjugateGradient<physim::SparseMatrix, Eigen::Lower | Eigen::Upper> solver;
      solver.setTolerance(1e-12);
      solver.setMaxIterations(100000);
      solver.compute(a);
      x = solver.solve(rhs);
      cg_iterations = static_cast<int>(solver.iterations());
    });
    const double cg_error = (x - lambda).norm() / lambda.norm();
    const Eigen::MatrixXd dense = Eigen::MatrixXd(a);
    const double dense_ldlt = median_seconds(std::max(3, repeats / 10), [&] { x = dense.ldlt().solve(rhs); });

    std::printf(
        "{\"benchmark\": \"constraint_chain\", \"shape\": \"%s\", \"links\": %ld, \"repeats\": %d, \"spring_eval_us\": %.4g, "
        "\"physim_eval_us\": %.4g, \"physim_solve_us\": %.4g, \"solve_us_per_link\": %.4g, "
        "\"cg_solve_us\": %.4g, \"cg_iterations\": %d, \"cg_relative_error\": %.3g, \"dense_ldlt_us\": %.4g, "
        "\"eval_over_spring_eval\": %.3g, \"cg_over_physim_solve\": %.3g, \"dense_over_physim_solve\": %.3g}\n",
        straight ? "straight" : "random", static_cast<long>(links), repeats, 1e6 * spring_eval, 1e6 * physim_eval, 1e6 * physim_solve,
        1e6 * physim_solve / static_cast<double>(links), 1e6 * cg, cg_iterations, cg_error, 1e6 * dense_ldlt,
        physim_eval / spring_eval, cg / physim_solve, dense_ldlt / physim_solve);
  }
  }
  return 0;
}
