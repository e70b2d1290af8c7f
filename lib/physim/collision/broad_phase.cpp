#include "physim/collision/broad_phase.hpp"

#include <algorithm>
#include <cmath>

namespace physim::collision {

namespace {

std::uint64_t cell_hash(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  // Teschner et al.'s spatial hash primes, mixed in 64 bits.
  const auto x = static_cast<std::uint64_t>(ix) * 73856093ULL;
  const auto y = static_cast<std::uint64_t>(iy) * 19349663ULL;
  const auto z = static_cast<std::uint64_t>(iz) * 83492791ULL;
  std::uint64_t h = x ^ y ^ z;
  h ^= h >> 29;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 32;
  return h;
}

}  // namespace

void BroadPhase::find_pairs(const Matrix3Xd& lo, const Matrix3Xd& hi,
                            std::vector<std::pair<int, int>>& pairs) {
  pairs.clear();
  const Index m = lo.cols();
  if (m < 2) return;

  // Cell size: the largest box side, so that a box spans at most 2 cells per axis.
  double cell = 0.0;
  for (Index b = 0; b < m; ++b) cell = std::max(cell, (hi.col(b) - lo.col(b)).maxCoeff());
  if (!(cell > 0.0)) cell = 1.0;
  const double inv_cell = 1.0 / cell;
  auto cell_of = [inv_cell](double x) { return static_cast<std::int64_t>(std::floor(x * inv_cell)); };

  // Every (cell, box) the boxes cover.
  entries_.clear();
  for (Index b = 0; b < m; ++b) {
    const std::int64_t x0 = cell_of(lo(0, b)), x1 = cell_of(hi(0, b));
    const std::int64_t y0 = cell_of(lo(1, b)), y1 = cell_of(hi(1, b));
    const std::int64_t z0 = cell_of(lo(2, b)), z1 = cell_of(hi(2, b));
    for (std::int64_t ix = x0; ix <= x1; ++ix) {
      for (std::int64_t iy = y0; iy <= y1; ++iy) {
        for (std::int64_t iz = z0; iz <= z1; ++iz) entries_.push_back({ix, iy, iz, static_cast<int>(b)});
      }
    }
  }

  // Stable counting sort into 2^k >= 2 E buckets.
  std::uint32_t buckets = 1;
  while (buckets < 2 * entries_.size()) buckets <<= 1;
  start_.assign(buckets + 1, 0);
  bucket_of_.resize(entries_.size());
  for (std::size_t e = 0; e < entries_.size(); ++e) {
    const Entry& en = entries_[e];
    bucket_of_[e] = static_cast<std::uint32_t>(cell_hash(en.ix, en.iy, en.iz) & (buckets - 1));
    ++start_[bucket_of_[e] + 1];
  }
  for (std::uint32_t k = 0; k < buckets; ++k) start_[k + 1] += start_[k];
  sorted_.resize(entries_.size());
  cursor_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t e = 0; e < entries_.size(); ++e) sorted_[cursor_[bucket_of_[e]]++] = entries_[e];

  // Pairs within each bucket: same cell, overlapping boxes, reported in the
  // cell of the intersection's lower corner only.
  for (std::uint32_t k = 0; k < buckets; ++k) {
    for (std::uint32_t p = start_[k]; p < start_[k + 1]; ++p) {
      const Entry& a = sorted_[p];
      for (std::uint32_t q = p + 1; q < start_[k + 1]; ++q) {
        const Entry& b = sorted_[q];
        if (a.ix != b.ix || a.iy != b.iy || a.iz != b.iz || a.box == b.box) continue;
        const auto ia = static_cast<Index>(a.box), ib = static_cast<Index>(b.box);
        if ((lo.col(ia).array() > hi.col(ib).array()).any() || (lo.col(ib).array() > hi.col(ia).array()).any()) continue;
        const Vec3 corner = lo.col(ia).cwiseMax(lo.col(ib));
        if (cell_of(corner.x()) != a.ix || cell_of(corner.y()) != a.iy || cell_of(corner.z()) != a.iz) continue;
        pairs.emplace_back(std::min(a.box, b.box), std::max(a.box, b.box));
      }
    }
  }
}

}  // namespace physim::collision
