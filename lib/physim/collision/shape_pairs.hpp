#pragma once
/// The narrow phase's pair table: shape x shape -> the function that collides
/// them (Box2D registers one function per pair of shape types, b2AddType). A
/// pair is registered in one order and called for the other with the shapes
/// swapped and the normals flipped, unless it is registered in both (a function
/// that must see the caller's order, see shape_pairs.cpp). A scene in which two
/// shapes without a function could meet (two bodies, or a body and a particle
/// sphere) is refused at load time with the bodies' location
/// (scene/rigid_body_reader.cpp); the registry test (tests/collision/
/// shape_pairs_test.cpp) fails until every pair of shapes has one.
#include <array>
#include <span>

#include "physim/collision/body_narrow_phase.hpp"
#include "physim/model/body_shape.hpp"

namespace physim::collision {

/// The contact points of shape A at pose `a` against shape B at pose `b`
/// (normals from A towards B), as collide_shapes() documents them.
using PairFunction = int (*)(const ShapePose& a, const ShapePose& b, double margin, ContactPoint* out);

/// One registered pair: `collide` takes a shape `a` first and a shape `b` second.
struct ShapePair {
  BodyShape a = BodyShape::kCount;
  BodyShape b = BodyShape::kCount;
  PairFunction collide = nullptr;
};

/// Every registered pair (shape_pairs.cpp).
std::span<const ShapePair> shape_pairs();

/// Shape x shape -> function, from a list of pairs.
class ShapePairTable {
 public:
  struct Entry {
    PairFunction collide = nullptr;  ///< null: the pair has no function
    bool swapped = false;            ///< registered as (b, a): call it on (b, a) and flip the normals
  };

  /// The table of `pairs`; each ordered pair at most once (always checked).
  explicit ShapePairTable(std::span<const ShapePair> pairs);

  const Entry& find(BodyShape a, BodyShape b) const {
    return entries_[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
  }
  bool has(BodyShape a, BodyShape b) const { return find(a, b).collide != nullptr; }

 private:
  std::array<std::array<Entry, kBodyShapeCount>, kBodyShapeCount> entries_{};
};

/// The table of shape_pairs(), the one collide_shapes() uses.
const ShapePairTable& shape_pair_table();

}  // namespace physim::collision
