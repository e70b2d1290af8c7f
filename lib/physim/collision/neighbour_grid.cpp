#include "physim/collision/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

namespace physim::collision {

namespace {

/// The 21 low bits of v spread to every third bit (bit k to bit 3k).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

std::uint64_t morton(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return spread_bits(static_cast<std::uint64_t>(ix)) | spread_bits(static_cast<std::uint64_t>(iy)) << 1 |
         spread_bits(static_cast<std::uint64_t>(iz)) << 2;
}

}  // namespace

template <class Fn>
void NeighbourGrid::for_ranges(ThreadPool* pool, Fn&& fn) {
  const int tasks = pool != nullptr && count_ >= kParallelMinimum ? pool->thread_count() : 1;
  if (tasks == 1) {
    fn(0, count_);
    return;
  }
  struct Job {
    Fn* fn;
    long count;
    int tasks;
  } job{&fn, count_, tasks};
  pool->run(tasks, [&job](int task) {
    (*job.fn)(static_cast<int>(job.count * task / job.tasks), static_cast<int>(job.count * (task + 1) / job.tasks));
  });
}

template <class Visit>
void NeighbourGrid::visit_neighbours(int i, Visit&& visit) const {
  const auto si = static_cast<std::size_t>(i);
  const double xi = x_[3 * si], yi = x_[3 * si + 1], zi = x_[3 * si + 2];
  const double r2 = radius_ * radius_;
  const std::int64_t cx = cell_xyz_[3 * si], cy = cell_xyz_[3 * si + 1], cz = cell_xyz_[3 * si + 2];
  for (std::int64_t dz = -1; dz <= 1; ++dz) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const std::int64_t nx = cx + dx, ny = cy + dy, nz = cz + dz;
        if (nx < 0 || ny < 0 || nz < 0 || nx >= kMaxCells || ny >= kMaxCells || nz >= kMaxCells) continue;
        const std::uint64_t key = morton(nx, ny, nz);
        const auto it = std::lower_bound(cell_key_.begin(), cell_key_.end(), key);
        if (it == cell_key_.end() || *it != key) continue;
        const auto c = static_cast<std::size_t>(it - cell_key_.begin());
        for (int s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
          const int j = order_[static_cast<std::size_t>(s)];
          if (j == i) continue;
          const auto sj = static_cast<std::size_t>(j);
          const double ex = x_[3 * sj] - xi, ey = x_[3 * sj + 1] - yi, ez = x_[3 * sj + 2] - zi;
          if (ex * ex + ey * ey + ez * ez < r2) visit(j);
        }
      }
    }
  }
}

bool NeighbourGrid::build(const double* x, int count, double radius, ThreadPool* pool) {
  count_ = 0;
  x_ = x;
  radius_ = radius;
  order_.clear();
  cell_key_.clear();
  cell_start_.clear();
  neighbours_.clear();
  offsets_.assign(1, 0);
  if (count == 0) return true;

  // 1. The origin: the cell corner at the lowest point (per axis).
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = x[c];
  for (int i = 0; i < count; ++i) {
    for (int c = 0; c < 3; ++c) {
      const double v = x[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)];
      if (!std::isfinite(v)) return false;
      lo[c] = std::min(lo[c], v);
      hi[c] = std::max(hi[c], v);
    }
  }
  for (int c = 0; c < 3; ++c) {
    if ((hi[c] - lo[c]) / radius >= static_cast<double>(kMaxCells - 1)) return false;
    origin_[c] = lo[c];
  }

  // Cells and keys. The floor of (x - origin)/r is >= 0 by construction.
  const auto n = static_cast<std::size_t>(count);
  key_.resize(n);
  cell_xyz_.resize(3 * n);
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t cell[3];
    for (std::size_t c = 0; c < 3; ++c) {
      cell[c] = static_cast<std::int64_t>(std::floor((x[3 * i + c] - origin_[c]) / radius));
      cell_xyz_[3 * i + c] = static_cast<std::int32_t>(cell[c]);
    }
    key_[i] = morton(cell[0], cell[1], cell[2]);
    order_[i] = static_cast<int>(i);
  }

  // 2. z-order, ties by index.
  std::sort(order_.begin(), order_.end(), [this](int a, int b) {
    const std::uint64_t ka = key_[static_cast<std::size_t>(a)], kb = key_[static_cast<std::size_t>(b)];
    return ka < kb || (ka == kb && a < b);
  });

  // 3. Occupied cells and their runs.
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint64_t key = key_[static_cast<std::size_t>(order_[s])];
    if (cell_key_.empty() || cell_key_.back() != key) {
      cell_key_.push_back(key);
      cell_start_.push_back(static_cast<int>(s));
    }
  }
  cell_start_.push_back(count);
  count_ = count;

  // 4. Count, prefix sum, fill; each task writes only its own points' entries.
  counts_.assign(n, 0);
  for_ranges(pool, [this](int begin, int end) {
    for (int s = begin; s < end; ++s) {
      const int i = order_[static_cast<std::size_t>(s)];
      int found = 0;
      visit_neighbours(i, [&found](int) { ++found; });
      counts_[static_cast<std::size_t>(i)] = found;
    }
  });
  offsets_.resize(n + 1);
  offsets_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + counts_[i];
  neighbours_.resize(static_cast<std::size_t>(offsets_[n]));
  for_ranges(pool, [this](int begin, int end) {
    for (int s = begin; s < end; ++s) {
      const int i = order_[static_cast<std::size_t>(s)];
      int* out = neighbours_.data() + offsets_[static_cast<std::size_t>(i)];
      visit_neighbours(i, [&out](int j) { *out++ = j; });
    }
  });
  return true;
}

}  // namespace physim::collision
