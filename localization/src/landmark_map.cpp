#include "apscr/localization/landmark_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace apscr::localization {

std::string_view familyName(LandmarkFamily family) {
  return family == LandmarkFamily::Ir3x3 ? "ir3x3" : "circle4x4";
}

std::optional<LandmarkFamily> parseFamily(std::string_view name) {
  if (name == "ir3x3") return LandmarkFamily::Ir3x3;
  if (name == "circle4x4") return LandmarkFamily::Circle4x4;
  return std::nullopt;
}

Eigen::Vector3d MapLandmark::platePoint(double u, double v) const {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  const double dx = (u - 2.0) * plateUnit();
  const double dy = (v - 2.0) * plateUnit();
  return centre_w + Eigen::Vector3d{c * dx - s * dy, s * dx + c * dy, 0.0};
}

Eigen::Vector3d MapLandmark::ir3x3Point(int i, int j) const { return platePoint(i, j); }

LandmarkMap::LandmarkMap(std::vector<MapLandmark> landmarks) : landmarks_(std::move(landmarks)) {
  std::set<std::pair<int, int>> seen;
  for (const auto& l : landmarks_) {
    if (!seen.emplace(static_cast<int>(l.family), l.id).second) {
      throw MapFileError("duplicate landmark (id " + std::to_string(l.id) + ", family " +
                         std::string(familyName(l.family)) + ")");
    }
  }
}

const MapLandmark* LandmarkMap::find(LandmarkFamily family, int id) const {
  for (const auto& l : landmarks_) {
    if (l.family == family && l.id == id) return &l;
  }
  return nullptr;
}

namespace {

template <typename T>
T field(const YAML::Node& entry, const char* key, const std::string& where) {
  const YAML::Node node = entry[key];
  if (!node) throw MapFileError(where + ": missing field '" + key + "'");
  if (!node.IsScalar()) throw MapFileError(where + ": field '" + key + "' must be a scalar");
  T value{};
  try {
    value = node.as<T>();
  } catch (const YAML::Exception&) {
    throw MapFileError(where + ": field '" + key + "' has the wrong type ('" + node.Scalar() +
                       "')");
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) throw MapFileError(where + ": field '" + key + "' is not finite");
  }
  return value;
}

LandmarkMap fromYaml(const YAML::Node& root, const std::string& origin) {
  if (!root.IsMap() || !root["landmarks"]) {
    throw MapFileError(origin + ": no 'landmarks' list at the top level");
  }
  const YAML::Node list = root["landmarks"];
  if (!list.IsSequence()) throw MapFileError(origin + ": 'landmarks' must be a list");
  std::vector<MapLandmark> out;
  std::set<std::pair<int, int>> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    std::string where = origin + ": landmarks[" + std::to_string(i) + "]";
    if (!e.IsMap()) throw MapFileError(where + ": must be a mapping");
    if (e["id"] && e["id"].IsScalar()) where += " (id " + e["id"].Scalar() + ")";
    MapLandmark l;
    l.id = field<int>(e, "id", where);
    const std::string family = field<std::string>(e, "family", where);
    const auto fam = parseFamily(family);
    if (!fam) throw MapFileError(where + ": unknown family '" + family + "' (ir3x3 or circle4x4)");
    l.family = *fam;
    const int max_id = l.family == LandmarkFamily::Ir3x3 ? 511 : 4095;
    if (l.id < 0 || l.id > max_id) {
      throw MapFileError(where + ": id out of range 0.." + std::to_string(max_id) + " for " +
                         family);
    }
    l.centre_w = {field<double>(e, "x", where), field<double>(e, "y", where),
                  field<double>(e, "z", where)};
    l.yaw_rad = field<double>(e, "yaw_deg", where) * M_PI / 180.0;
    const char* size_key = l.family == LandmarkFamily::Ir3x3 ? "pitch" : "side";
    l.size_m = field<double>(e, size_key, where);
    if (l.size_m <= 0.0) throw MapFileError(where + ": field '" + size_key + "' must be positive");
    if (!seen.emplace(static_cast<int>(l.family), l.id).second) {
      throw MapFileError(where + ": duplicate of an earlier landmark with the same id and family");
    }
    out.push_back(l);
  }
  return LandmarkMap(std::move(out));
}

}  // namespace

LandmarkMap parseLandmarkMap(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw MapFileError(origin + ": not valid YAML: " + e.what());
  }
  return fromYaml(root, origin);
}

LandmarkMap readLandmarkMap(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw MapFileError(path.string() + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseLandmarkMap(ss.str(), path.string());
}

void writeLandmarkMap(const std::filesystem::path& path, const LandmarkMap& map) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap << YAML::Key << "landmarks" << YAML::Value << YAML::BeginSeq;
  for (const auto& l : map.landmarks()) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << l.id;
    out << YAML::Key << "family" << YAML::Value << std::string(familyName(l.family));
    out << YAML::Key << "x" << YAML::Value << l.centre_w.x();
    out << YAML::Key << "y" << YAML::Value << l.centre_w.y();
    out << YAML::Key << "z" << YAML::Value << l.centre_w.z();
    out << YAML::Key << "yaw_deg" << YAML::Value << l.yaw_rad * 180.0 / M_PI;
    out << YAML::Key << (l.family == LandmarkFamily::Ir3x3 ? "pitch" : "side") << YAML::Value
        << l.size_m;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  std::ofstream f(path);
  if (!f) throw MapFileError(path.string() + ": cannot be written");
  f << out.c_str() << "\n";
}

}  // namespace apscr::localization
