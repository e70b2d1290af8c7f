#pragma once
/// Broad phase: the pairs of axis-aligned boxes that overlap, by a uniform grid
/// hashed into buckets (linear in the number of boxes at bounded density).
///
/// Why a grid and not sort-and-sweep: sorting costs O(N log N) every call (or an
/// insertion sort whose cost depends on how coherent the motion was), and
/// sweeping one axis degrades to O(N^2) when the particles lie in a plane normal
/// to it (a granular pile on a floor sorted along z). A grid whose cell is the
/// largest box side puts every box in at most 8 cells and finds each pair in
/// O(1) at bounded density, whatever the shape of the cloud. Its weakness is a
/// very uneven box size (one fast particle makes every cell large); the cell
/// size is chosen afresh at each call, so that costs time, never pairs.
///
/// Determinism: cells go into buckets by a fixed hash and a stable counting
/// sort, so the pair list depends only on the boxes, never on addresses or on
/// timing; each pair is reported once, in the cell holding the lower corner of
/// the two boxes' intersection.
#include <cstdint>
#include <utility>
#include <vector>

#include "physim/core/types.hpp"

namespace physim::collision {

class BroadPhase {
 public:
  /// Pairs (a, b) of box indices, a < b, whose closed boxes [lo, hi] overlap.
  /// lo and hi are 3 x M. The result is cleared first.
  void find_pairs(const Matrix3Xd& lo, const Matrix3Xd& hi, std::vector<std::pair<int, int>>& pairs);

 private:
  struct Entry {
    std::int64_t ix, iy, iz;
    int box;
  };
  std::vector<Entry> entries_, sorted_;
  std::vector<std::uint32_t> bucket_of_, start_, cursor_;
};

}  // namespace physim::collision
