#include "cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstring>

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
  // discarded: dds_stream_normalize above accepted these bytes for this type, so the read cannot
  // fail.
  (void)dds_stream_read(&is, static_cast<char*>(sample), desc->m_ops);
  dds_istream_fini(&is);
  return true;
}

// A generated sample as CDR bytes: the 4-byte encapsulation header (XCDR1, little-endian),
// then Cyclone's own serialization of the sample.
std::vector<std::uint8_t> encodeCdr(const dds_topic_descriptor_t& desc, const void* sample) {
  dds_ostreamLE_t os{};
  dds_ostreamLE_init(&os, 0, 1);
  if (dds_stream_writeLE(&os, static_cast<const char*>(sample), desc.m_ops) == nullptr) {
    dds_ostreamLE_fini(&os);
    return {};  // the sample does not fit its type (a sequence over its bound)
  }
  std::vector<std::uint8_t> out(4 + os.x.m_index);
  out[0] = 0x00;
  out[1] = 0x01;  // CDR_LE
  if (os.x.m_index > 0) std::memcpy(out.data() + 4, os.x.m_buffer, os.x.m_index);
  dds_ostreamLE_fini(&os);
  return out;
}

}  // namespace apscr::link::detail
