// A forces/ source that includes the simulator: the layering check must refuse it
// (tests/CMakeLists.txt, "layering" tests).
#include "physim/core/types.hpp"
#include "physim/sim/simulator.hpp"
