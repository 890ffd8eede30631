#include "apscr/recording/mcap_reader.hpp"
#include "apscr/recording/mcap_writer.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>

namespace apscr::recording {

using core::ErrorCode;
using core::Status;

namespace {

/// Writes to `output` the schemas, channels and metadata of `reader`'s file and its messages
/// with log times in [from, to], counting into `r`; `on_message` sees each message's log time.
Status copyInto(const McapReader& reader, const std::string& output, const std::string& library,
                TimeNs from, TimeNs to, bool add_read_damage, RecoverReport* report,
                const std::function<void(TimeNs)>& on_message) {
  const FileSummary& in = reader.summary();
  RecoverReport local;
  RecoverReport& r = report != nullptr ? *report : local;
  r = RecoverReport{};
  r.damage = in.damage;
  WriterOptions options;
  options.profile = in.profile;
  options.library = library;
  auto writer = McapWriter::create(output, options);
  if (!writer) return writer.status();
  McapWriter& w = **writer;

  std::map<std::uint16_t, std::uint16_t> schema_ids;  // input id -> output id
  for (const auto& [id, s] : in.schemas) {
    auto out = w.addSchema(s.name, s.encoding, s.data);
    if (!out) return out.status();
    schema_ids[id] = *out;
  }
  std::map<std::uint16_t, std::uint16_t> channel_ids;
  for (const auto& [id, c] : in.channels) {
    const auto sid = schema_ids.find(c.schema_id);
    auto out = w.addChannel(sid == schema_ids.end() ? 0 : sid->second, c.topic, c.message_encoding,
                            c.metadata);
    if (!out) return out.status();
    channel_ids[id] = *out;
  }
  r.channels = channel_ids.size();
  for (const Metadata& m : in.metadata) {
    if (Status s = w.addMetadata(m.name, m.values); !s.ok()) return s;
  }
  Status failed;
  std::vector<Damage> read_damage;
  Status st = reader.readMessages(
      from, to,
      [&](const Channel& c, const MessageView& m) {
        failed = w.write(channel_ids.at(c.id), m.sequence, m.log_time, m.publish_time, m.data);
        if (!failed.ok()) return false;
        ++r.messages;
        if (on_message) on_message(m.log_time);
        return true;
      },
      &read_damage);
  if (!st.ok()) return st;
  if (!failed.ok()) return failed;
  // Damage found only now (an indexed open does not read every chunk) is reported too.
  for (const Damage& d : add_read_damage ? read_damage : std::vector<Damage>{}) {
    const bool known = std::any_of(r.damage.begin(), r.damage.end(), [&](const Damage& k) {
      return k.offset == d.offset && k.what == d.what;
    });
    if (!known) r.damage.push_back(d);
  }
  return w.close();
}

bool sameFile(const std::string& a, const std::string& b) {
  struct stat a_st {};
  struct stat b_st {};
  return ::stat(a.c_str(), &a_st) == 0 && ::stat(b.c_str(), &b_st) == 0 &&
         a_st.st_dev == b_st.st_dev && a_st.st_ino == b_st.st_ino;
}

}  // namespace

Status recover(const std::string& input, const std::string& output, RecoverReport* report,
               const McapReader::Progress& progress) {
  if (sameFile(input, output)) {
    return Status(ErrorCode::InvalidArgument,
                  "recover: the output " + output + " is the input itself");
  }
  // A scan: every chunk's CRC is checked on the way, and the damage is what was found.
  auto reader = McapReader::open(input, OpenMode::Scan, progress);
  if (!reader) return reader.status();
  const FileSummary& in = reader->summary();
  // A scan already listed every damaged chunk; reading again finds the same ones.
  return copyInto(*reader, output,
                  in.library.empty() ? "apscr recover" : in.library + " (recovered by apscr)", 0,
                  std::numeric_limits<TimeNs>::max(), false, report, {});
}

Status copySlice(const std::string& input, const std::string& output, TimeNs from, TimeNs to,
                 RecoverReport* report, const std::function<void(double)>& progress) {
  if (from > to) {
    return Status(ErrorCode::InvalidArgument, "slice: its start is after its end");
  }
  if (sameFile(input, output)) {
    return Status(ErrorCode::InvalidArgument,
                  "slice: the output " + output + " is the input itself");
  }
  auto reader = McapReader::open(input);
  if (!reader) return reader.status();
  const FileSummary& in = reader->summary();
  const TimeNs first = std::max(from, in.statistics.message_start_time);
  const TimeNs last = std::min(to, in.statistics.message_end_time);
  return copyInto(
      *reader, output,
      in.library.empty() ? "apscr export --slice" : in.library + " (sliced by apscr)", from, to,
      true, report, [&](TimeNs t) {
        if (progress && last > first) {
          progress(static_cast<double>(t - std::min(t, first)) / static_cast<double>(last - first));
        }
      });
}

}  // namespace apscr::recording
