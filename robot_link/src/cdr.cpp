#include "cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

namespace apscr::link::detail {

bool decodeCdr(const dds_topic_descriptor_t* desc, std::span<const std::uint8_t> bytes,
               void* sample, std::vector<std::uint8_t>& scratch) {
  if (bytes.size() < 4 || bytes.size() > 0x7fffffffu) return false;
  const unsigned id = (unsigned{bytes[0]} << 8) | bytes[1];
  if (id > 0x000b || (id >= 2 && id < 6)) return false;  // not a CDR / XCDR2 encapsulation
  const bool little = (id & 1u) != 0;
  const std::uint32_t xcdr = id < 2 ? 1 : 2;
  scratch.assign(bytes.begin() + 4, bytes.end());
  std::uint32_t off = 0;
  const bool bswap = little != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
  if (dds_stream_normalize_data(reinterpret_cast<char*>(scratch.data()), &off,
                                static_cast<std::uint32_t>(scratch.size()), bswap, xcdr,
                                desc->m_ops) == nullptr) {
    return false;
  }
  dds_istream_t is{};
  dds_istream_init(&is, static_cast<std::uint32_t>(scratch.size()), scratch.data(), xcdr);
  (void)dds_stream_read(&is, static_cast<char*>(sample), desc->m_ops);
  dds_istream_fini(&is);
  return true;
}

}  // namespace apscr::link::detail
