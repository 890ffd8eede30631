#pragma once
// Private to robot_link: a recorded message's CDR bytes back into the topic's generated type.

#include <dds/dds.h>

#include <cstdint>
#include <span>
#include <vector>

namespace apscr::link::detail {

/// Decodes `bytes` (CDR with its 4-byte encapsulation header, XCDR1 or XCDR2, either byte
/// order) into `sample`, which must be a zeroed object of the descriptor's type; the bytes
/// are checked against the type first (Cyclone's normalize), so corrupt input is refused, not
/// read out of bounds. Our types hold bounded strings and arrays only: nothing to free after.
[[nodiscard]] bool decodeCdr(const dds_topic_descriptor_t* desc,
                             std::span<const std::uint8_t> bytes, void* sample,
                             std::vector<std::uint8_t>& scratch);

/// A generated sample as CDR bytes (XCDR1, little-endian, with the encapsulation header);
/// empty when the sample does not fit its type (a sequence over its bound).
[[nodiscard]] std::vector<std::uint8_t> encodeCdr(const dds_topic_descriptor_t& desc,
                                                  const void* sample);

/// The same into a T (a generated struct).
template <typename T>
[[nodiscard]] bool decodeCdrAs(const dds_topic_descriptor_t* desc,
                               std::span<const std::uint8_t> bytes, T& out,
                               std::vector<std::uint8_t>& scratch) {
  static_assert(std::is_trivially_copyable_v<T>);
  out = T{};
  return desc->m_size == sizeof(T) && decodeCdr(desc, bytes, &out, scratch);
}

}  // namespace apscr::link::detail
