#include "physim/output/trajectory_reader.hpp"

#include <algorithm>

#include "physim/core/errors.hpp"
#include "physim/output/h5_handles.hpp"
#include "physim/output/h5md_paths.hpp"

namespace physim::output {

namespace {

/// Reads sample `i` (a [1][N][R] slab) of the [T][N][R] dataset `path` into `out` (R x N).
template <int R>
void read_slab(hid_t file, const char* path, std::size_t i, Index n, Eigen::Matrix<double, R, Eigen::Dynamic>& out) {
  out.resize(R, n);
  if (n == 0) return;
  h5::Dataset dataset(h5::check_id(H5Dopen2(file, path, H5P_DEFAULT), "H5Dopen2", path));
  h5::Dataspace space(h5::check_id(H5Dget_space(dataset), "H5Dget_space", path));
  const hsize_t start[3] = {i, 0, 0};
  const hsize_t count[3] = {1, static_cast<hsize_t>(n), static_cast<hsize_t>(R)};
  h5::check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr),
            "H5Sselect_hyperslab", path);
  h5::Dataspace memory(h5::check_id(H5Screate_simple(3, count, nullptr), "H5Screate_simple", path));
  // Row-major [N][R] is exactly the column-major R x N layout of out.
  h5::check(H5Dread(dataset, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, out.data()), "H5Dread", path);
}

}  // namespace

struct TrajectoryReader::Impl {
  h5::File file;
};

TrajectoryReader::TrajectoryReader(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  h5::silence_hdf5_errors();
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw IoError("cannot open '" + path + "': " + h5::take_error_detail());
  impl_->file = h5::File(id);
  const hid_t file = impl_->file;
  try {
    if (!h5::has_link(file, h5md::kPhysim) || !h5::has_link(file, h5md::kParameters)) {
      throw IoError("cannot read '" + path + "': not a physim trajectory (no /physim or /parameters group)");
    }
    h5::Group parameters(h5::check_id(H5Gopen2(file, h5md::kParameters, H5P_DEFAULT), "H5Gopen2", h5md::kParameters));
    scene_yaml_ = h5::read_string_attribute(parameters, "scene_yaml");
    scene_path_ = h5::read_string_attribute(parameters, "scene_path");
    scene_sha256_ = h5::read_string_attribute(parameters, "scene_sha256");
    overrides_ = h5::read_string_array_attribute(parameters, "overrides");

    // The clock, and N from the positions' shape.
    if (h5::has_link(file, h5md::kPointsPosition.value)) {
      const std::vector<hsize_t> dims = h5::dataset_dims(file, h5md::kPointsPosition.value);
      if (dims.size() != 3 || dims[2] != 3 || !h5::has_link(file, h5md::kPointsVelocity.value)) {
        throw IoError("cannot read '" + path + "': " + h5md::kPointsPosition.value.c_str() +
                      " is not a [T][N][3] dataset with velocities");
      }
      particle_count_ = static_cast<Index>(dims[1]);
      times_ = h5::read_doubles(file, h5md::kPointsPosition.time);
      // A .partial file may have the clock one flush ahead of the values.
      if (times_.size() > dims[0]) times_.resize(static_cast<std::size_t>(dims[0]));
    } else if (h5::has_link(file, h5md::kBodiesPosition.time)) {
      times_ = h5::read_doubles(file, h5md::kBodiesPosition.time);
    } else if (h5::has_link(file, h5md::kKineticEnergy.time)) {
      times_ = h5::read_doubles(file, h5md::kKineticEnergy.time);
    } else {
      throw IoError("cannot read '" + path + "': it holds no samples (no " + h5md::kPointsPosition.time.c_str() + ")");
    }
    // Rigid bodies: B from their positions' shape; every body element has as
    // many rows as the clock (the writer appends the body row first).
    if (h5::has_link(file, h5md::kBodiesPosition.value)) {
      const std::vector<hsize_t> dims = h5::dataset_dims(file, h5md::kBodiesPosition.value);
      const std::vector<hsize_t> q_dims = h5::dataset_dims(file, h5md::kBodiesOrientation.value);
      if (dims.size() != 3 || dims[2] != 3 || q_dims.size() != 3 || q_dims[2] != 4 || q_dims[1] != dims[1] ||
          !h5::has_link(file, h5md::kBodiesVelocity.value)) {
        throw IoError("cannot read '" + path + "': " + h5md::kBodiesPosition.value.c_str() +
                      " and its orientation are not [T][B][3] and [T][B][4] datasets with velocities");
      }
      body_count_ = static_cast<Index>(dims[1]);
      const hsize_t rows = std::min({dims[0], q_dims[0], h5::dataset_dims(file, h5md::kBodiesVelocity.value).at(0)});
      if (times_.size() > rows) times_.resize(static_cast<std::size_t>(rows));
    }
  } catch (const h5::H5CallError& error) {
    throw IoError("cannot read '" + path + "': " + error.what());
  }
}

TrajectoryReader::~TrajectoryReader() = default;

void TrajectoryReader::read_sample(std::size_t i, Matrix3Xd& x, Matrix3Xd& v) const {
  try {
    read_slab(impl_->file, h5md::kPointsPosition.value, i, particle_count_, x);
    read_slab(impl_->file, h5md::kPointsVelocity.value, i, particle_count_, v);
  } catch (const h5::H5CallError& error) {
    throw IoError("cannot read sample " + std::to_string(i) + " of '" + path_ + "': " + error.what());
  }
}

void TrajectoryReader::read_body_sample(std::size_t i, Matrix3Xd& x, Matrix3Xd& v,
                                        Eigen::Matrix<double, 4, Eigen::Dynamic>& q) const {
  try {
    read_slab(impl_->file, h5md::kBodiesPosition.value, i, body_count_, x);
    read_slab(impl_->file, h5md::kBodiesVelocity.value, i, body_count_, v);
    read_slab(impl_->file, h5md::kBodiesOrientation.value, i, body_count_, q);
  } catch (const h5::H5CallError& error) {
    throw IoError("cannot read rigid-body sample " + std::to_string(i) + " of '" + path_ + "': " + error.what());
  }
}

}  // namespace physim::output
