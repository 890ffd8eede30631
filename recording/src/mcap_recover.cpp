#include "apscr/recording/mcap_reader.hpp"
#include "apscr/recording/mcap_writer.hpp"

#include <sys/stat.h>

#include <map>

namespace apscr::recording {

using core::ErrorCode;
using core::Status;

Status recover(const std::string& input, const std::string& output, RecoverReport* report,
               const McapReader::Progress& progress) {
  struct stat in_st {};
  struct stat out_st {};
  if (::stat(input.c_str(), &in_st) == 0 && ::stat(output.c_str(), &out_st) == 0 &&
      in_st.st_dev == out_st.st_dev && in_st.st_ino == out_st.st_ino) {
    return Status(ErrorCode::InvalidArgument,
                  "recover: the output " + output + " is the input itself");
  }
  // A scan: every chunk's CRC is checked on the way, and the damage is what was found.
  auto reader = McapReader::open(input, OpenMode::Scan, progress);
  if (!reader) return reader.status();
  const FileSummary& in = reader->summary();
  RecoverReport local;
  RecoverReport& r = report != nullptr ? *report : local;
  r = RecoverReport{};
  r.damage = in.damage;

  WriterOptions options;
  options.profile = in.profile;
  options.library = in.library.empty() ? "apscr recover" : in.library + " (recovered by apscr)";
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
  Status st = reader->readAll(
      [&](const Channel& c, const MessageView& m) {
        failed = w.write(channel_ids.at(c.id), m.sequence, m.log_time, m.publish_time, m.data);
        if (!failed.ok()) return false;
        ++r.messages;
        return true;
      },
      &read_damage);
  if (!st.ok()) return st;
  if (!failed.ok()) return failed;
  // A scan already listed every damaged chunk; reading again finds the same ones.
  return w.close();
}

}  // namespace apscr::recording
