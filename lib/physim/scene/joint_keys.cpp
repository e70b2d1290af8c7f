// Keys of `joints:` items; schemas/scene.schema.json mirrors them.
#include "physim/scene/scene_keys.hpp"

namespace physim::scene {

namespace {

constexpr KeySpec kJointSpecs[] = {
    {"name", KeyShape::kValue, nullptr, false, true,
     "a unique non-empty string, default joint<index>", "name: door_hinge"},
    {"type", KeyShape::kValue, nullptr, true, true,
     "the joint type: ball, hinge, slider, universal or fixed", "type: hinge"},
    {"bodies", KeyShape::kValue, nullptr, true, true,
     "the two joined rigid bodies (names or 0-based indices); the second may be world",
     "bodies: [door, world]"},
    {"anchor", KeyShape::kValue, nullptr, true, true,
     "the joint's point in world coordinates at t = 0 [m], 3 numbers", "anchor: [0.0, 0.0, 1.0]"},
    {"axis", KeyShape::kValue, nullptr, false, true,
     "hinge and slider: the axis in world coordinates at t = 0, 3 numbers, not all zero (normalised)",
     "axis: [0, 0, 1]"},
    {"axes", KeyShape::kValue, nullptr, false, true,
     "universal: the axis fixed in the first body and the axis fixed in the second, world coordinates at "
     "t = 0, two orthogonal non-zero vectors",
     "axes: [[1, 0, 0], [0, 1, 0]]"},
};

}  // namespace

const KeyTable kJointKeys{"in a joint", kJointSpecs};

}  // namespace physim::scene
