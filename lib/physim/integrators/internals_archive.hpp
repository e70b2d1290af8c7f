#pragma once
/// A flat float64 record of an integrator's internals (what its next step
/// depends on beyond t and y: the step-size controller's memory, a cached
/// first-same-as-last stage, a warm start), for checkpoints (sim/checkpoint.hpp).
///
/// Everything is stored as doubles so that a checkpoint is one float64 array:
/// flags as 0/1 and vector lengths as counts, both exact below 2^53. Values are
/// read back in the order they were written; each integrator writes a leading
/// tag (kind and version) so that a record from another method is refused
/// rather than misread.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "physim/core/types.hpp"

namespace physim::integrators {

class InternalsArchive {
 public:
  InternalsArchive() = default;
  explicit InternalsArchive(std::vector<double> values) : values_(std::move(values)) {}

  void put(double value) { values_.push_back(value); }
  void put_flag(bool value) { values_.push_back(value ? 1.0 : 0.0); }
  /// The length, then the elements.
  void put(const VectorXd& vector) {
    values_.push_back(static_cast<double>(vector.size()));
    values_.insert(values_.end(), vector.data(), vector.data() + vector.size());
  }

  /// @throws std::runtime_error when the record ends early.
  double get() {
    if (position_ >= values_.size()) throw std::runtime_error("integrator internals end early");
    return values_[position_++];
  }
  bool get_flag() { return get() != 0.0; }
  /// @throws std::runtime_error on a short record or a length that is not a count.
  void get(VectorXd& vector) {
    const double length = get();
    if (!(length >= 0.0) || length > static_cast<double>(values_.size() - position_) ||
        length != static_cast<double>(static_cast<std::size_t>(length))) {
      throw std::runtime_error("integrator internals hold a bad vector length");
    }
    const auto n = static_cast<std::size_t>(length);
    vector.resize(static_cast<Index>(n));
    for (std::size_t i = 0; i < n; ++i) vector[static_cast<Index>(i)] = values_[position_ + i];
    position_ += n;
  }
  /// Reads the tag written by put(tag); @throws std::runtime_error on another tag.
  void expect(double tag, const char* what) {
    if (get() != tag) throw std::runtime_error(std::string("integrator internals are not those of ") + what);
  }

  const std::vector<double>& values() const { return values_; }
  bool at_end() const { return position_ == values_.size(); }

 private:
  std::vector<double> values_;
  std::size_t position_ = 0;
};

}  // namespace physim::integrators
