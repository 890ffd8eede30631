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

/// DDS Security (OMG DDS Security 1.1 through Cyclone's plugins): the files of one
/// participant, all of them or none. scripts/make_pki.sh makes them; robot_link/README.md
/// says what each role may do.
struct LinkSecurity {
  std::filesystem::path identity_ca;           ///< PEM: the CA that signs identities
  std::filesystem::path identity_certificate;  ///< PEM: this participant's, signed by it
  std::filesystem::path private_key;           ///< PEM: its key
  std::filesystem::path permissions_ca;  ///< PEM: the CA that signs governance and permissions
  std::filesystem::path governance;      ///< S/MIME signed by the permissions CA
  std::filesystem::path permissions;     ///< S/MIME signed by the permissions CA
  [[nodiscard]] bool enabled() const { return !identity_certificate.empty(); }
};

/// The files of participant `name` in a directory made by scripts/make_pki.sh (not checked
/// here: joining the link says which one is missing or refused).
[[nodiscard]] LinkSecurity securityFromDirectory(const std::filesystem::path& dir,
                                                 const std::string& name);

/// Where and as whom a process joins the robot link.
struct LinkConfig {
  int domain_id = 0;                ///< DDS domain; tests give each test its own
  std::string partition = "apscr";  ///< DDS partition; tests give each test its own
  /// Cyclone DDS configuration file. Empty: $CYCLONEDDS_URI when set, otherwise the project's
  /// loopback configuration (resources/dds/loopback.xml).
  std::filesystem::path dds_config;
  std::string identity;   ///< this participant's name on the link; empty: derived from host and pid
  LinkSecurity security;  ///< off unless set: then no unauthenticated participant sees anything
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
