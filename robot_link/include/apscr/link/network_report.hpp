#pragma once

#include "apscr/core/status.hpp"
#include "apscr/link/link_config.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apscr::link {

/// What Cyclone DDS made of a configuration on this machine: the interface it selected and its
/// address, the peers it will discover by unicast, whether it may use multicast, and the socket
/// buffers the kernel gave it. Read from Cyclone's own trace of starting the domain, so it is
/// the effective configuration (environment variables expanded, defaults filled in), not the
/// file's text.
struct NetworkReport {
  ResolvedDdsConfig config;                           ///< which configuration was read
  std::vector<std::string> interfaces_found;          ///< this machine's, as Cyclone lists them
  std::vector<std::string> interfaces;                ///< the ones selected for the link
  std::string own_address;                            ///< e.g. "127.0.0.1"
  bool multicast = true;                              ///< AllowMulticast in effect
  std::vector<std::string> peers;                     ///< unicast discovery addresses
  std::optional<std::uint64_t> receive_buffer_bytes;  ///< the smallest socket receive buffer
  std::string max_message_size;                       ///< as Cyclone states it
  /// What an engineer should look at: multicast allowed, nothing to discover, a small buffer.
  std::vector<std::string> warnings;
};

/// Starts a DDS domain with `config` (domain id and configuration as a program would use
/// them), reads what Cyclone traced and stops it; no participant is made, so nothing is
/// announced. Returns the report, or why Cyclone refused the configuration with the lines of
/// its trace that say so (a missing interface, a buffer the kernel does not allow).
[[nodiscard]] core::Expected<NetworkReport> inspectNetwork(const LinkConfig& config);

}  // namespace apscr::link
