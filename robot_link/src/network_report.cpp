#include "apscr/link/network_report.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string_view>

#include <unistd.h>

namespace apscr::link {
namespace {

/// A trace file of our own, removed when done.
class TraceFile {
 public:
  TraceFile() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "apscr-network-XXXXXX").string();
    const int fd = mkstemp(pattern.data());
    if (fd >= 0) {
      ::close(fd);
      path_ = pattern;
    }
  }
  ~TraceFile() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove(path_, ec);
  }
  TraceFile(const TraceFile&) = delete;
  TraceFile& operator=(const TraceFile&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// The configuration as a program would pass it, with Cyclone's trace of its configuration and
/// start-up written to `trace`.
std::string withTrace(const ResolvedDdsConfig& resolved, const std::string& trace) {
  const std::string tracing =
      "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Tracing>"
      "<Verbosity>config</Verbosity><OutputFile>" +
      trace + "</OutputFile></Tracing></Domain></CycloneDDS>";
  const std::string base =
      resolved.source == "CYCLONEDDS_URI" ? resolved.value : "file://" + resolved.value;
  return base + "," + tracing;
}

/// A trace line's message: what follows "<time> [<domain>] <thread>: ".
std::string_view messageOf(std::string_view line) {
  const std::size_t bracket = line.find("] ");
  if (bracket == std::string_view::npos) return {};
  const std::size_t colon = line.find(": ", bracket);
  if (colon == std::string_view::npos) return {};
  return line.substr(colon + 2);
}

bool startsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

/// The value of a "config: <path>: <value> {<sources>}" line.
std::string configValue(std::string_view message, std::string_view path) {
  std::string_view rest = message.substr(path.size());
  if (!startsWith(rest, ": ")) return {};
  rest.remove_prefix(2);
  const std::size_t brace = rest.rfind(" {");
  return std::string(rest.substr(0, brace));
}

void readTrace(const std::string& path, NetworkReport& report, std::vector<std::string>& lines) {
  std::ifstream in(path);
  const std::regex selected(R"(([^ ,]+) \(index)");
  const std::regex found(R"(([^ ]+) udp/([^ (]+))");
  const std::regex buffer(R"(socket receive buffer size set to ([0-9]+) bytes)");
  constexpr std::string_view kPeer = "config: Domain/Discovery/Peers/Peer[@Address]";
  constexpr std::string_view kMulticast = "config: Domain/General/AllowMulticast/#text";
  constexpr std::string_view kMaxMessage = "config: Domain/General/MaxMessageSize/#text";
  for (std::string line; std::getline(in, line);) {
    const std::string message(messageOf(line));
    if (message.empty()) continue;
    if (!startsWith(message, "config: ")) lines.push_back(message);
    std::smatch m;
    if (startsWith(message, "selected interfaces: ")) {
      const std::string list = message.substr(21);
      for (auto it = std::sregex_iterator(list.begin(), list.end(), selected);
           it != std::sregex_iterator(); ++it) {
        report.interfaces.push_back((*it)[1]);
      }
    } else if (startsWith(message, "interfaces: ")) {
      const std::string list = message.substr(12);
      for (auto it = std::sregex_iterator(list.begin(), list.end(), found);
           it != std::sregex_iterator(); ++it) {
        report.interfaces_found.push_back((*it)[1].str() + " " + (*it)[2].str());
      }
    } else if (startsWith(message, "ownip: udp/")) {
      report.own_address = message.substr(11);
    } else if (std::regex_search(message, m, buffer)) {
      const std::uint64_t bytes = std::stoull(m[1]);
      report.receive_buffer_bytes =
          report.receive_buffer_bytes ? std::min(*report.receive_buffer_bytes, bytes) : bytes;
    } else if (startsWith(message, kPeer)) {
      if (std::string v = configValue(message, kPeer); !v.empty()) report.peers.push_back(v);
    } else if (startsWith(message, kMulticast)) {
      report.multicast = configValue(message, kMulticast) != "false";
    } else if (startsWith(message, kMaxMessage)) {
      report.max_message_size = configValue(message, kMaxMessage);
    }
  }
}

void addWarnings(NetworkReport& report) {
  if (report.multicast) {
    report.warnings.emplace_back(
        "multicast is allowed: on a plant network DDS discovery then reaches every machine of "
        "the segment (resources/dds/wireless.xml turns it off)");
  }
  if (!report.multicast && report.peers.empty()) {
    report.warnings.emplace_back(
        "no peers and no multicast: this side discovers nobody (name the other side's address "
        "in Discovery/Peers)");
  }
  // On loopback (the tests, a robot and station on one machine) the kernel does not drop for
  // want of buffer the way a radio link's bursts do.
  const bool loopback_only =
      !report.interfaces.empty() && std::all_of(report.interfaces.begin(), report.interfaces.end(),
                                                [](const std::string& i) { return i == "lo"; });
  constexpr std::uint64_t kFrameBurstBytes = 4ULL << 20;
  if (!loopback_only && report.receive_buffer_bytes &&
      *report.receive_buffer_bytes < kFrameBurstBytes) {
    report.warnings.emplace_back(
        "socket receive buffer " + std::to_string(*report.receive_buffer_bytes) +
        " bytes: under a second of camera frames (4 MiB); set Internal/SocketReceiveBufferSize "
        "and net.core.rmem_max");
  }
}

}  // namespace

core::Expected<NetworkReport> inspectNetwork(const LinkConfig& config) {
  NetworkReport report;
  try {
    report.config = resolveDdsConfig(config);
  } catch (const LinkError& e) {
    return core::Status(core::ErrorCode::InvalidArgument, e.what());
  }
  const TraceFile trace;
  if (trace.path().empty()) {
    return core::Status(core::ErrorCode::Unavailable,
                        "no temporary file for Cyclone's trace could be made");
  }
  const std::string uri = withTrace(report.config, trace.path());
  const dds_entity_t domain =
      dds_create_domain(static_cast<dds_domainid_t>(config.domain_id), uri.c_str());
  std::vector<std::string> lines;
  if (domain >= 0) dds_delete(domain);  // the trace is complete once the domain is gone
  readTrace(trace.path(), report, lines);
  if (domain < 0) {
    // Cyclone's last words say why (an interface it cannot find, a buffer it cannot get).
    std::string why;
    const std::size_t from = lines.size() > 4 ? lines.size() - 4 : 0;
    for (std::size_t i = from; i < lines.size(); ++i) why += "\n  " + lines[i];
    return core::Status(core::ErrorCode::Unavailable,
                        "Cyclone DDS refused the configuration " + report.config.value + " (" +
                            dds_strretcode(domain) + ")" +
                            (why.empty() ? std::string() : ":" + why));
  }
  addWarnings(report);
  return report;
}

}  // namespace apscr::link
