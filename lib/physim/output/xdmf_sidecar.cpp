#include "physim/output/xdmf_sidecar.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "physim/core/errors.hpp"
#include "physim/output/h5_handles.hpp"

namespace physim::output {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPosition = "/particles/points/position/value";
constexpr const char* kVelocity = "/particles/points/velocity/value";
constexpr const char* kTime = "/particles/points/position/time";
constexpr const char* kSprings = "/connectivity/springs";

/// 17 significant digits: reads back as the same double (XDMF readers parse it with strtod).
std::string exact(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

/// A DataItem selecting sample k of a [T][N][3] series.
void slab(std::ostream& out, const std::string& file, const char* dataset, std::int64_t k, std::int64_t t_count,
          std::int64_t n, const char* indent) {
  out << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"1 " << n << " 3\" Type=\"HyperSlab\">\n"
      << indent << "  <DataItem Dimensions=\"3 3\" Format=\"XML\">" << k << " 0 0 1 1 1 1 " << n << " 3</DataItem>\n"
      << indent << "  <DataItem Dimensions=\"" << t_count << ' ' << n
      << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ':' << dataset << "</DataItem>\n"
      << indent << "</DataItem>\n";
}

struct Contents {
  std::int64_t particles = 0;
  std::int64_t springs = 0;
  std::vector<double> times;
  std::vector<const char*> scalars;  ///< per-particle datasets present
};

Contents read_contents(const std::string& h5_path) {
  h5::silence_hdf5_errors();
  const hid_t id = H5Fopen(h5_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw IoError("cannot open '" + h5_path + "': " + h5::take_error_detail());
  h5::File file(id);
  Contents c;
  try {
    if (!h5::has_link(file, kPosition)) return c;
    c.particles = static_cast<std::int64_t>(h5::dataset_dims(file, kPosition).at(1));
    c.times = h5::read_doubles(file, kTime);
    if (h5::has_link(file, kSprings)) c.springs = static_cast<std::int64_t>(h5::dataset_dims(file, kSprings).at(0));
    for (const char* name : {"/particles/points/mass", "/particles/points/radius", "/particles/points/charge"}) {
      if (h5::has_link(file, name)) c.scalars.push_back(name);
    }
  } catch (const h5::H5CallError& error) {
    throw IoError("cannot read '" + h5_path + "': " + error.what());
  }
  return c;
}

/// One temporal collection over every sample.
void write_collection(std::ostream& out, const Contents& c, const std::string& file, bool springs) {
  const auto t_count = static_cast<std::int64_t>(c.times.size());
  out << "    <Grid Name=\"" << (springs ? "springs" : "particles")
      << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::int64_t k = 0; k < t_count; ++k) {
    out << "      <Grid Name=\"" << (springs ? "springs_" : "particles_") << k << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << exact(c.times[static_cast<std::size_t>(k)]) << "\"/>\n";
    if (springs) {
      out << "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << c.springs
          << "\" NodesPerElement=\"2\">\n"
          << "          <DataItem Dimensions=\"" << c.springs << " 2\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">"
          << file << ':' << kSprings << "</DataItem>\n"
          << "        </Topology>\n";
    } else {
      out << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << c.particles
          << "\" NodesPerElement=\"1\"/>\n";
    }
    out << "        <Geometry GeometryType=\"XYZ\">\n";
    slab(out, file, kPosition, k, t_count, c.particles, "          ");
    out << "        </Geometry>\n";
    if (!springs) {
      out << "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
      slab(out, file, kVelocity, k, t_count, c.particles, "          ");
      out << "        </Attribute>\n";
      for (const char* scalar : c.scalars) {
        const std::string name = fs::path(scalar).filename().string();
        out << "        <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
            << "          <DataItem Dimensions=\"" << c.particles
            << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ':' << scalar << "</DataItem>\n"
            << "        </Attribute>\n";
      }
    }
    out << "      </Grid>\n";
  }
  out << "    </Grid>\n";
}

}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  fs::path path(h5_path);
  if (path.extension() == ".h5") path.replace_extension(".xmf");
  else path += ".xmf";
  return path.string();
}

std::string write_xdmf_sidecar(const std::string& h5_path) {
  const Contents c = read_contents(h5_path);
  if (c.particles == 0) return "";

  const std::string target = xdmf_path_for(h5_path);
  const std::string partial = target + ".partial";
  const std::string file = fs::path(h5_path).filename().string();
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot create '" + partial + "'");
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        << "<Xdmf Version=\"2.0\">\n  <Domain>\n";
    write_collection(out, c, file, false);
    if (c.springs > 0) write_collection(out, c, file, true);
    out << "  </Domain>\n</Xdmf>\n";
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(partial, ignored);
      throw IoError("cannot write '" + partial + "'");
    }
  }
  std::error_code error;
  fs::rename(partial, target, error);
  if (error) throw IoError("cannot rename '" + partial + "' to '" + target + "': " + error.message());
  return target;
}

}  // namespace physim::output
