#include "robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <set>
#include <sstream>

namespace apscr::app {
namespace {

enum class Kind { Value, Path, Flag, List };

struct Key {
  const char* section;  ///< "" for a top-level key
  const char* key;
  const char* option;
  Kind kind;
  const char* note;  ///< the comment --print-config writes beside it
};

// Every key of the file, in the order --print-config writes them. Per-run options (--dry-run,
// --duration, --max-plant-s) stay on the command line: they are not the robot's.
constexpr std::array kKeys{
    Key{"", "sim", "--sim", Kind::Flag, "run against the built-in plant simulator"},
    Key{"hardware", "endpoint", "--hardware", Kind::Value,
        "modbus-tcp:HOST:PORT[,unit=N] or modbus-rtu:DEVICE[,BAUD,8N1,unit=N]"},
    Key{"hardware", "register_map", "--register-map", Kind::Path, "the board's register map"},
    Key{"hardware", "control_tick_ms", "--control-tick-ms", Kind::Value, "2 to 100"},
    Key{"hardware", "max_stall_ms", "--max-stall-ms", Kind::Value,
        "null: the board's watchdog less two ticks"},
    Key{"hardware", "board_is_simulated", "--board-is-simulated", Kind::Flag,
        "the board is apscr-io-sim"},
    Key{"link", "domain", "--domain", Kind::Value, "DDS domain, 0 to 230"},
    Key{"link", "partition", "--partition", Kind::Value, "DDS partition"},
    Key{"link", "dds_config", "--dds-config", Kind::Path,
        "null: $CYCLONEDDS_URI, else resources/dds/loopback.xml"},
    Key{"link", "security_dir", "--security", Kind::Path, "this host's bundle (make_pki.sh)"},
    Key{"link", "security_identity", "--security-identity", Kind::Value, "NAME in that bundle"},
    Key{"link", "insecure", "--insecure", Kind::Flag, "run without DDS Security"},
    Key{"logging", "level", "--log-level", Kind::Value, "debug, info, warning or error"},
    Key{"procedure", "travel_speed_mps", "--speed-mps", Kind::Value, "0.01 to 0.6"},
    Key{"procedure", "start_x_m", "--start-x-m", Kind::Value, "start along the fence"},
    Key{"procedure", "strip", "--strip", Kind::Value, "WIDTHxLENGTHxTHICKNESS, metres"},
    Key{"procedure", "crane_capacity_t", "--crane-capacity", Kind::Value, "tonnes"},
    Key{"procedure", "time_scale", "--time-scale", Kind::Value,
        "plant seconds per real second; 1 on a real board"},
    Key{"procedure", "insertion_table", "--insertion-table", Kind::Path,
        "cutting tables: thickness to tip, oxygen, preheat (CSV)"},
    Key{"procedure", "speed_table", "--speed-table", Kind::Path,
        "cutting tables: thickness to cutting speed (CSV)"},
    Key{"procedure", "steer_gain_per_s", "--steer-gain", Kind::Value, "0.05 to 10"},
    Key{"procedure", "preheat_confirm_timeout_s", "--preheat-confirm-timeout-s", Kind::Value,
        "the operator's go after preheat, 10 to 3600"},
    Key{"procedure", "confirm_each_move", "--confirm-each-move", Kind::Flag,
        "wait for the operator's release-move before each move to the next cut"},
    Key{"safety", "max_sensor_age_ms", "--max-sensor-age-ms", Kind::Value,
        "older readings stop the robot, 5 to 1000"},
    Key{"safety", "max_future_stamp_ms", "--max-future-stamp-ms", Kind::Value, "1 to 100"},
    Key{"safety", "position_disagreement_m", "--position-disagreement-m", Kind::Value,
        "0.005 to 1"},
    Key{"safety", "station_timeout_ms", "--station-timeout-ms", Kind::Value,
        "no heartbeat this long: link lost, 100 to 5000"},
    Key{"safety", "ignition_attempts", "--ignition-attempts", Kind::Value,
        "per cut before a lockout, 1 to 10"},
    Key{"safety", "purge_s", "--purge-s", Kind::Value,
        "gas shut after a failed ignition, 1 to 300"},
    Key{"localization", "camera", "--camera", Kind::Path, "upward camera file (OpenCV YAML)"},
    Key{"localization", "landmarks", "--landmarks", Kind::Path,
        "null: the plant's map for the ceiling"},
    Key{"localization", "camera_z_m", "--camera-z", Kind::Value, "0 to 5"},
    Key{"localization", "ceiling_camera", "--ceiling-camera", Kind::Value,
        "sim, aravis-fake, aravis:ID, v4l2:DEV, video:FILE, folder:DIR, mcap:FILE, none"},
    Key{"localization", "forward_camera", "--forward-camera", Kind::Value,
        "sim, tum:DIR, freenect:N, none"},
    Key{"localization", "forward_camera_depth_file", "--forward-camera-depth-file", Kind::Path,
        "freenect: the depth camera's lens"},
    Key{"localization", "forward_camera_baseline", "--forward-camera-baseline", Kind::Value,
        "freenect: X,Y,Z of the depth camera from the colour one"},
    Key{"localization", "forward_camera_file", "--forward-camera-file", Kind::Path,
        "the forward camera's lens (OpenCV YAML)"},
    Key{"localization", "forward_camera_mount", "--forward-camera-mount", Kind::Value,
        "X,Y,Z,TILT_DEG on the robot"},
    Key{"localization", "wheel_noise_along_per_sqrt_m", "--wheel-noise-along-sqrt", Kind::Value,
        "m per sqrt m"},
    Key{"localization", "wheel_noise_along_per_m", "--wheel-noise-along", Kind::Value,
        "the filter's wheel model, m per m"},
    Key{"localization", "wheel_noise_across_per_m", "--wheel-noise-across", Kind::Value, "m per m"},
    Key{"localization", "wheel_noise_yaw_per_m", "--wheel-noise-yaw", Kind::Value, "rad per m"},
    Key{"localization", "ceiling_fps", "--ceiling-fps", Kind::Value,
        "free-running camera, 1 to 120"},
    Key{"localization", "camera_every", "--camera-every", Kind::Value, "ticks, 0: no camera"},
    Key{"localization", "forward_camera_every", "--forward-camera-every", Kind::Value,
        "ticks, 0: wheels alone"},
    Key{"recording", "frames_dir", "--record-frames", Kind::Path,
        "full-resolution frames on the robot's disk (MCAP)"},
    Key{"recording", "ceiling_every_s", "--record-ceiling-every", Kind::Value,
        "0: only around rejected fixes"},
    Key{"recording", "forward_every_s", "--record-forward-every", Kind::Value, "0: none"},
    Key{"recording", "frames_max_mb", "--record-frames-max-mb", Kind::Value,
        "the file's size limit"},
    Key{"recording", "frames_keep_gb", "--record-frames-keep-gb", Kind::Value,
        "the folder's frames-*.mcap over the runs"},
    Key{"simulator", "ceiling", "--ceiling", Kind::Value, "ir or circle"},
    Key{"simulator", "lens", "--sim-lens", Kind::Path, "null: the same as camera"},
    Key{"simulator", "tilt_deg", "--sim-tilt-deg", Kind::Value, "the floor's roll, 0 to 4.5"},
    Key{"simulator", "encoder_scale_error", "--sim-encoder-scale-error", Kind::Value,
        "-0.1 to 0.1"},
    Key{"simulator", "encoder_seed", "--sim-encoder-seed", Kind::Value, "the slip's seed"},
    Key{"simulator", "faults", "--fault", Kind::List, "KIND@CUT:PHASE each"},
};

// Options that go together: when the command line gives one, the file's others are left out
// (the file's --sim beside the command line's --hardware would be a contradiction).
const std::vector<std::set<std::string>>& optionGroups() {
  // What the robot drives and how far it is trusted go together: a command line that names
  // the hardware (or the simulator) takes none of the file's --board-is-simulated or
  // --insecure with it, so a rehearsal's file never labels a real board simulated or its link
  // safe to leave open.
  static const std::vector<std::set<std::string>> groups{
      {"--sim", "--hardware", "--board-is-simulated", "--insecure"},
      {"--security", "--security-identity"}};
  return groups;
}

std::string at(const std::filesystem::path& file, const YAML::Mark& mark) {
  return file.string() + ":" + std::to_string(mark.line + 1);
}

bool onCommandLine(const std::string& option, const std::vector<std::string>& argv) {
  for (std::size_t i = 1; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == option || a.rfind(option + "=", 0) == 0) return true;
  }
  return false;
}

bool groupOnCommandLine(const std::string& option, const std::vector<std::string>& argv) {
  for (const auto& group : optionGroups()) {
    if (group.count(option) == 0) continue;
    for (const auto& other : group) {
      if (onCommandLine(other, argv)) return true;
    }
  }
  return onCommandLine(option, argv);
}

// A relative path is the file's folder's, and only that: a missing file is an error here,
// never a quiet fall-back to a bundled file of the same name (an uncalibrated camera).
std::string resolvePath(const std::string& value, const std::filesystem::path& dir,
                        const std::string& where, const std::string& key) {
  std::filesystem::path p(value);
  if (p.is_absolute()) return value;  // as given; the program checks it where it is used
  p = (dir / p).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) {
    throw RobotConfigError(where + ": " + key + ": no such file or folder: " + p.string());
  }
  return p.string();
}

std::string scalarText(const std::string& value) {
  YAML::Emitter out;
  out << value;
  return out.c_str();
}

bool isWholeOption(const std::string& message, const std::string& option) {
  for (std::size_t pos = message.find(option); pos != std::string::npos;
       pos = message.find(option, pos + 1)) {
    const std::size_t end = pos + option.size();
    const bool left_ok = pos == 0 || message[pos - 1] == ' ' || message[pos - 1] == '\'';
    const bool right_ok =
        end >= message.size() || !(std::isalnum(static_cast<unsigned char>(message[end])) ||
                                   message[end] == '-' || message[end] == '_');
    if (left_ok && right_ok) return true;
  }
  return false;
}

}  // namespace

std::vector<ConfigSetting> readRobotConfig(const std::filesystem::path& file) {
  YAML::Node root;
  try {
    std::ifstream in(file);
    if (!in) throw RobotConfigError(file.string() + ": cannot be read");
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw RobotConfigError(file.string() + ":" + std::to_string(e.mark.line + 1) +
                           ": not YAML: " + e.msg);
  }
  if (!root.IsMap()) throw RobotConfigError(file.string() + ": a map of sections expected");
  const YAML::Node version = root["version"];
  if (!version) throw RobotConfigError(file.string() + ": 'version' is missing (this is 1)");
  if (!version.IsScalar() || version.Scalar() != "1") {
    throw RobotConfigError(at(file, version.Mark()) + ": version: this program reads version 1");
  }
  const std::filesystem::path dir = std::filesystem::absolute(file).parent_path();
  std::vector<ConfigSetting> out;
  const auto take = [&](const Key& k, const YAML::Node& name, const YAML::Node& value) {
    const std::string full =
        std::string(k.section).empty() ? std::string(k.key) : std::string(k.section) + "." + k.key;
    const std::string where = at(file, name.Mark());
    if (value.IsNull()) return;  // the program's default
    ConfigSetting s{full, k.option, {}, where};
    switch (k.kind) {
      case Kind::Flag: {
        bool on = false;
        if (!value.IsScalar() || !YAML::convert<bool>::decode(value, on)) {
          throw RobotConfigError(where + ": " + full + ": true or false expected");
        }
        if (!on) return;
        break;
      }
      case Kind::List:
        if (value.IsScalar()) {
          s.values.push_back(value.Scalar());
        } else if (value.IsSequence()) {
          for (const auto& item : value) {
            if (!item.IsScalar()) {
              throw RobotConfigError(at(file, item.Mark()) + ": " + full +
                                     ": a list of single values expected");
            }
            s.values.push_back(item.Scalar());
          }
        } else {
          throw RobotConfigError(where + ": " + full + ": a list expected");
        }
        if (s.values.empty()) return;
        break;
      case Kind::Value:
      case Kind::Path:
        if (!value.IsScalar()) {
          throw RobotConfigError(where + ": " + full + ": a single value expected, not a " +
                                 (value.IsSequence() ? "list" : "map"));
        }
        s.values.push_back(k.kind == Kind::Path ? resolvePath(value.Scalar(), dir, where, full)
                                                : value.Scalar());
        break;
    }
    out.push_back(std::move(s));
  };
  const auto known = [](const std::string& section) {
    std::string list;
    for (const Key& k : kKeys) {
      if (section == k.section) list += (list.empty() ? "" : ", ") + std::string(k.key);
    }
    return list;
  };
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (name == "version") continue;
    const auto top = std::find_if(kKeys.begin(), kKeys.end(), [&](const Key& k) {
      return std::string(k.section).empty() && name == k.key;
    });
    if (top != kKeys.end()) {
      take(*top, it->first, it->second);
      continue;
    }
    const bool section =
        std::any_of(kKeys.begin(), kKeys.end(), [&](const Key& k) { return name == k.section; });
    if (!section) {
      throw RobotConfigError(at(file, it->first.Mark()) + ": unknown key '" + name +
                             "' (known: version, sim, hardware, link, procedure, localization, "
                             "simulator)");
    }
    if (it->second.IsNull()) continue;
    if (!it->second.IsMap()) {
      throw RobotConfigError(at(file, it->second.Mark()) + ": " + name + ": a map expected");
    }
    for (auto kv = it->second.begin(); kv != it->second.end(); ++kv) {
      const std::string key = kv->first.Scalar();
      const auto k = std::find_if(kKeys.begin(), kKeys.end(),
                                  [&](const Key& c) { return name == c.section && key == c.key; });
      if (k == kKeys.end()) {
        throw RobotConfigError(at(file, kv->first.Mark()) + ": unknown key '" + name + "." + key +
                               "' (" + name + " has " + known(name) + ")");
      }
      take(*k, kv->first, kv->second);
    }
  }
  return out;
}

std::vector<std::string> mergeConfig(const std::vector<ConfigSetting>& settings,
                                     const std::vector<std::string>& argv) {
  std::vector<std::string> out;
  if (!argv.empty()) out.push_back(argv[0]);
  for (const ConfigSetting& s : settings) {
    if (groupOnCommandLine(s.option, argv)) continue;  // the command line overrides
    if (s.values.empty()) {
      out.push_back(s.option);
    } else {
      for (const std::string& v : s.values) {
        out.push_back(s.option);
        out.push_back(v);
      }
    }
  }
  out.insert(out.end(), argv.begin() + (argv.empty() ? 0 : 1), argv.end());
  return out;
}

std::string explainParseError(const std::string& message,
                              const std::vector<ConfigSetting>& settings,
                              const std::vector<std::string>& argv) {
  for (const ConfigSetting& s : settings) {
    if (groupOnCommandLine(s.option, argv)) continue;
    if (isWholeOption(message, s.option)) return s.where + ": " + s.key + ": " + message;
  }
  return message;
}

std::string printRobotConfig(const CLI::App& app, const std::vector<ConfigSetting>& settings,
                             const std::vector<std::string>& argv) {
  std::ostringstream out;
  out << "# apscr-onboard's effective configuration: apscr-onboard --config FILE reads it back.\n"
         "version: 1\n";
  std::string section = "-";
  for (const Key& k : kKeys) {
    if (section != k.section) {
      section = k.section;
      if (!section.empty()) out << section << ":\n";
    }
    const std::string indent = section.empty() ? "" : "  ";
    const CLI::Option* o = app.get_option_no_throw(k.option);
    if (o == nullptr) continue;
    std::string source = "default";
    if (onCommandLine(k.option, argv)) {
      source = "command line";
    } else {
      for (const ConfigSetting& s : settings) {
        if (s.option == k.option && !groupOnCommandLine(s.option, argv)) source = s.where;
      }
    }
    std::string value;
    if (k.kind == Kind::Flag) {
      // --insecure=false counts as given but says false.
      const bool off =
          !o->results().empty() && (o->results().back() == "false" || o->results().back() == "0");
      value = o->count() > 0 && !off ? "true" : "false";
    } else if (k.kind == Kind::List) {
      value = "[";
      for (std::size_t i = 0; i < o->results().size(); ++i) {
        value += (i ? ", " : "") + scalarText(o->results()[i]);
      }
      value += "]";
    } else if (o->count() > 0 && !o->results().empty()) {
      value = scalarText(o->results().back());
    } else if (!o->get_default_str().empty()) {
      value = scalarText(o->get_default_str());
    } else {
      value = "null";
    }
    out << indent << k.key << ": " << value << "  # " << source << "; " << k.note << "\n";
  }
  return out.str();
}

std::string configFileArgument(const std::vector<std::string>& argv) {
  for (std::size_t i = 1; i < argv.size(); ++i) {
    if (argv[i] == "--config" && i + 1 < argv.size()) return argv[i + 1];
    if (argv[i].rfind("--config=", 0) == 0) return argv[i].substr(9);
  }
  return {};
}

}  // namespace apscr::app
