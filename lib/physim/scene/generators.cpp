#include "physim/scene/generators.hpp"

#include <map>
#include <utility>

namespace physim::scene {

namespace {

/// "name[a,b,...]".
std::string element_name(const std::string& base, std::initializer_list<int> index) {
  std::string out = base + "[";
  bool first = true;
  for (const int i : index) {
    if (!first) out += ",";
    out += std::to_string(i);
    first = false;
  }
  return out + "]";
}

/// A spring between global particles a and b of `out`, rest length their distance.
void add_spring(Generated& out, int first_particle, int a, int b, double stiffness, double damping) {
  SpringDesc s;
  s.a = first_particle + a;
  s.b = first_particle + b;
  s.stiffness = stiffness;
  s.damping = damping;
  s.rest_length = 0.0;  // set by set_rest_lengths() once the geometry is complete
  out.springs.push_back(s);
}

/// Rest lengths of the springs appended since `first_spring`: the distance of
/// their ends in the generated geometry.
void set_rest_lengths(Generated& out, std::size_t first_spring, int first_particle,
                      std::size_t first_local) {
  for (std::size_t k = first_spring; k < out.springs.size(); ++k) {
    SpringDesc& s = out.springs[k];
    const Vec3& xa = out.particles[first_local + static_cast<std::size_t>(s.a - first_particle)].position;
    const Vec3& xb = out.particles[first_local + static_cast<std::size_t>(s.b - first_particle)].position;
    s.rest_length = (xa - xb).norm();
  }
}

}  // namespace

void generate_cloth(const ClothSpec& spec, int first_particle, Generated& out) {
  const int nu = spec.resolution[0];
  const int nv = spec.resolution[1];
  const std::size_t first_local = out.particles.size();
  const std::size_t first_spring = out.springs.size();
  const auto id = [nu](int i, int j) { return i + nu * j; };

  // Particles, i fastest.
  const double particle_mass = spec.mass / (static_cast<double>(nu) * static_cast<double>(nv));
  const Vec3 du = spec.axis_u * (spec.size[0] / (nu - 1));
  const Vec3 dv = spec.axis_v * (spec.size[1] / (nv - 1));
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      ParticleDesc p;
      p.name = element_name(spec.name, {i, j});
      p.position = spec.corner + static_cast<double>(i) * du + static_cast<double>(j) * dv;
      p.mass = particle_mass;
      p.radius = spec.particle_radius;
      out.particles.push_back(std::move(p));
    }
  }
  for (const auto& pin : spec.pins) out.particles[first_local + id(pin[0], pin[1])].fixed = true;

  // Stretch: rows, then columns.
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i + 1 < nu; ++i) add_spring(out, first_particle, id(i, j), id(i + 1, j), spec.stretch, spec.damping);
  for (int j = 0; j + 1 < nv; ++j)
    for (int i = 0; i < nu; ++i) add_spring(out, first_particle, id(i, j), id(i, j + 1), spec.stretch, spec.damping);
  // Shear: both diagonals of every cell, a row's (i, j)-(i+1, j+1) diagonals
  // then its (i+1, j)-(i, j+1) ones, so that each is a run of consecutive
  // particles for the spring pass (forces/spring_runs.hpp).
  if (spec.shear > 0.0) {
    for (int j = 0; j + 1 < nv; ++j) {
      for (int i = 0; i + 1 < nu; ++i) add_spring(out, first_particle, id(i, j), id(i + 1, j + 1), spec.shear, spec.damping);
      for (int i = 0; i + 1 < nu; ++i) add_spring(out, first_particle, id(i + 1, j), id(i, j + 1), spec.shear, spec.damping);
    }
  }
  // Bend: second neighbours along rows, then columns.
  if (spec.bend > 0.0) {
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i + 2 < nu; ++i) add_spring(out, first_particle, id(i, j), id(i + 2, j), spec.bend, spec.damping);
    for (int j = 0; j + 2 < nv; ++j)
      for (int i = 0; i < nu; ++i) add_spring(out, first_particle, id(i, j), id(i, j + 2), spec.bend, spec.damping);
  }
  set_rest_lengths(out, first_spring, first_particle, first_local);

  // Two triangles per cell, counter-clockwise about u x v.
  for (int j = 0; j + 1 < nv; ++j) {
    for (int i = 0; i + 1 < nu; ++i) {
      const int a = first_particle + id(i, j), b = first_particle + id(i + 1, j);
      const int c = first_particle + id(i + 1, j + 1), d = first_particle + id(i, j + 1);
      out.triangles.push_back({a, b, c});
      out.triangles.push_back({a, c, d});
    }
  }
  // Lumped masses: every triangle has the same area, a third of it to each corner.
  if (spec.area_masses) {
    std::vector<int> incident(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv), 0);
    for (auto t = out.triangles.end() - 2L * (nu - 1) * (nv - 1); t != out.triangles.end(); ++t) {
      for (const int i : *t) ++incident[static_cast<std::size_t>(i - first_particle)];
    }
    const double per_incidence = spec.mass / (6.0 * (nu - 1) * (nv - 1));
    for (std::size_t k = 0; k < incident.size(); ++k) out.particles[first_local + k].mass = incident[k] * per_incidence;
  }
  if (spec.bending_stiffness > 0.0) {
    const std::vector<std::array<int, 3>> own(out.triangles.end() - 2L * (nu - 1) * (nv - 1), out.triangles.end());
    append_hinges(own, spec.bending_model, spec.bending_stiffness, out.hinges);
  }
}

void append_hinges(const std::vector<std::array<int, 3>>& triangles, BendingModel model, double stiffness,
                   std::vector<HingeDesc>& out) {
  // Each undirected edge: the first triangle that has it, as (from, to, wing).
  std::map<std::pair<int, int>, std::array<int, 3>> first_of;
  for (const std::array<int, 3>& t : triangles) {
    for (int c = 0; c < 3; ++c) {
      const int from = t[static_cast<std::size_t>(c)], to = t[static_cast<std::size_t>((c + 1) % 3)];
      const int wing = t[static_cast<std::size_t>((c + 2) % 3)];
      const auto key = std::minmax(from, to);
      const auto [it, inserted] = first_of.try_emplace({key.first, key.second}, std::array<int, 3>{from, to, wing});
      if (inserted) continue;
      const std::array<int, 3>& first = it->second;
      HingeDesc h;
      h.particles = {first[0], first[1], first[2], wing};
      h.model = model;
      h.stiffness = stiffness;
      out.push_back(h);
    }
  }
}

void generate_rope(const RopeSpec& spec, int first_particle, Generated& out) {
  const int n = spec.segments + 1;
  const std::size_t first_local = out.particles.size();
  const std::size_t first_spring = out.springs.size();
  for (int k = 0; k < n; ++k) {
    ParticleDesc p;
    p.name = element_name(spec.name, {k});
    // The end is exact: start + (end - start) k/segments.
    p.position = k == spec.segments ? spec.end
                                    : Vec3(spec.start + (spec.end - spec.start) * (static_cast<double>(k) / spec.segments));
    p.mass = spec.mass / n;
    p.radius = spec.particle_radius;
    out.particles.push_back(std::move(p));
  }
  for (const int k : spec.pins) out.particles[first_local + static_cast<std::size_t>(k)].fixed = true;
  for (int k = 0; k + 1 < n; ++k) add_spring(out, first_particle, k, k + 1, spec.stiffness, spec.damping);
  if (spec.bend > 0.0) {
    for (int k = 0; k + 2 < n; ++k) add_spring(out, first_particle, k, k + 2, spec.bend, spec.damping);
  }
  set_rest_lengths(out, first_spring, first_particle, first_local);
}

void generate_soft_body(const SoftBodySpec& spec, int first_particle, Generated& out) {
  const int nx = spec.resolution[0], ny = spec.resolution[1], nz = spec.resolution[2];
  const std::size_t first_local = out.particles.size();
  const std::size_t first_spring = out.springs.size();
  const auto id = [nx, ny](int i, int j, int k) { return i + nx * (j + ny * k); };

  const double particle_mass =
      spec.mass / (static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz));
  const Vec3 step(spec.size.x() / (nx - 1), spec.size.y() / (ny - 1), spec.size.z() / (nz - 1));
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        ParticleDesc p;
        p.name = element_name(spec.name, {i, j, k});
        p.position = spec.corner + Vec3(i * step.x(), j * step.y(), k * step.z());
        p.mass = particle_mass;
        p.radius = spec.particle_radius;
        out.particles.push_back(std::move(p));
      }
    }
  }
  for (const auto& pin : spec.pins) out.particles[first_local + id(pin[0], pin[1], pin[2])].fixed = true;

  if (spec.shape_matching) {
    ShapeMatchingDesc cluster;
    cluster.stiffness = spec.matching;
    for (int i = 0; i < nx * ny * nz; ++i) cluster.particles.push_back(first_particle + i);
    out.shape_matching.push_back(std::move(cluster));
  }

  const auto spring = [&](int a, int b, double ks) { add_spring(out, first_particle, a, b, ks, spec.damping); };
  // Structural: lattice edges along x, y, z (none at stiffness 0: shape matching alone).
  if (spec.structural > 0.0) {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) spring(id(i, j, k), id(i + 1, j, k), spec.structural);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i < nx; ++i) spring(id(i, j, k), id(i, j + 1, k), spec.structural);
    for (int k = 0; k + 1 < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) spring(id(i, j, k), id(i, j, k + 1), spec.structural);
  }

  if (spec.shear > 0.0) {
    const double ks = spec.shear;
    // Face diagonals: xy, xz, yz planes, both diagonals of every face.
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
          spring(id(i, j, k), id(i + 1, j + 1, k), ks);
          spring(id(i + 1, j, k), id(i, j + 1, k), ks);
        }
    for (int k = 0; k + 1 < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
          spring(id(i, j, k), id(i + 1, j, k + 1), ks);
          spring(id(i + 1, j, k), id(i, j, k + 1), ks);
        }
    for (int k = 0; k + 1 < nz; ++k)
      for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          spring(id(i, j, k), id(i, j + 1, k + 1), ks);
          spring(id(i, j + 1, k), id(i, j, k + 1), ks);
        }
    // Body diagonals of every cell.
    for (int k = 0; k + 1 < nz; ++k)
      for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
          spring(id(i, j, k), id(i + 1, j + 1, k + 1), ks);
          spring(id(i + 1, j, k), id(i, j + 1, k + 1), ks);
          spring(id(i, j + 1, k), id(i + 1, j, k + 1), ks);
          spring(id(i + 1, j + 1, k), id(i, j, k + 1), ks);
        }
  }
  set_rest_lengths(out, first_spring, first_particle, first_local);
}

}  // namespace physim::scene
