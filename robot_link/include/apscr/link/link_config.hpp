#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace apscr::link {

/// Thrown when the link cannot be set up (bad configuration, DDS refused to start).
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where and as whom a process joins the robot link.
struct LinkConfig {
  int domain_id = 0;                ///< DDS domain; tests give each test its own
  std::string partition = "apscr";  ///< DDS partition; tests give each test its own
  /// Cyclone DDS configuration file. Empty: $CYCLONEDDS_URI when set, otherwise the project's
  /// loopback configuration (resources/dds/loopback.xml).
  std::filesystem::path dds_config;
  std::string identity;  ///< this participant's name on the link; empty: derived from host and pid
};

/// How the configuration was resolved, for a program's startup message.
struct ResolvedDdsConfig {
  std::string source;  ///< "--dds-config", "CYCLONEDDS_URI" or "default"
  std::string value;   ///< the file or URI used
};
/// Resolves LinkConfig::dds_config as described there. Throws LinkError when the default
/// file cannot be found or a given file does not exist.
[[nodiscard]] ResolvedDdsConfig resolveDdsConfig(const LinkConfig& config);

/// An identity unique to this process: "<prefix>-<host>-<pid>".
[[nodiscard]] std::string defaultIdentity(const std::string& prefix);

}  // namespace apscr::link
