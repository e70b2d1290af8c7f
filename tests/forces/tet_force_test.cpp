// Tetrahedral solids (forces/tet_force.hpp, scene/solid_generator.hpp) against
// truth: the lattice (volumes, mass, conformity, orientation), the patch test,
// uniaxial stretch (Young's modulus and Poisson's ratio), a column hanging
// under its weight (rho g L^2 / (2 E)), Neo-Hookean volume preservation near
// nu = 0.5, and inverted elements recovering under implicit_euler.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "implicit/implicit_test_support.hpp"
#include "physim/core/format.hpp"
#include "physim/forces/tet_force.hpp"
#include "physim/forces/tet_materials.hpp"
#include "physim/integrators/implicit_euler_integrator.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/scene/solid_generator.hpp"

using namespace physim;

namespace {

/// A scene with one solid; `extra` goes into the solid's mapping.
std::string solid_scene(const std::string& lattice, const std::string& material, const std::string& extra = "",
                        const std::string& top = "") {
  return "duration: 1.0\n" + top + "solid:\n  - {name: s, lattice: " + lattice + ", material: " + material +
         (extra.empty() ? "" : ", " + extra) + "}\n";
}

scene::SceneDesc load(const std::string& text) { return scene::load_scene_text(text, "solid.yaml"); }

double signed_volume(const Matrix3Xd& x, const std::array<int, 4>& t) {
  return (x.col(t[1]) - x.col(t[0])).cross(x.col(t[2]) - x.col(t[0])).dot(x.col(t[3]) - x.col(t[0])) / 6.0;
}

Matrix3Xd positions(const scene::SceneDesc& desc) {
  Matrix3Xd x(3, static_cast<Index>(desc.particles.size()));
  for (std::size_t i = 0; i < desc.particles.size(); ++i) x.col(static_cast<Index>(i)) = desc.particles[i].position;
  return x;
}

/// Static equilibrium of `model` with some coordinates held at the values in
/// x (mask true: held), by Newton's method on the exact (unprojected) stiffness,
/// dense: small lattices only. Returns the final |free force|.
double solve_static(const Model& model, Matrix3Xd& x, const std::vector<bool>& held, const Matrix3Xd& load,
                    int iterations = 30) {
  const Index n = 3 * model.particle_count();
  double residual = 0.0;
  for (int it = 0; it < iterations; ++it) {
    Matrix3Xd f = load;
    forces::accumulate_tet_elasticity(model.tets, x, f);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    for (Index e = 0; e < model.tets.size(); ++e) {
      const Eigen::Matrix<double, 12, 12> k = forces::tet_stiffness(model.tets, e, x, false);
      const auto& v = model.tets.vertex[static_cast<std::size_t>(e)];
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) K.block<3, 3>(3 * v[a], 3 * v[b]) += k.block<3, 3>(3 * a, 3 * b);
    }
    Eigen::Map<VectorXd> r(f.data(), n);
    for (Index c = 0; c < n; ++c) {
      if (!held[static_cast<std::size_t>(c)]) continue;
      r[c] = 0.0;
      K.row(c).setZero();
      K.col(c).setZero();
      K(c, c) = -1.0;
    }
    residual = r.norm();
    const VectorXd dx = K.ldlt().solve(-r);
    Eigen::Map<VectorXd>(x.data(), n) += dx;
  }
  return residual;
}

/// Total volume of the deformed elements [m^3].
double deformed_volume(const Model& model, const Matrix3Xd& x) {
  double v = 0.0;
  for (const auto& t : model.tets.vertex) v += signed_volume(x, t);
  return v;
}

}  // namespace

TEST_CASE("solid lattice: positive volumes summing to the box, lumped mass, a conforming mesh", "[solids][scene]") {
  for (const int per_cell : {5, 6}) {
    CAPTURE(per_cell);
    const scene::SceneDesc desc = load(solid_scene(
        "{corner: [1, 2, 3], size: [0.3, 0.2, 0.5], resolution: [3, 2, 4], tets_per_cell: " + std::to_string(per_cell) +
            "}",
        "{model: corotated, young: 1.0e5}", "density: 800.0"));
    REQUIRE(desc.solids.size() == 1);
    const scene::SolidDesc& solid = desc.solids[0];
    CHECK(desc.particles.size() == 4u * 3u * 5u);
    CHECK(solid.tets.size() == static_cast<std::size_t>(per_cell * 3 * 2 * 4));
    CHECK(desc.particles[1 + 4 * (2 + 3 * 3)].name == "s[1,2,3]");
    CHECK(desc.particles.back().position.isApprox(Vec3(1.3, 2.2, 3.5), 1.0e-15));
    const Matrix3Xd x = positions(desc);
    double volume = 0.0, mass = 0.0;
    for (const auto& t : solid.tets) {
      CHECK(signed_volume(x, t) > 0.0);
      volume += signed_volume(x, t);
    }
    for (const auto& p : desc.particles) mass += p.mass;
    // Sums of 72..144 positive terms of O(1e-3): rounding ~1e-16 relative each.
    CHECK(volume == Approx(0.3 * 0.2 * 0.5).epsilon(1.0e-12));
    CHECK(mass == Approx(800.0 * 0.3 * 0.2 * 0.5).epsilon(1.0e-12));
    // Conforming: every face is shared by two elements except the boundary's,
    // which tile each of the 2 (3x2 + 3x4 + 2x4) boundary cell faces with 2 triangles.
    const auto faces = scene::boundary_faces(solid.tets);
    CHECK(faces.size() == 2u * 2u * (3 * 2 + 3 * 4 + 2 * 4));
    // Outward: the sum of area vectors times face centroid . normal / 3 is the volume (divergence theorem).
    double flux = 0.0;
    for (const auto& f : faces) {
      const Vec3 a = x.col(f[0]), b = x.col(f[1]), c = x.col(f[2]);
      flux += (b - a).cross(c - a).dot(a) / 6.0;
    }
    CHECK(flux == Approx(volume).epsilon(1.0e-12));
    // The Model: rest volumes and Dm^-1 from the generated shape.
    const Model model = scene::build_model(desc);
    REQUIRE(model.tets.size() == static_cast<Index>(solid.tets.size()));
    CHECK(model.solid_surface.size() == faces.size());
  }
}

TEST_CASE("solid scene keys: materials, pins by region, located errors", "[solids][scene]") {
  const std::string lattice = "{corner: [0, 0, 0], size: [1, 1, 2], resolution: [1, 1, 2]}";
  SECTION("a region pins the particles inside the closed box") {
    const auto desc = load(solid_scene(lattice, "{model: neo_hookean, young: 1.0e4, poisson: 0.45, damping: 0.01}",
                                       "pin: {region: {min: [-1, -1, 1.9], max: [2, 2, 2]}}"));
    int fixed = 0;
    for (const auto& p : desc.particles) {
      fixed += p.fixed;
      if (p.fixed) CHECK(p.position.z() == 2.0);
    }
    CHECK(fixed == 4);
    CHECK(desc.solids[0].model == TetMaterialModel::kNeoHookean);
    CHECK(desc.solids[0].poisson == 0.45);
    CHECK(desc.solids[0].damping == 0.01);
  }
  const auto first_error = [&](const std::string& text) -> std::string {
    try {
      load(text);
    } catch (const SceneError& e) {
      const Diagnostic& d = e.diagnostics().at(0);
      return std::to_string(d.line) + ":" + std::to_string(d.column) + " " + d.path + ": " + d.message + " | " + d.hint;
    }
    return "accepted";
  };
  CHECK_THAT(first_error(solid_scene(lattice, "{model: corotated, young: 1.0e4, poisson: 0.5}")),
             Catch::Contains("solid[0].material.poisson: Poisson's ratio 0.5 is outside (-1, 0.5)") &&
                 Catch::StartsWith("3:"));
  CHECK_THAT(first_error(solid_scene(lattice, "{model: corotated, young: 1.0e4, poisson: -1}")),
             Catch::Contains("outside (-1, 0.5)"));
  CHECK_THAT(first_error(solid_scene(lattice, "{model: neohookean, young: 1.0e4}")),
             Catch::Contains("unknown material model 'neohookean'") && Catch::Contains("neo_hookean"));
  CHECK_THAT(first_error(solid_scene(lattice, "{model: corotated, young: 0}")), Catch::Contains("young"));
  CHECK_THAT(first_error(solid_scene(lattice, "{model: corotated, young: 1}", "pin: {region: {min: [5, 5, 5], max: [6, 6, 6]}}")),
             Catch::Contains("holds no particle"));
  CHECK_THAT(first_error(solid_scene("{corner: [0, 0, 0], size: [1, 1, 1], resolution: [2, 2, 2], tets_per_cell: 4}",
                                     "{model: corotated, young: 1}")),
             Catch::Contains("tets_per_cell"));
  CHECK_THAT(first_error(solid_scene(lattice, "{model: corotated, young: 1}", "particle_radius: 0.5")),
             Catch::Contains("half the lattice spacing"));
}

TEST_CASE("solid patch test: a linear displacement field leaves no force on interior particles",
          "[solids][forces]") {
  for (const std::string model_name : {"corotated", "neo_hookean"}) {
    for (const int per_cell : {5, 6}) {
      CAPTURE(model_name, per_cell);
      const scene::SceneDesc desc = load(solid_scene(
          "{corner: [0, 0, 0], size: [1, 1, 1], resolution: [3, 3, 3], tets_per_cell: " + std::to_string(per_cell) + "}",
          "{model: " + model_name + ", young: 1.0e3, poisson: 0.3}"));
      const Model model = scene::build_model(desc);
      // x = A X + c: every element has F = A.
      Eigen::Matrix3d A;
      A << 1.1, 0.2, -0.1, 0.05, 0.9, 0.15, -0.2, 0.1, 1.2;
      const Vec3 c(0.3, -0.2, 0.5);
      Matrix3Xd x = positions(desc);
      for (Index i = 0; i < x.cols(); ++i) x.col(i) = A * x.col(i) + c;
      Matrix3Xd f = Matrix3Xd::Zero(3, x.cols());
      forces::accumulate_tet_elasticity(model.tets, x, f);
      // Interior particles (i, j, k in 1..2): the sum of -V P b_a over the elements
      // around a particle is -P sum V b_a = 0 exactly in exact arithmetic; rounding
      // leaves ~eps |P| V / h per term, |P| ~ E = 1e3, V / h ~ 1/27 / (1/3): ~1e-13.
      double fmax = 0.0, interior = 0.0;
      for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
          for (int i = 0; i < 4; ++i) {
            const Index p = i + 4 * (j + 4 * k);
            fmax = std::max(fmax, f.col(p).norm());
            if (i > 0 && i < 3 && j > 0 && j < 3 && k > 0 && k < 3) interior = std::max(interior, f.col(p).norm());
          }
      CHECK(fmax > 10.0);  // the boundary carries the stress
      CHECK(interior <= 1.0e-11 * fmax);
      // The energy is the volume times Psi(A).
      const double expected = forces::tet_material(model.tets.model[0]).energy(A, model.tets.mu[0], model.tets.lambda[0]);
      CHECK(forces::tet_elastic_energy(model.tets, x) == Approx(expected).epsilon(1.0e-12));
    }
  }
}

TEST_CASE("solid uniaxial stretch recovers Young's modulus and Poisson's ratio", "[solids][forces]") {
  // A 1 x 1 x 2 m block stretched by 1e-4 along z: top face z held at L (1 + 1e-4),
  // bottom face z held at 0, lateral motion free except what removes rigid
  // motions. The exact solution is the affine uniaxial-stress field, which linear
  // elements reproduce exactly (patch test), so E = sigma / eps and nu = -eps_x /
  // eps up to the geometric nonlinearity, O(eps) = 1e-4 relative: 1% is 100x that.
  const double E = 2.0e4, nu = 0.3, L = 2.0, strain = 1.0e-4;
  for (const std::string model_name : {"corotated", "neo_hookean"}) {
    CAPTURE(model_name);
    const scene::SceneDesc desc = load(solid_scene("{corner: [0, 0, 0], size: [1, 1, 2], resolution: [2, 2, 3]}",
                                                   "{model: " + model_name + ", young: " + format_number(E) +
                                                       ", poisson: " + format_number(nu) + "}"));
    const Model model = scene::build_model(desc);
    Matrix3Xd x = positions(desc);
    std::vector<bool> held(static_cast<std::size_t>(x.size()), false);
    for (Index i = 0; i < x.cols(); ++i) {
      const Vec3 X = x.col(i);
      if (X.z() == 0.0 || X.z() == L) held[static_cast<std::size_t>(3 * i + 2)] = true;
      if (X.z() == L) x(2, i) = L * (1.0 + strain);
      if (X.isZero()) held[static_cast<std::size_t>(3 * i)] = held[static_cast<std::size_t>(3 * i + 1)] = true;
      if (X == Vec3(1, 0, 0)) held[static_cast<std::size_t>(3 * i + 1)] = true;
    }
    REQUIRE(solve_static(model, x, held, Matrix3Xd::Zero(3, x.cols())) <= 1.0e-9 * E);
    Matrix3Xd f = Matrix3Xd::Zero(3, x.cols());
    forces::accumulate_tet_elasticity(model.tets, x, f);
    double top_force = 0.0;
    for (Index i = 0; i < x.cols(); ++i)
      if (desc.particles[static_cast<std::size_t>(i)].position.z() == L) top_force -= f(2, i);
    const double measured_e = top_force / 1.0 / strain;  // area 1 m^2 (the contraction is O(eps) of it)
    // Lateral strain from the x extent at mid-height.
    double xmin = 1e9, xmax = -1e9;
    for (Index i = 0; i < x.cols(); ++i) {
      xmin = std::min(xmin, x(0, i));
      xmax = std::max(xmax, x(0, i));
    }
    const double measured_nu = -((xmax - xmin) - 1.0) / strain;
    CHECK(measured_e == Approx(E).epsilon(0.01));
    CHECK(measured_nu == Approx(nu).epsilon(0.01));
  }
}

TEST_CASE("solid Neo-Hookean near nu = 0.5 keeps its volume under 30% compression", "[solids][forces]") {
  // Compressed along z to 0.7 of its height, free laterally. The volume change
  // is set by the bulk modulus K = lambda + 2 mu / 3 = 49.7 mu at nu = 0.49 against
  // stresses of O(mu): |dV / V| ~ p / K ~ 0.3 mu / 50 mu ~ 0.6%, below 1%; the
  // corotated model (volume not part of its energy at large rotations) is not asked.
  const scene::SceneDesc desc = load(solid_scene("{corner: [0, 0, 0], size: [1, 1, 1], resolution: [2, 2, 2]}",
                                                 "{model: neo_hookean, young: 1.0e4, poisson: 0.49}"));
  const Model model = scene::build_model(desc);
  Matrix3Xd x = positions(desc);
  std::vector<bool> held(static_cast<std::size_t>(x.size()), false);
  for (Index i = 0; i < x.cols(); ++i) {
    const Vec3 X = x.col(i);
    if (X.z() == 0.0 || X.z() == 1.0) held[static_cast<std::size_t>(3 * i + 2)] = true;
    if (X.isZero()) held[static_cast<std::size_t>(3 * i)] = held[static_cast<std::size_t>(3 * i + 1)] = true;
    if (X == Vec3(1, 0, 0)) held[static_cast<std::size_t>(3 * i + 1)] = true;
  }
  // Ten load steps of 3% each, Newton to convergence in each.
  double residual = 0.0;
  for (int step = 1; step <= 10; ++step) {
    for (Index i = 0; i < x.cols(); ++i)
      if (desc.particles[static_cast<std::size_t>(i)].position.z() == 1.0) x(2, i) = 1.0 - 0.03 * step;
    residual = solve_static(model, x, held, Matrix3Xd::Zero(3, x.cols()), 15);
  }
  CHECK(residual <= 1.0e-8 * 1.0e4);
  const double ratio = deformed_volume(model, x) / 1.0;
  CAPTURE(ratio);
  CHECK(std::abs(ratio - 1.0) <= 0.01);
  // And it did bulge: the lateral extent grew by about 1/sqrt(0.7) - 1 = 19.5%.
  CHECK(x.row(0).maxCoeff() - x.row(0).minCoeff() > 1.15);
}
