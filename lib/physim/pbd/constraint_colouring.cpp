#include "physim/pbd/constraint_colouring.hpp"

#include <algorithm>
#include <cstdint>

namespace physim::pbd {

Colouring colour_pairs(const std::vector<int>& a, const std::vector<int>& b, int particle_count) {
  const std::size_t count = a.size();
  // Colours already used at each particle, as a bit set (64 colours per word,
  // grown as needed: a particle with d constraints needs at most 2 d - 1 colours).
  std::vector<std::vector<std::uint64_t>> used(static_cast<std::size_t>(particle_count));
  std::vector<int> colour(count, 0);
  int colour_count = 0;
  const auto taken = [&used](int particle, int c) {
    const auto& bits = used[static_cast<std::size_t>(particle)];
    const auto word = static_cast<std::size_t>(c / 64);
    return word < bits.size() && ((bits[word] >> (c % 64)) & 1u) != 0;
  };
  const auto take = [&used](int particle, int c) {
    auto& bits = used[static_cast<std::size_t>(particle)];
    const auto word = static_cast<std::size_t>(c / 64);
    if (bits.size() <= word) bits.resize(word + 1, 0);
    bits[word] |= std::uint64_t{1} << (c % 64);
  };
  for (std::size_t k = 0; k < count; ++k) {
    int c = 0;
    while (taken(a[k], c) || taken(b[k], c)) ++c;
    take(a[k], c);
    take(b[k], c);
    colour[k] = c;
    if (c + 1 > colour_count) colour_count = c + 1;
  }

  // Counting sort by colour, stable in k.
  Colouring result;
  result.offsets.assign(static_cast<std::size_t>(colour_count) + 1, 0);
  for (const int c : colour) ++result.offsets[static_cast<std::size_t>(c) + 1];
  for (int c = 0; c < colour_count; ++c) result.offsets[c + 1] += result.offsets[c];
  result.order.resize(count);
  std::vector<int> next(result.offsets.begin(), result.offsets.end() - 1);
  for (std::size_t k = 0; k < count; ++k) result.order[static_cast<std::size_t>(next[colour[k]]++)] = static_cast<int>(k);

  // Within a colour, by the lower particle index (stable): a colour split into
  // contiguous parts then gives each thread a compact region of the particles,
  // the same region colour after colour, so particle rows stay in that core's
  // cache instead of moving between cores at every colour.
  const auto lower = [&](int k) {
    return std::min(a[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(k)]);
  };
  for (int c = 0; c < colour_count; ++c) {
    std::stable_sort(result.order.begin() + result.offsets[static_cast<std::size_t>(c)],
                     result.order.begin() + result.offsets[static_cast<std::size_t>(c) + 1],
                     [&](int k1, int k2) { return lower(k1) < lower(k2); });
  }
  return result;
}

}  // namespace physim::pbd
