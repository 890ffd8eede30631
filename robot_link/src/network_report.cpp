#include "apscr/link/network_report.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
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

/// The names before each " (index" of "lo (index 1 priority 2), wlan0 (index 3 priority 0)".
std::vector<std::string> selectedNames(std::string_view list) {
  std::vector<std::string> names;
  std::size_t from = 0;
  for (std::size_t at = list.find(" (index"); at != std::string_view::npos;
       at = list.find(" (index", at + 1)) {
    const std::size_t comma = list.rfind(", ", at);
    const std::size_t begin = comma == std::string_view::npos || comma < from ? from : comma + 2;
    names.emplace_back(list.substr(begin, at - begin));
    from = at;
  }
  return names;
}

/// "NAME ADDRESS" for each address of "lo udp/127.0.0.1(q1) eth0 udp/192.0.2.2(q9)" (a name is
/// printed once before all of its addresses).
std::vector<std::string> foundInterfaces(std::string_view list) {
  std::vector<std::string> found;
  std::string name;
  std::size_t pos = 0;
  while (pos < list.size()) {
    const std::size_t space = list.find(' ', pos);
    const std::string_view token =
        list.substr(pos, space == std::string_view::npos ? std::string_view::npos : space - pos);
    if (startsWith(token, "udp/")) {
      const std::string_view address = token.substr(4, token.find('(') - 4);
      found.push_back(name + " " + std::string(address));
    } else if (!token.empty()) {
      name = std::string(token);
    }
    if (space == std::string_view::npos) break;
    pos = space + 1;
  }
  return found;
}

/// The N of "... socket receive buffer size set to N bytes", if the message says so.
std::optional<std::uint64_t> receiveBuffer(std::string_view message) {
  constexpr std::string_view kSetTo = "socket receive buffer size set to ";
  const std::size_t at = message.find(kSetTo);
  if (at == std::string_view::npos) return std::nullopt;
  std::uint64_t bytes = 0;
  std::size_t i = at + kSetTo.size();
  bool digits = false;
  for (; i < message.size() && message[i] >= '0' && message[i] <= '9'; ++i) {
    bytes = bytes * 10 + static_cast<std::uint64_t>(message[i] - '0');
    digits = true;
  }
  if (!digits) return std::nullopt;
  return bytes;
}

void readTrace(const std::string& path, NetworkReport& report, std::vector<std::string>& lines) {
  std::ifstream in(path);
  constexpr std::string_view kPeer = "config: Domain/Discovery/Peers/Peer[@Address]";
  constexpr std::string_view kMulticast = "config: Domain/General/AllowMulticast/#text";
  constexpr std::string_view kMaxMessage = "config: Domain/General/MaxMessageSize/#text";
  for (std::string line; std::getline(in, line);) {
    const std::string message(messageOf(line));
    if (message.empty()) continue;
    if (!startsWith(message, "config: ")) lines.push_back(message);
    if (startsWith(message, "selected interfaces: ")) {
      report.interfaces = selectedNames(std::string_view(message).substr(21));
    } else if (startsWith(message, "interfaces: ")) {
      report.interfaces_found = foundInterfaces(std::string_view(message).substr(12));
    } else if (startsWith(message, "ownip: udp/")) {
      report.own_address = message.substr(11);
    } else if (const auto bytes = receiveBuffer(message)) {
      report.receive_buffer_bytes =
          report.receive_buffer_bytes ? std::min(*report.receive_buffer_bytes, *bytes) : *bytes;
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
