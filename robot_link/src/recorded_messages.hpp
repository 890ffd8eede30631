#pragma once

// Reading one topic's messages back out of a recording, decoded as the link's generated
// structs (private to robot_link: session_export.cpp and link_monitor.cpp).

#include "apscr/link/session_export.hpp"
#include "cdr.hpp"
#include "dds_participant.hpp"

#include <memory>
#include <string>
#include <vector>

namespace apscr::link::detail {

/// Every message of `topic`, decoded as `Msg` and handed to `fn(msg, log_time)`, which returns
/// 1 (handed), 0 (decoded, but its fields were refused: counted as undecodable) or 2 (handed,
/// and stop). A message that does not decode is counted and skipped; damaged chunks are skipped
/// and listed in `damage` (when given).
template <typename Msg, typename Fn>
core::Expected<ExportCount> forEachRecorded(const recording::McapReader& reader, Topic topic,
                                            Fn&& fn, std::vector<recording::Damage>* damage) {
  ExportCount count;
  const std::string name = topicName(topic);
  const dds_topic_descriptor_t* desc = topicDescriptor(topic);
  auto msg = std::make_unique<Msg>();  // a frame is 76 kB: never on the stack
  std::vector<std::uint8_t> scratch;
  const core::Status st = reader.readAll(
      [&](const recording::Channel& c, const recording::MessageView& m) {
        if (c.topic != name) return true;
        if (!decodeCdrAs(desc, m.data, *msg, scratch)) {
          ++count.undecodable;
          return true;
        }
        switch (fn(*msg, m.log_time)) {
          case 1: ++count.handed; return true;
          case 0: ++count.undecodable; return true;
          default: ++count.handed; return false;
        }
      },
      damage);
  if (!st.ok()) return st;
  return count;
}

}  // namespace apscr::link::detail
