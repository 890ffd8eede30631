// libFuzzer: the MCAP reader on arbitrary bytes, opened both ways (summary and scan) and read
// to the end. It may refuse the file or report damage; it must never crash, hang, leak or hit
// undefined behaviour, and what it reads must agree with what it says it has.
#include "apscr/recording/mcap_reader.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using apscr::recording::McapReader;
  using apscr::recording::OpenMode;
  for (const OpenMode mode : {OpenMode::Auto, OpenMode::Scan}) {
    auto reader = McapReader::fromBytes(std::vector<std::uint8_t>(data, data + size), mode, "fuzz");
    if (!reader) continue;
    const auto& s = reader->summary();
    if (s.intact_bytes > s.file_size) __builtin_trap();
    std::uint64_t n = 0;
    std::vector<apscr::recording::Damage> damage;
    (void)reader->readAll(
        [&](const apscr::recording::Channel& c, const apscr::recording::MessageView& m) {
          if (c.id != m.channel_id || m.data.size() > size) __builtin_trap();
          ++n;
          return true;
        },
        &damage);
    // A scan counts only the messages of chunks it could read, and reading them gives them all.
    if (mode == OpenMode::Scan && damage.empty() && n != s.statistics.message_count)
      __builtin_trap();
  }
  return 0;
}
