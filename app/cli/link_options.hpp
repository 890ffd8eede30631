#pragma once
// What every command that joins the link shares: its options and Ctrl-C.

#include "apscr/link/link_config.hpp"
#include "security_options.hpp"

#include <CLI/CLI.hpp>

#include <atomic>

namespace apscr::cli {

/// Set by SIGINT/SIGTERM once a link command installed onSignal.
inline std::atomic<bool> g_stop{false};
inline void onSignal(int) { g_stop.store(true); }

struct LinkToolOptions {
  link::LinkConfig link;
  double wait_s = 10.0;  ///< for discovery to match the robot
};

inline void addLinkOptions(CLI::App* cmd, LinkToolOptions& options) {
  cmd->add_option("--domain", options.link.domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  cmd->add_option("--partition", options.link.partition, "DDS partition")->capture_default_str();
  cmd->add_option("--dds-config", options.link.dds_config, "Cyclone DDS configuration file");
  cmd->add_option("--wait", options.wait_s, "seconds to wait for the robot to be discovered")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app::addSecurityOptions(cmd, options.link);
}

}  // namespace apscr::cli
