// The path constants of output/h5md_paths.hpp: elements spell their datasets
// as H5MD does, and leaf()/parent_of() split paths the way the writer uses them.
#include "physim/output/h5md_paths.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <string_view>

using namespace physim::output;

TEST_CASE("an element names its value, step and time under its group", "[output][h5md]") {
  for (const h5md::Element* e : {&h5md::kPointsPosition, &h5md::kBodiesAngularVelocity, &h5md::kKineticEnergy,
                                 &h5md::kContactCount}) {
    const std::string path = e->path.c_str();
    INFO(path);
    CHECK(std::string(e->value) == path + "/value");
    CHECK(std::string(e->step) == path + "/step");
    CHECK(std::string(e->time) == path + "/time");
  }
  static_assert(std::string_view(h5md::kTotalEnergy.value.c_str()) == "/observables/total_energy/value");
}

TEST_CASE("leaf and parent_of split a path at its last slash", "[output][h5md]") {
  static_assert(std::string_view(h5md::leaf(h5md::kPoints)) == "points");
  static_assert(std::string_view(h5md::leaf(h5md::kH5md)) == "h5md");
  static_assert(std::string_view(h5md::leaf(h5md::kCheckpoint)) == "checkpoint");
  static_assert(h5md::parent_of(h5md::kPoints) == h5md::kParticles);
  static_assert(h5md::parent_of(h5md::kSolverTime) == h5md::kSolver);
  static_assert(h5md::parent_of(h5md::kH5md) == "/");
  static_assert(h5md::parent_of(h5md::kBodiesOrientation.path.c_str()) == h5md::kBodies);
  static_assert(std::string_view(h5md::leaf(h5md::kBodiesOrientation.value)) == "value");
  const std::string runtime = "/physim/checkpoint_spare";
  CHECK(std::string(h5md::leaf(runtime.c_str())) == "checkpoint_spare");
  CHECK(h5md::parent_of(runtime) == h5md::kPhysim);
}
