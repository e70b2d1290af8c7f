#pragma once
/// Greedy graph colouring of pair constraints: constraints of one colour share no
/// particle, so they can be projected in parallel with the same result as one
/// after the other, in any order and on any number of threads.
#include <vector>

namespace physim::pbd {

struct Colouring {
  /// Constraint indices grouped by colour: colour c is order[offsets[c] .. offsets[c+1]).
  /// Within a colour the constraints are ordered by their lower particle index,
  /// ties in input order (the order within a colour changes no result).
  std::vector<int> order;
  std::vector<int> offsets;  ///< colour_count + 1 entries
  int colour_count() const { return static_cast<int>(offsets.size()) - 1; }
};

/// Colours constraints k = 0 .. a.size()-1 joining particles a[k] and b[k]
/// (indices below particle_count): each takes the lowest colour that none of
/// the constraints before it on either particle holds. The result depends only
/// on the input (deterministic). Greedy colouring never uses more than 2 d - 1
/// colours, d the largest number of constraints on one particle.
Colouring colour_pairs(const std::vector<int>& a, const std::vector<int>& b, int particle_count);

}  // namespace physim::pbd
