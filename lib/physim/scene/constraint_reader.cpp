#include "physim/scene/constraint_reader.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "physim/core/format.hpp"
#include "physim/integrators/registry.hpp"
#include "physim/scene/rigid_body_reader.hpp"
#include "physim/scene/typed_item.hpp"

namespace physim::scene {

std::string format_vec3(const Vec3& v) {
  std::string out = "[";
  for (int i = 0; i < 3; ++i) {
    if (i > 0) out += ", ";
    out += format_number(v[i], 9);
  }
  out += "]";
  return out;
}

namespace {

/// Reads one constraint item; the checks that need positions run only when
/// every particle involved has one.
class ConstraintItemReader {
 public:
  ConstraintItemReader(DiagnosticSink& sink, MapReader& r, const ParticleResolver& resolve,
                       const std::vector<bool>& position_ok, const SceneDesc& desc, const BodyIndex& bodies)
      : sink_(sink), r_(r), resolve_(resolve), position_ok_(position_ok), desc_(desc), bodies_(bodies) {}

  bool pin(ConstraintDesc& c);
  bool distance(ConstraintDesc& c);
  bool circle(ConstraintDesc& c);
  bool plane(ConstraintDesc& c);

 private:
  struct End;
  /// A pin with `to`: a ball joint C = p_a - p_b.
  bool joint(ConstraintDesc& c, const End& a, bool a_ok);
  /// A constraint end: a particle, or the body-frame point `anchor` of a rigid
  /// body given as {body: NAME, anchor: [x, y, z]} (the springs' reader).
  struct End {
    int particle = -1;
    int body = -1;
    Vec3 anchor = Vec3::Zero();
  };
  bool end_of(const YAML::Node& node, const YAML::Mark& mark, const std::string& path, End& e) const {
    if (node.IsMap()) {
      e.body = read_body_end(sink_, node, path, desc_, bodies_, e.anchor);
      return e.body >= 0;
    }
    e.particle = resolve_(node, mark, path);
    return e.particle >= 0;
  }
  /// The end given by `key`; false when absent or reported.
  bool end_at(std::string_view key, End& e) const {
    const Field* f = r_.find(key);
    return f != nullptr && end_of(f->value, f->mark(), r_.path_of(key), e);
  }
  const RigidBodyDesc& body(int k) const { return desc_.rigid_bodies[static_cast<size_t>(k)]; }
  bool placed(const End& e) const {
    return e.body >= 0 ? bodies_.position_ok[static_cast<size_t>(e.body)] : placed(e.particle);
  }
  Vec3 position(const End& e) const {
    return e.body >= 0 ? initial_world_point(body(e.body), e.anchor) : p(e.particle).position;
  }
  /// A body point moves with v + omega x (R anchor) (omega in the world frame).
  Vec3 velocity(const End& e) const {
    if (e.body < 0) return p(e.particle).velocity;
    const RigidBodyDesc& b = body(e.body);
    return b.velocity + b.angular_velocity.cross(initial_world_point(b, e.anchor) - b.position);
  }
  std::string label(const End& e) const {
    return e.body >= 0 ? "the point " + format_vec3(e.anchor) + " of rigid body '" + body(e.body).name + "'"
                       : "'" + p(e.particle).name + "'";
  }
  /// Reports a pinned body point that starts moving.
  bool velocity_consistent_vector(const Vec3& v, const std::string& what) {
    if (v.norm() <= kStartTolerance * std::max(1.0, v.norm())) return true;
    sink_.error(r_.mark(), r_.path(),
                "the initial velocity breaks the pin: " + what + " starts moving at " + format_vec3(v) + " m/s",
                "give the body a `velocity` and `angular_velocity` that leave the pinned point at rest, "
                "v = -omega x (R anchor)");
    return false;
  }
  /// The particle named by `key`, or -1 (reported or absent).
  int particle(std::string_view key) const {
    const Field* f = r_.find(key);
    if (f == nullptr) return -1;
    return resolve_(f->value, f->mark(), r_.path_of(key));
  }
  /// A required, nonzero direction, normalised; false after reporting.
  bool direction(std::string_view key, Vec3& out) {
    if (r_.find(key) == nullptr || !r_.vec3(key, out)) return false;
    const double norm = out.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      sink_.error(r_.find(key)->mark(), r_.path_of(key), "must not be the zero vector",
                  "give the direction, e.g. `" + std::string(key) + ": [0, 0, 1]` (it is normalised)");
      return false;
    }
    out /= norm;
    return true;
  }
  bool placed(int i) const { return i >= 0 && position_ok_[static_cast<size_t>(i)]; }
  const ParticleDesc& p(int i) const { return desc_.particles[static_cast<size_t>(i)]; }
  /// Reports a constraint whose particles are all fixed: it could do nothing.
  bool movable(int a, int b) {
    if (!p(a).fixed || (b >= 0 && !p(b).fixed)) return true;
    sink_.error(r_.mark(), r_.path(),
                std::string(b >= 0 ? "both particles" : "particle '" + p(a).name + "'") +
                    " of this constraint " + (b >= 0 ? "are" : "is") + " fixed: it constrains nothing",
                "remove the constraint, or `fixed: true` from the particle");
    return false;
  }
  /// Reports |C'| above tolerance for a row with gradient `grad` and velocity `v`.
  bool velocity_consistent(const Vec3& grad, const Vec3& v, const std::string& along) {
    const double rate = grad.dot(v);
    if (std::abs(rate) <= kStartTolerance * std::max(1.0, v.norm())) return true;
    sink_.error(r_.mark(), r_.path(),
                "the initial velocity breaks the constraint: it has a component of " + format_number(rate) +
                    " m/s " + along,
                "remove that component from the particle's `velocity`");
    return false;
  }

  DiagnosticSink& sink_;
  MapReader& r_;
  const ParticleResolver& resolve_;
  const std::vector<bool>& position_ok_;
  const SceneDesc& desc_;
  const BodyIndex& bodies_;
};

bool ConstraintItemReader::pin(ConstraintDesc& c) {
  End e;
  const bool end_ok = end_at("particle", e);
  c.particle = e.particle;
  c.body = e.body;
  c.anchor = e.anchor;
  const bool point_given = r_.find("point") != nullptr;
  if (r_.find("to") != nullptr) return joint(c, e, end_ok);
  if (!r_.vec3("point", c.point) || !end_ok) return false;
  if (e.body < 0 && !movable(c.particle, -1)) return false;
  if (!placed(e)) return false;
  // A pinned body point must start at rest (a particle's velocity is left to the feedback, as before).
  if (e.body >= 0 && !velocity_consistent_vector(velocity(e), label(e))) return false;
  const Vec3 x = position(e);
  if (!point_given) {
    c.point = x;
    return true;
  }
  const double gap = (x - c.point).norm();
  if (gap > kStartTolerance * std::max(1.0, c.point.norm())) {
    sink_.error(r_.find("point")->mark(), r_.path_of("point"),
                (e.body >= 0 ? label(e) : "particle " + label(e)) + " starts " + format_number(gap) +
                    " m away from the pin's point",
                "omit `point` to pin the " + std::string(e.body >= 0 ? "body point" : "particle") +
                    " where it starts, or move it to " + format_vec3(c.point));
    return false;
  }
  return true;
}

bool ConstraintItemReader::joint(ConstraintDesc& c, const End& a, bool a_ok) {
  const Field* to = r_.find("to");
  if (r_.find("point") != nullptr) {
    sink_.error(to->mark(), r_.path_of("to"), "give either `point` (a world point) or `to` (a second end), not both",
                "e.g. `{type: pin, particle: {body: a, anchor: [0, 0, 0.5]}, to: {body: b, anchor: [0, 0, -0.5]}}`");
    return false;
  }
  End b;
  if (!end_of(to->value, to->mark(), r_.path_of("to"), b) || !a_ok) return false;
  if (a.body < 0 && b.body < 0 && a.particle == b.particle) {
    sink_.error(to->mark(), r_.path_of("to"), "the pin joins particle '" + p(a.particle).name + "' to itself",
                "`to` names a different particle or a rigid-body point");
    return false;
  }
  if (a.body >= 0 && a.body == b.body) {
    sink_.error(to->mark(), r_.path_of("to"), "the pin joins rigid body '" + body(a.body).name + "' to itself",
                "a joint holds points of two different bodies (or a body and a particle) together");
    return false;
  }
  c.other = b.particle;
  c.other_body = b.body;
  c.other_anchor = b.anchor;
  if (a.body < 0 && b.body < 0 && !movable(a.particle, b.particle)) return false;
  if (!placed(a) || !placed(b)) return false;
  const Vec3 gap = position(a) - position(b);
  if (gap.norm() > kStartTolerance * std::max(1.0, position(b).norm())) {
    sink_.error(to->mark(), r_.path_of("to"),
                "the two ends of the joint start " + format_number(gap.norm()) + " m apart: " + label(a) + " is at " +
                    format_vec3(position(a)) + ", " + label(b) + " at " + format_vec3(position(b)),
                "place the bodies so that the two points coincide, or use a `distance` constraint");
    return false;
  }
  return velocity_consistent_vector(velocity(a) - velocity(b), "the relative velocity of its ends");
}

bool ConstraintItemReader::distance(ConstraintDesc& c) {
  const Field* between = r_.find("between");
  const bool has_particle = r_.find("particle") != nullptr;
  const bool has_point = r_.find("point") != nullptr;
  const bool length_given = r_.find("length") != nullptr;
  bool ok = r_.number("length", Bound::kPositive, c.length);
  ok = r_.vec3("point", c.point) && ok;

  // The two ends: two particles or body points, or one and a fixed point.
  if (between != nullptr && (has_particle || has_point)) {
    sink_.error(between->mark(), r_.path_of("between"),
                "give either `between` (two particles) or `particle` and `point`, not both",
                "e.g. `{type: distance, between: [a, b]}` or `{type: distance, particle: a, point: [0, 0, 1]}`");
    return false;
  }
  End ends[2];
  bool fixed_end = false;
  if (between != nullptr) {
    const std::string between_path = r_.path_of("between");
    if (!between->value.IsSequence() || between->value.size() != 2) {
      const std::string got = between->value.IsSequence() ? "a list of " + std::to_string(between->value.size())
                                                          : describe(between->value);
      sink_.error(between->mark(), between_path, "expected a list of 2 particles, got " + got,
                  "e.g. `between: [a, b]` with names, or `between: [0, 1]` with indices");
      return false;
    }
    bool ends_ok = true;
    for (int j = 0; j < 2; ++j) {
      const YAML::Node node = between->value[j];
      const YAML::Mark mark = classify(node) == ValueKind::kNull ? between->mark() : node.Mark();
      ends_ok = end_of(node, mark, indexed(between_path, static_cast<std::size_t>(j)), ends[j]) && ends_ok;
    }
    if (!ends_ok) return false;
    if (ends[0].body < 0 && ends[1].body < 0 && ends[0].particle == ends[1].particle) {
      sink_.error(between->mark(), between_path,
                  "distance constraint joins particle '" + p(ends[0].particle).name + "' to itself",
                  "a distance constraint joins two different particles, or a particle and a `point`");
      return false;
    }
    if (ends[0].body >= 0 && ends[0].body == ends[1].body) {
      sink_.error(between->mark(), between_path,
                  "distance constraint joins rigid body '" + body(ends[0].body).name + "' to itself",
                  "two points of one rigid body are always the same distance apart: join it to a particle, a "
                  "`point` or another body");
      return false;
    }
  } else if (has_particle && has_point) {
    if (!end_at("particle", ends[0])) return false;
    fixed_end = true;
  } else {
    sink_.error(r_.mark(), r_.path(),
                has_particle ? "a distance constraint with `particle` needs the fixed end `point`"
                : has_point  ? "a distance constraint with `point` needs the `particle` it holds"
                             : "a distance constraint needs `between: [a, b]`, or `particle` and `point`",
                "e.g. `{type: distance, between: [a, b]}` or `{type: distance, particle: a, point: [0, 0, 1]}`");
    return false;
  }
  c.particle = ends[0].particle;
  c.body = ends[0].body;
  c.anchor = ends[0].anchor;
  c.other = fixed_end ? -1 : ends[1].particle;
  c.other_body = fixed_end ? -1 : ends[1].body;
  c.other_anchor = ends[1].anchor;
  if (!ok) return false;
  if (c.body < 0 && (fixed_end || c.other_body < 0) && !movable(c.particle, c.other)) return false;
  if (!placed(ends[0]) || (!fixed_end && !placed(ends[1]))) return false;

  // Length: the initial distance by default; a given one must be the initial distance.
  const Vec3 far = fixed_end ? c.point : position(ends[1]);
  const Vec3 d = position(ends[0]) - far;
  const double initial = d.norm();
  const std::string names = "the ends " + label(ends[0]) + " and " + (fixed_end ? "the point" : label(ends[1]));
  if (!length_given) {
    if (!(initial > 0.0)) {
      sink_.error(r_.mark(), r_.path(), names + " start at the same position and no length is given",
                  "give `length` in m, or move an end");
      return false;
    }
    c.length = initial;
  } else if (std::abs(initial - c.length) > kStartTolerance * c.length) {
    sink_.error(r_.find("length")->mark(), r_.path_of("length"),
                names + " start " + format_number(initial, 9) + " m apart, not length = " +
                    format_number(c.length, 9) + " m",
                "omit `length` to use the initial distance, or move an end");
    return false;
  }
  const Vec3 v = velocity(ends[0]) - (fixed_end ? Vec3::Zero() : velocity(ends[1]));
  return velocity_consistent(d / c.length, v, "along the rod (relative velocity of its ends)");
}

bool ConstraintItemReader::circle(ConstraintDesc& c) {
  c.particle = particle("particle");
  bool ok = r_.find("center") != nullptr && r_.vec3("center", c.center);
  ok = direction("axis", c.direction) && ok;
  ok = r_.find("radius") != nullptr && r_.number("radius", Bound::kPositive, c.radius) && ok;
  if (!ok || c.particle < 0 || !movable(c.particle, -1) || !placed(c.particle)) return false;

  // The bead must start on the wire.
  const Vec3 r = p(c.particle).position - c.center;
  const double off_plane = c.direction.dot(r);
  const Vec3 in_plane = r - off_plane * c.direction;
  const double off_radius = in_plane.norm() - c.radius;
  if (std::abs(off_plane) > kStartTolerance * c.radius || std::abs(off_radius) > kStartTolerance * c.radius) {
    const std::string nearest = in_plane.norm() > 0.0
                                    ? "move it to the nearest point of the wire, " +
                                          format_vec3(c.center + c.radius * in_plane.normalized())
                                    : "move it onto the wire (it starts on the axis)";
    sink_.error(r_.mark(), r_.path(),
                "particle '" + p(c.particle).name + "' does not start on the circle: it is " +
                    format_number(off_plane) + " m off the wire's plane and " + format_number(off_radius) +
                    " m off its radius",
                nearest);
    return false;
  }
  const Vec3& v = p(c.particle).velocity;
  return velocity_consistent(c.direction, v, "along the wire's axis") &&
         velocity_consistent(r / c.radius, v, "towards or away from the wire's centre");
}

bool ConstraintItemReader::plane(ConstraintDesc& c) {
  c.particle = particle("particle");
  bool ok = r_.find("point") != nullptr && r_.vec3("point", c.point);
  ok = direction("normal", c.direction) && ok;
  if (!ok || c.particle < 0 || !movable(c.particle, -1) || !placed(c.particle)) return false;
  const Vec3 r = p(c.particle).position - c.point;
  const double gap = c.direction.dot(r);
  if (std::abs(gap) > kStartTolerance * std::max(1.0, r.norm())) {
    sink_.error(r_.mark(), r_.path(),
                "particle '" + p(c.particle).name + "' starts " + format_number(gap) + " m off the plane",
                "move it to " + format_vec3(p(c.particle).position - gap * c.direction) + " on the plane");
    return false;
  }
  return velocity_consistent(c.direction, p(c.particle).velocity, "along the plane's normal");
}

}  // namespace

void read_constraint_solver_keys(DiagnosticSink& sink, MapReader& solver, SolverDesc& out) {
  solver.boolean("constraint_projection", out.constraint_projection);
  const Field* feedback = solver.find("constraint_feedback");
  if (feedback == nullptr) return;
  const std::string path = solver.path_of("constraint_feedback");
  if (!feedback->value.IsMap()) {
    report_shape(sink, *feedback, path, "a mapping", *kSolverKeys.find("constraint_feedback"));
    return;
  }
  MapReader r(sink, feedback->value, path, kFeedbackKeys);
  r.number("stiffness", Bound::kNonNegative, out.constraint_stiffness);
  r.number("damping", Bound::kNonNegative, out.constraint_damping);
}

void read_constraints(DiagnosticSink& sink, const Field& field, const std::string& path,
                      const ParticleResolver& resolve, const std::vector<bool>& position_ok,
                      SceneDesc& desc, const BodyIndex& bodies) {
  if (!field.value.IsSequence()) {
    report_shape(sink, field, path, "a list of constraints", *kSceneKeys.find("constraints"));
    return;
  }
  const YAML::Node& list = field.value;
  const TypedList constraint_list{"constraint", "a constraint", "e.g. `- {type: pin, particle: a}`",
                                  {std::begin(kConstraintTypes), std::end(kConstraintTypes)}, constraint_keys};
  std::map<int, std::size_t> pin_of_particle;

  for (std::size_t k = 0; k < list.size(); ++k) {
    std::string type;
    std::optional<MapReader> item_reader = read_typed_item(sink, list[k], indexed(path, k), constraint_list, type);
    if (!item_reader) continue;
    MapReader& r = *item_reader;

    ConstraintItemReader reader(sink, r, resolve, position_ok, desc, bodies);
    ConstraintDesc c;
    bool ok = false;
    if (type == "pin") {
      c.type = ConstraintType::kPin;
      ok = reader.pin(c);
      // One pin per particle: a second adds only redundant rows.
      if (c.particle >= 0 && r.find("particle") != nullptr && r.find("to") == nullptr) {
        const auto [it, inserted] = pin_of_particle.emplace(c.particle, k);
        if (!inserted) {
          sink.error(r.find("particle")->mark(), r.path_of("particle"),
                     "particle '" + desc.particles[static_cast<size_t>(c.particle)].name +
                         "' is already pinned by " + indexed(path, it->second),
                     "remove one of the two pins");
          ok = false;
        }
      }
    } else if (type == "distance") {
      c.type = ConstraintType::kDistance;
      ok = reader.distance(c);
    } else if (type == "circle") {
      c.type = ConstraintType::kCircle;
      ok = reader.circle(c);
    } else {
      c.type = ConstraintType::kPlane;
      ok = reader.plane(c);
    }
    // The post-step projection moves particles only.
    if (ok && (c.body >= 0 || c.other_body >= 0) && desc.solver.constraint_projection) {
      sink.error(r.mark(), r.path(),
                 "solver.constraint_projection does not handle constraints on rigid-body points (it projects "
                 "particle positions only)",
                 "remove `solver.constraint_projection` and rely on the feedback (solver.constraint_feedback)");
      ok = false;
    }
    if (ok) desc.constraints.push_back(c);
  }

  // implicit_euler linearises the applied forces only: with the constraint
  // forces explicit, energy rises (scenes/README.md "Constraints", measured on
  // scenes/pendulum.yaml: +12.5 % in 10 s at dt = 1 ms, +144 % at 10 ms).
  const integrators::IntegratorInfo* method = integrators::find_integrator(desc.solver.integrator);
  const bool refused = list.size() > 0 && method != nullptr && !method->constraints;
  if (refused && method->implicit) {
    sink.error(field.key.Mark(), path,
               "constraints are not supported by solver.integrator = " + desc.solver.integrator +
                   " (its linearisation has no "
               "constraint Jacobian, and with explicit constraint forces the energy rises)",
               "use an explicit integrator: dopri5 (the default), dop853 or rk4");
  }
  // pbd and xpbd project their own distance constraints (from springs) and do
  // not evaluate the Lagrange-multiplier forces.
  if (refused && method->position_based) {
    sink.error(field.key.Mark(), path,
               "constraints are not supported by solver.integrator = " + desc.solver.integrator +
                   " (position-based steppers project springs as distance constraints and do not solve for "
                   "Lagrange-multiplier forces)",
               "use an explicit integrator (dopri5, the default, or rk4), or express rods as stiff springs and "
               "pins as `fixed: true` particles under " + desc.solver.integrator);
  } else if (refused && !method->implicit) {
    sink.error(field.key.Mark(), path,
               "constraints are not supported by solver.integrator = " + desc.solver.integrator,
               "use an explicit integrator: dopri5 (the default), dop853 or rk4");
  }
}

}  // namespace physim::scene
