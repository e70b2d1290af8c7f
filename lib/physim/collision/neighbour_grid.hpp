#pragma once
/// Fixed-radius neighbour search for particle fluids: every pair of points
/// closer than a support radius r, as one neighbour list per point.
///
/// A compact cell grid in the manner of Ihmsen et al. 2011 ("A parallel SPH
/// implementation on multi-core CPUs", the compact hashing / z-index sort) and
/// CompactNSearch: cells of edge r, so the neighbours of a point lie in its
/// own cell and the 26 around it. Each build
///   1. gives every point the integer cell (floor((x - origin) / r)), with the
///      origin the cell corner below the lowest point: cell coordinates start
///      at 0 whatever the points' distance from the world origin, so a cloud
///      at 10^6 m gets the same cells as at 0 (up to the rounding of x - origin);
///   2. sorts the points by the Morton (z-order) key of their cell, ties by
///      index (a total order: the sort depends only on the points), so points
///      of one cell are contiguous and nearby cells are near in memory; the
///      callers walk points in this order for locality (`order()`);
///   3. records each occupied cell once (its key and its run of sorted points)
///      in a sorted array, looked up by binary search (no hash collisions to
///      resolve, and no table size to tune);
///   4. lists, for every point, the points j != i with |x_i - x_j| < r, cell by
///      cell in the fixed order dz, dy, dx = -1, 0, 1 and within a cell in
///      sorted order, into one compressed array (a count pass, a prefix sum,
///      a fill pass). Both passes split the points across the pool's threads;
///      each point's list is written by one task from its own reads, so the
///      lists are the same bits for any thread count.
/// Cell coordinates take 21 bits per axis (2^21 cells, 2 x 10^6 radii across);
/// a cloud wider than that is refused (`build` returns false) rather than
/// folded onto itself.
#include <cstdint>
#include <vector>

#include "physim/core/thread_pool.hpp"
#include "physim/core/types.hpp"

namespace physim::collision {

class NeighbourGrid {
 public:
  /// Points whose cloud spans more than this many radii along an axis are refused.
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 21;
  /// Fewer points than this are searched on the calling thread (no bit depends on it).
  static constexpr int kParallelMinimum = 1024;

  /// Builds the lists of the `count` points at x (3 x count, column-major
  /// doubles: x[3 i + c]) for support radius `radius` > 0. `pool` may be null
  /// (serial). Returns false (lists empty) if the points span more than
  /// kMaxCells cells along an axis or a coordinate is not finite.
  bool build(const double* x, int count, double radius, ThreadPool* pool);

  int count() const { return count_; }
  /// The points in z-order (a permutation of 0 .. count - 1).
  const std::vector<int>& order() const { return order_; }
  /// Neighbours of point i: neighbours()[offsets()[i] .. offsets()[i + 1]).
  const std::vector<int>& offsets() const { return offsets_; }
  const std::vector<int>& neighbours() const { return neighbours_; }
  std::size_t pair_count() const { return neighbours_.size() / 2; }

 private:
  /// Runs fn(begin, end) over the sorted points [0, count_), split across the pool.
  template <class Fn>
  void for_ranges(ThreadPool* pool, Fn&& fn);
  /// Visits the neighbours of point i (in the fixed order), calling visit(j).
  template <class Visit>
  void visit_neighbours(int i, Visit&& visit) const;

  int count_ = 0;
  double radius_ = 0.0;
  const double* x_ = nullptr;
  double origin_[3] = {0.0, 0.0, 0.0};
  std::vector<std::uint64_t> key_;      ///< per point: Morton key of its cell
  std::vector<std::int32_t> cell_xyz_;  ///< per point: its cell's 3 coordinates
  std::vector<int> order_;              ///< points sorted by (key, index)
  std::vector<std::uint64_t> cell_key_; ///< occupied cells, ascending
  std::vector<int> cell_start_;         ///< run of cell k in order_: [cell_start_[k], cell_start_[k + 1])
  std::vector<int> counts_;
  std::vector<int> offsets_;
  std::vector<int> neighbours_;
};

}  // namespace physim::collision
