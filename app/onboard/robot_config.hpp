#pragma once
// One configuration file for a robot: `apscr-onboard --config robot.yaml`. Each key of the
// file stands for one of the program's options (the table in robot_config.cpp, the comments in
// resources/robot/); options given on the command line override the file. `--print-config`
// prints the effective configuration in the same format, each value with where it came from.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace apscr::app {

/// A configuration file that cannot be used: the message names the file, the line and the key.
class RobotConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One option set by the file.
struct ConfigSetting {
  std::string key;                  ///< "section.key"
  std::string option;               ///< "--camera-z"
  std::vector<std::string> values;  ///< one for a value, any number for a list, none for a flag
  std::string where;                ///< "robot.yaml:12"
};

/// Reads a robot configuration file (YAML, `version: 1`). Refused (RobotConfigError, naming
/// the file, the line and the key) on a syntax error, an unknown section or key, another
/// version, a list or a map where a single value belongs, or a flag that is not true or false.
/// Relative paths are taken from the file's own folder.
[[nodiscard]] std::vector<ConfigSetting> readRobotConfig(const std::filesystem::path& file);

/// The command line to parse: the program name, then every setting whose option the command
/// line does not give (so the command line overrides the file), then the command line itself.
/// `--config FILE` and `--print-config` themselves are kept for the parser.
[[nodiscard]] std::vector<std::string> mergeConfig(const std::vector<ConfigSetting>& settings,
                                                   const std::vector<std::string>& argv);

/// A parse error of an option the file set, with the file, line and key in front.
[[nodiscard]] std::string explainParseError(const std::string& message,
                                            const std::vector<ConfigSetting>& settings,
                                            const std::vector<std::string>& argv);

/// The effective configuration after parsing, as a file `--config` reads, each value commented
/// with its source (the file's line, the command line, or the program's default).
[[nodiscard]] std::string printRobotConfig(const CLI::App& app,
                                           const std::vector<ConfigSetting>& settings,
                                           const std::vector<std::string>& argv);

/// Finds `--config FILE` (or `--config=FILE`) on the command line; empty when absent.
[[nodiscard]] std::string configFileArgument(const std::vector<std::string>& argv);

}  // namespace apscr::app
