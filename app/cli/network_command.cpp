// apscr network: what Cyclone DDS makes of this machine's link configuration (the interface it
// selects and its address, the unicast peers, multicast, the socket buffers), read from
// Cyclone's own trace. Announces nothing.
#include "apscr/link/network_report.hpp"
#include "commands.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace apscr::cli {
namespace {

struct NetworkOptions {
  link::LinkConfig link;
  bool json = false;
};

std::string joined(const std::vector<std::string>& items) {
  if (items.empty()) return "none";
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

void printText(const link::NetworkReport& r) {
  std::cout << "configuration: " << r.config.value << " (" << r.config.source << ")\n"
            << "interface:     " << joined(r.interfaces) << " (address " << r.own_address << ")\n"
            << "found here:    " << joined(r.interfaces_found) << "\n"
            << "peers:         " << joined(r.peers) << "\n"
            << "multicast:     " << (r.multicast ? "allowed" : "off") << "\n"
            << "receive buffer: "
            << (r.receive_buffer_bytes ? std::to_string(*r.receive_buffer_bytes) + " bytes"
                                       : std::string("not stated"))
            << "\n"
            << "max message:   " << r.max_message_size << "\n";
  for (const std::string& w : r.warnings) std::cout << "warning: " << w << "\n";
}

nlohmann::json toJson(const link::NetworkReport& r) {
  nlohmann::json j{{"config", r.config.value},     {"config_source", r.config.source},
                   {"interfaces", r.interfaces},   {"interfaces_found", r.interfaces_found},
                   {"own_address", r.own_address}, {"peers", r.peers},
                   {"multicast", r.multicast},     {"max_message_size", r.max_message_size},
                   {"warnings", r.warnings}};
  j["receive_buffer_bytes"] =
      r.receive_buffer_bytes ? nlohmann::json(*r.receive_buffer_bytes) : nlohmann::json(nullptr);
  return j;
}

int runNetwork(const NetworkOptions& options) {
  const auto report = link::inspectNetwork(options.link);
  if (!report.ok()) {
    std::cerr << "apscr network: " << report.status().message() << "\n";
    return report.status().code() == core::ErrorCode::InvalidArgument ? kExitBadInput : 1;
  }
  if (options.json) {
    std::cout << toJson(*report).dump() << "\n";
  } else {
    printText(*report);
  }
  return kExitOk;
}

}  // namespace

void addNetworkCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<NetworkOptions>();
  CLI::App* cmd = app.add_subcommand(
      "network",
      "Says what Cyclone DDS makes of this machine's link configuration: the interface it\n"
      "selects and its address, the unicast peers it will discover, whether multicast is\n"
      "allowed, the socket receive buffer the kernel gave it, with warnings where one of them\n"
      "would hurt on a plant (robot_link/README.md, \"A real network\"). Starts a DDS domain\n"
      "and stops it again; makes no participant, so announces nothing. Exit 1 when Cyclone\n"
      "refuses the configuration (it says why).\n\n"
      "Examples:\n"
      "  apscr network\n"
      "  APSCR_DDS_INTERFACE=wlan0 APSCR_DDS_PEER=192.168.10.2 \\\n"
      "    apscr network --dds-config /usr/share/apscr/resources/dds/wireless.xml\n"
      "  apscr network --json | jq .interfaces\n");
  cmd->add_option("--domain", options->link.domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  cmd->add_option("--dds-config", options->link.dds_config,
                  "Cyclone DDS configuration file (default: $CYCLONEDDS_URI, else "
                  "resources/dds/loopback.xml)");
  cmd->add_flag("--json", options->json, "one JSON line");
  cmd->callback([options, &exit_code] { exit_code = runNetwork(*options); });
}

}  // namespace apscr::cli
