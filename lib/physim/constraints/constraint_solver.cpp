#include "physim/constraints/constraint_solver.hpp"

#include <algorithm>
#include <cmath>

#include "physim/constraints/circle_constraint.hpp"
#include "physim/constraints/distance_constraint.hpp"
#include "physim/constraints/joint_kinds.hpp"
#include "physim/constraints/pin_constraint.hpp"
#include "physim/constraints/plane_constraint.hpp"
#include "physim/core/assert.hpp"

namespace physim::constraints {

namespace {

/// Regularisation of every row during the rank analysis only, relative to the
/// row's diagonal: it keeps an exactly dependent row's pivot from being an
/// exact zero (where the factorisation would stop) and is 1e5 times below
/// kRedundantPivot, so it cannot hide a pivot that is really small.
constexpr double kAnalysisShift = 1.0e-14;

}  // namespace

ConstraintSolver::ConstraintSolver(const ConstraintSet& set, const std::vector<double>& inv_mass,
                                   BodyMasses bodies)
    : set_(set),
      inv_mass_(inv_mass),
      particle_count_(static_cast<int>(inv_mass.size())),
      bodies_(std::move(bodies)),
      inv_inertia_world_(bodies_.inv_inertia.size(), Eigen::Matrix3d::Zero()) {
  inv_mass_.insert(inv_mass_.end(), bodies_.inv_mass.begin(), bodies_.inv_mass.end());
  // Rows, kind by kind: pins, distances, circles, planes, joints.
  append_pin_rows(set.pins, particle_count_, topology_);
  append_distance_rows(set.distances, particle_count_, topology_);
  append_circle_rows(set.circles, topology_);
  append_plane_rows(set.planes, topology_);
  append_joint_rows(set.joints, particle_count_, topology_);
  const Index m = topology_.size();
  PHYSIM_DEMAND(m == set.row_count());
  rows_.resize(m);
  regularisation_.assign(static_cast<size_t>(m), 0.0);
  for (VectorXd* buffer : {&rhs_, &lambda_, &permuted_, &solution_}) buffer->setZero(m);
  delta_.setZero(3, static_cast<Index>(inv_mass.size()));

  // The rows touching each moving particle: A_ij != 0 only when rows i and j share one.
  std::vector<std::vector<std::pair<int, bool>>> touching(inv_mass_.size());
  for (Index r = 0; r < m; ++r) {
    const auto u = static_cast<size_t>(r);
    const int a = topology_.a[u];
    const int b = topology_.b[u];
    if (inv_mass_[static_cast<size_t>(a)] > 0.0) touching[static_cast<size_t>(a)].push_back({static_cast<int>(r), false});
    if (b >= 0 && inv_mass_[static_cast<size_t>(b)] > 0.0) {
      touching[static_cast<size_t>(b)].push_back({static_cast<int>(r), true});
    }
  }

  // Fill-reducing order (AMD) from the full symmetric pattern, every diagonal included.
  std::vector<Triplet> pattern;
  for (Index r = 0; r < m; ++r) pattern.emplace_back(r, r, 1.0);
  for (const auto& rows : touching) {
    for (const auto& [i, bi] : rows) {
      for (const auto& [j, bj] : rows) {
        if (i != j) pattern.emplace_back(i, j, 1.0);
      }
    }
  }
  SparseMatrix full(m, m);
  full.setFromTriplets(pattern.begin(), pattern.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> elimination;
  Eigen::AMDOrdering<int>()(full, elimination);  // k-th eliminated row = elimination.indices()[k]
  order_.assign(static_cast<size_t>(m), 0);
  for (Index k = 0; k < m; ++k) order_[static_cast<size_t>(elimination.indices()[k])] = k;

  // The upper triangle in that order, and where each contribution lands.
  std::vector<Triplet> upper;
  for (const Triplet& t : pattern) {
    const Index p = order_[static_cast<size_t>(t.row())];
    const Index q = order_[static_cast<size_t>(t.col())];
    if (p <= q) upper.emplace_back(p, q, 1.0);
  }
  upper_.resize(m, m);
  upper_.setFromTriplets(upper.begin(), upper.end());
  upper_.makeCompressed();
  auto slot_of = [this](Index row, Index col) {
    const Index p = std::min(order_[static_cast<size_t>(row)], order_[static_cast<size_t>(col)]);
    const Index q = std::max(order_[static_cast<size_t>(row)], order_[static_cast<size_t>(col)]);
    const int* inner = upper_.innerIndexPtr();
    const int* found = std::lower_bound(inner + upper_.outerIndexPtr()[q], inner + upper_.outerIndexPtr()[q + 1],
                                        static_cast<int>(p));
    PHYSIM_DEMAND(found != inner + upper_.outerIndexPtr()[q + 1] && *found == p);
    return static_cast<Index>(found - inner);
  };
  diagonal_slot_.resize(static_cast<size_t>(m));
  for (Index r = 0; r < m; ++r) diagonal_slot_[static_cast<size_t>(r)] = slot_of(r, r);
  for (std::size_t p = 0; p < touching.size(); ++p) {
    for (const auto& [i, bi] : touching[p]) {
      for (const auto& [j, bj] : touching[p]) {
        if (order_[static_cast<size_t>(i)] > order_[static_cast<size_t>(j)]) continue;
        contributions_.push_back({slot_of(i, j), i, j, static_cast<int>(p), bi, bj});
      }
    }
  }

  // Symbolic factorisation, once.
  ldlt_.analyse(upper_);
  ++symbolic_analyses_;
}

void ConstraintSolver::evaluate_rows(const KinematicView& s) {
  if (s.bodies != nullptr) {
    for (std::size_t k = 0; k < inv_inertia_world_.size(); ++k) {
      const Eigen::Matrix3d& r = (*s.bodies->rotation)[k];
      inv_inertia_world_[k] = r * bodies_.inv_inertia[k] * r.transpose();
    }
  }
  Index first = 0;
  evaluate_pins(set_.pins, first, s, rows_);
  first += 3 * set_.pins.size();
  evaluate_distances(set_.distances, first, s, rows_);
  first += set_.distances.size();
  evaluate_circles(set_.circles, first, s, rows_);
  first += 2 * set_.circles.size();
  evaluate_planes(set_.planes, first, s, rows_);
  first += set_.planes.size();
  if (set_.joints.size() > 0) evaluate_joints(set_.joints, first, s, rows_);
}

double ConstraintSolver::weighted_product(int end, int row_i, bool b_i, int row_j, bool b_j) const {
  const auto ji = b_i ? rows_.jb.col(row_i) : rows_.ja.col(row_i);
  const auto jj = b_j ? rows_.jb.col(row_j) : rows_.ja.col(row_j);
  double value = inv_mass_[static_cast<size_t>(end)] * ji.dot(jj);
  if (is_body(end)) {
    const auto ri = b_i ? rows_.rb.col(row_i) : rows_.ra.col(row_i);
    const auto rj = b_j ? rows_.rb.col(row_j) : rows_.ra.col(row_j);
    value += ri.dot(inv_inertia_world_[static_cast<size_t>(end - particle_count_)] * rj);
  }
  return value;
}

bool ConstraintSolver::assemble_and_factorise() {
  double* values = upper_.valuePtr();
  std::fill(values, values + upper_.nonZeros(), 0.0);
  for (const Contribution& c : contributions_) {
    values[c.slot] += weighted_product(c.particle, c.row_i, c.b_i, c.row_j, c.b_j);
  }
  for (std::size_t r = 0; r < regularisation_.size(); ++r) values[diagonal_slot_[r]] += regularisation_[r];
  ldlt_.factorise(upper_);
  return ldlt_.info() == Eigen::Success;
}

void ConstraintSolver::solve(const VectorXd& rhs, VectorXd& z) {
  const Index m = rhs.size();
  for (Index r = 0; r < m; ++r) permuted_[order_[static_cast<size_t>(r)]] = rhs[r];
  ldlt_._solve_impl(permuted_, solution_);
  for (Index r = 0; r < m; ++r) z[r] = solution_[order_[static_cast<size_t>(r)]];
}

void ConstraintSolver::accumulate_transpose(const VectorXd& z, Matrix3Xd& out, bool weighted) const {
  for (Index r = 0; r < z.size(); ++r) {
    const auto u = static_cast<size_t>(r);
    const int a = topology_.a[u];
    const int b = topology_.b[u];
    const double wa = weighted ? inv_mass_[static_cast<size_t>(a)] : 1.0;
    if (!is_body(a)) out.col(a) += (wa * z[r]) * rows_.ja.col(r);
    if (b >= 0 && !is_body(b)) {
      const double wb = weighted ? inv_mass_[static_cast<size_t>(b)] : 1.0;
      out.col(b) += (wb * z[r]) * rows_.jb.col(r);
    }
  }
}

void ConstraintSolver::analyse(const KinematicView& s) {
  evaluate_rows(s);
  const Index m = topology_.size();

  // The unregularised diagonal, and a scale for rows that have none.
  std::fill(regularisation_.begin(), regularisation_.end(), 0.0);
  assemble_and_factorise();
  std::vector<double> diagonal(static_cast<size_t>(m));
  double sum = 0.0;
  Index positive = 0;
  for (Index r = 0; r < m; ++r) {
    diagonal[static_cast<size_t>(r)] = upper_.valuePtr()[diagonal_slot_[static_cast<size_t>(r)]];
    if (diagonal[static_cast<size_t>(r)] > 0.0) {
      sum += diagonal[static_cast<size_t>(r)];
      ++positive;
    }
  }
  const double scale = positive > 0 ? sum / static_cast<double>(positive) : 1.0;

  // Factorise with a tiny shift and read the pivots: a vanishing pivot is a
  // row that depends on the rows eliminated before it.
  for (Index r = 0; r < m; ++r) {
    const double d = diagonal[static_cast<size_t>(r)];
    regularisation_[static_cast<size_t>(r)] = kAnalysisShift * (d > 0.0 ? d : scale);
  }
  const bool factored = assemble_and_factorise();
  const VectorXd pivots = ldlt_.vectorD();
  std::vector<bool> redundant_row(static_cast<size_t>(m), false);
  for (Index r = 0; r < m; ++r) {
    const double d = diagonal[static_cast<size_t>(r)];
    const double pivot = factored ? pivots[order_[static_cast<size_t>(r)]] : 0.0;
    redundant_row[static_cast<size_t>(r)] = !(d > 0.0) || !(pivot > kRedundantPivot * d);
  }

  // Regularise the redundant rows only, and name their constraints.
  redundant_.clear();
  for (Index r = 0; r < m; ++r) {
    const auto u = static_cast<size_t>(r);
    const double d = diagonal[u];
    regularisation_[u] = redundant_row[u] ? kRegularisation * (d > 0.0 ? d : scale) : 0.0;
    if (!redundant_row[u]) continue;
    const int source = topology_.source[u];
    const bool fixed_only = !(d > 0.0);
    auto it = std::find_if(redundant_.begin(), redundant_.end(),
                           [source](const RedundantConstraint& c) { return c.source == source; });
    if (it == redundant_.end()) {
      redundant_.push_back({source, fixed_only});
    } else {
      it->fixed_only = it->fixed_only && fixed_only;
    }
  }
  std::sort(redundant_.begin(), redundant_.end(),
            [](const RedundantConstraint& l, const RedundantConstraint& r) { return l.source < r.source; });
  analysed_ = true;
}

Status ConstraintSolver::add_constraint_forces(const KinematicView& s, Matrix3Xd& force, Matrix3Xd* body_force,
                                               Matrix3Xd* body_torque) {
  PHYSIM_DEMAND(bodies_.inv_mass.empty() || (s.bodies != nullptr && body_force != nullptr && body_torque != nullptr));
  if (!analysed_) analyse(s);
  evaluate_rows(s);
  if (!assemble_and_factorise()) {
    return Status::fatal("the constraint matrix J W J^T became singular: the constraints lost independence "
                         "(a rod folded onto another, or a bead reached its wire's centre)");
  }

  // rhs = -J'q' - J W Q - k_s C - k_d C'.
  const double ks = set_.feedback.stiffness;
  const double kd = set_.feedback.damping;
  for (Index r = 0; r < rhs_.size(); ++r) {
    const auto u = static_cast<size_t>(r);
    const int a = topology_.a[u];
    const int b = topology_.b[u];
    // J W Q: for a body end, (n / M) . F + (r x n) . I_world^-1 (tau - omega x L), its
    // unconstrained acceleration (omega' = I_world^-1 (tau - omega x L) since L' = tau).
    auto jwq_of = [&](int end, bool side_b) {
      const auto j = side_b ? rows_.jb.col(r) : rows_.ja.col(r);
      if (!is_body(end)) return inv_mass_[static_cast<size_t>(end)] * j.dot(force.col(end));
      const int k = end - particle_count_;
      const auto rn = side_b ? rows_.rb.col(r) : rows_.ra.col(r);
      const Vec3 omega = s.bodies->omega.col(k);
      const Vec3 free_torque = body_torque->col(k) - omega.cross(Vec3(s.bodies->L.col(k)));
      return inv_mass_[static_cast<size_t>(end)] * j.dot(body_force->col(k)) +
             rn.dot(inv_inertia_world_[static_cast<size_t>(k)] * free_torque);
    };
    double jwq = jwq_of(a, false);
    if (b >= 0) jwq += jwq_of(b, true);
    rhs_[r] = -rows_.jdot_qdot[r] - jwq - ks * rows_.c[r] - kd * rows_.c_dot[r];
  }
  solve(rhs_, lambda_);
  if (!lambda_.allFinite()) return Status::fatal("the constraint multipliers are not finite");
  accumulate_transpose(lambda_, force, false);
  // Body ends: force J_v^T lambda on P' and torque (r x n) lambda on L'.
  if (!bodies_.inv_mass.empty()) {
    for (Index r = 0; r < lambda_.size(); ++r) {
      const auto u = static_cast<size_t>(r);
      for (const bool side_b : {false, true}) {
        const int end = side_b ? topology_.b[u] : topology_.a[u];
        if (end < 0 || !is_body(end)) continue;
        const int k = end - particle_count_;
        body_force->col(k) += lambda_[r] * (side_b ? rows_.jb.col(r) : rows_.ja.col(r));
        body_torque->col(k) += lambda_[r] * (side_b ? rows_.rb.col(r) : rows_.ra.col(r));
      }
    }
  }
  return Status::ok();
}

Violation ConstraintSolver::violation(const KinematicView& s) {
  evaluate_rows(s);
  Violation v;
  if (rows_.c.size() > 0) {
    v.position = rows_.c.cwiseAbs().maxCoeff();
    v.velocity = rows_.c_dot.cwiseAbs().maxCoeff();
  }
  return v;
}

Status ConstraintSolver::project(Points x, Points v, double tolerance, int max_iterations) {
  if (set_.has_body_ends()) return Status::fatal("constraint projection does not handle rigid-body attachments");
  const KinematicView s{ConstPoints(x.data(), 3, x.cols()), ConstPoints(v.data(), 3, v.cols())};
  if (!analysed_) analyse(s);

  // Positions: Gauss-Newton steps dx = -W J^T (J W J^T)^-1 C.
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    evaluate_rows(s);
    if (rows_.c.cwiseAbs().maxCoeff() <= tolerance) break;
    if (!assemble_and_factorise()) return Status::fatal("projection: the constraint matrix J W J^T is singular");
    solve(rows_.c, lambda_);
    delta_.setZero();
    accumulate_transpose(lambda_, delta_, true);
    x -= delta_;
  }

  // Velocities: dv = -W J^T (J W J^T)^-1 J v at the projected positions.
  evaluate_rows(s);
  if (!assemble_and_factorise()) return Status::fatal("projection: the constraint matrix J W J^T is singular");
  solve(rows_.c_dot, lambda_);
  delta_.setZero();
  accumulate_transpose(lambda_, delta_, true);
  v -= delta_;
  if (!x.allFinite() || !v.allFinite()) return Status::fatal("projection produced a non-finite state");
  return Status::ok();
}

std::string describe_redundancy(const ConstraintSet& set, const std::vector<RedundantConstraint>& redundant) {
  std::string out;
  for (const RedundantConstraint& c : redundant) {
    if (!out.empty()) out += ", ";
    out += set.labels[static_cast<size_t>(c.source)];
    if (c.fixed_only) out += " (acts on fixed particles only)";
  }
  return out;
}

std::string redundancy_warning(const ConstraintSet& set, const std::vector<double>& inv_mass,
                               const KinematicView& s) {
  // Body ends need the bodies' masses and kinematics, which the caller does not pass here.
  if (set.empty() || set.has_body_ends()) return "";
  ConstraintSolver solver(set, inv_mass);
  solver.analyse(s);
  if (solver.redundant().empty()) return "";
  return "redundant constraints: " + describe_redundancy(set, solver.redundant()) +
         " are linear combinations of the other constraints at t = 0, so J W J^T is singular; physim regularises "
         "their rows, which leaves the constraint forces those of the other constraints; remove them to "
         "silence this warning";
}

}  // namespace physim::constraints
