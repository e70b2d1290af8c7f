#include "physim/sweep/manifest.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include "physim/core/errors.hpp"

namespace physim::sweep {
namespace {

constexpr std::string_view kMagic = "# physim sweep manifest 1";

bool has_control_characters(const std::string& text) {
  return text.find_first_of("\t\n\r") != std::string::npos;
}

/// "a,[1,2],{x: 1, y: 2}" -> {"a", "[1,2]", "{x: 1, y: 2}"}; empty on unbalanced brackets.
bool split_values(const std::string& text, std::vector<std::string>& values) {
  int depth = 0;
  std::string current;
  for (const char c : text) {
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (depth < 0) return false;
    if (c == ',' && depth == 0) {
      values.push_back(current);
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  values.push_back(current);
  return depth == 0;
}

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(' ');
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(' ');
  return text.substr(begin, end - begin + 1);
}

}  // namespace

GridAxis parse_grid_axis(const std::string& text) {
  const auto equals = text.find('=');
  const std::string where = "--grid '" + text + "': ";
  if (equals == std::string::npos || equals == 0) {
    throw UsageError(where + "expected KEY=V1,V2,... (e.g. --grid solver.rtol=1e-4,1e-6)");
  }
  if (has_control_characters(text)) throw UsageError(where + "tabs and newlines cannot appear in a manifest");
  GridAxis axis;
  axis.key = trim(text.substr(0, equals));
  std::vector<std::string> raw;
  if (!split_values(text.substr(equals + 1), raw)) throw UsageError(where + "unbalanced [ ] or { }");
  for (const std::string& value : raw) {
    const std::string v = trim(value);
    if (v.empty()) throw UsageError(where + "an empty value (two commas in a row, or a trailing comma)");
    axis.values.push_back(v);
  }
  return axis;
}

Manifest make_manifest(const std::string& scene, const std::string& scene_sha256, const std::string& stem,
                       const std::vector<std::string>& base_overrides, const std::vector<GridAxis>& axes,
                       const std::string& output_dir) {
  if (axes.empty()) throw UsageError("physim sweep needs at least one --grid KEY=V1,V2,...");
  std::set<std::string> keys;
  for (const GridAxis& axis : axes) {
    if (!keys.insert(axis.key).second) throw UsageError("--grid " + axis.key + " is given twice: merge its values");
  }
  for (const std::string& o : base_overrides) {
    if (has_control_characters(o)) throw UsageError("--set '" + o + "': tabs and newlines cannot appear in a manifest");
  }

  Manifest manifest;
  manifest.scene = scene;
  manifest.scene_sha256 = scene_sha256;
  for (const GridAxis& axis : axes) manifest.grid_keys.push_back(axis.key);

  // The product, last axis fastest: a mixed-radix counter over the value lists.
  std::int64_t count = 1;
  for (const GridAxis& axis : axes) {
    count *= static_cast<std::int64_t>(axis.values.size());
    if (count > 10'000'000) throw UsageError("the sweep has more than 10^7 points: split it");
  }
  const std::size_t width = std::to_string(count - 1).size();
  std::vector<std::size_t> digit(axes.size(), 0);
  for (std::int64_t index = 0; index < count; ++index) {
    SweepPoint point;
    point.index = index;
    std::string number = std::to_string(index);
    number.insert(0, width - number.size(), '0');
    point.output = (output_dir.empty() ? std::string() : output_dir + "/") + stem + "_" + number + ".h5";
    point.overrides = base_overrides;
    for (std::size_t a = 0; a < axes.size(); ++a) point.overrides.push_back(axes[a].key + "=" + axes[a].values[digit[a]]);
    manifest.points.push_back(std::move(point));
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++digit[a] < axes[a].values.size()) break;
      digit[a] = 0;
    }
  }
  return manifest;
}

std::string format_manifest(const Manifest& manifest) {
  std::ostringstream out;
  out << kMagic << '\n' << "# scene: " << manifest.scene << '\n' << "# scene_sha256: " << manifest.scene_sha256 << '\n';
  for (const std::string& key : manifest.grid_keys) out << "# grid: " << key << '\n';
  out << "# columns: index output overrides...\n";
  for (const SweepPoint& point : manifest.points) {
    out << point.index << '\t' << point.output;
    for (const std::string& o : point.overrides) out << '\t' << o;
    out << '\n';
  }
  return out.str();
}

Manifest parse_manifest(const std::string& text, const std::string& path) {
  Manifest manifest;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  const auto fail = [&](const std::string& what) -> UsageError {
    return UsageError(path + ":" + std::to_string(number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) {
      if (line != kMagic) throw fail("not a physim sweep manifest (expected '" + std::string(kMagic) + "')");
      continue;
    }
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto header = [&](std::string_view name, std::string& value) {
        const std::string prefix = "# " + std::string(name) + ": ";
        if (line.rfind(prefix, 0) != 0) return false;
        value = line.substr(prefix.size());
        return true;
      };
      std::string value;
      if (header("scene", value)) manifest.scene = value;
      else if (header("scene_sha256", value)) manifest.scene_sha256 = value;
      else if (header("grid", value)) manifest.grid_keys.push_back(value);
      continue;
    }
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, '\t');) fields.push_back(cell);
    if (fields.size() < 2) throw fail("expected INDEX<TAB>OUTPUT<TAB>OVERRIDE...");
    SweepPoint point;
    try {
      std::size_t used = 0;
      point.index = std::stoll(fields[0], &used);
      if (used != fields[0].size()) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw fail("the index '" + fields[0] + "' is not an integer");
    }
    if (point.index != static_cast<std::int64_t>(manifest.points.size())) {
      throw fail("index " + fields[0] + " out of order (expected " + std::to_string(manifest.points.size()) + ")");
    }
    point.output = fields[1];
    point.overrides.assign(fields.begin() + 2, fields.end());
    manifest.points.push_back(std::move(point));
  }
  if (number == 0) throw UsageError(path + ": empty file, not a physim sweep manifest");
  if (manifest.scene.empty() || manifest.scene_sha256.empty()) throw UsageError(path + ": no '# scene:' or '# scene_sha256:' header");
  return manifest;
}

Manifest read_manifest(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError("cannot read sweep manifest '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return parse_manifest(text.str(), path);
}

std::string override_value(const SweepPoint& point, const std::string& key) {
  // The last assignment wins, as with repeated --set.
  std::string value;
  for (const std::string& o : point.overrides) {
    if (o.size() > key.size() && o.compare(0, key.size(), key) == 0 && o[key.size()] == '=') value = o.substr(key.size() + 1);
  }
  return value;
}

}  // namespace physim::sweep
