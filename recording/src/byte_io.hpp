#pragma once
// Little-endian encoding of MCAP's primitive fields, and a bounds-checked cursor to read them.

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace apscr::recording::detail {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Continues a CRC-32 (zlib's, the one MCAP names) over `n` bytes, in pieces zlib's uInt takes.
inline std::uint32_t crc32Update(std::uint32_t crc, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const auto piece = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, p, piece));
    p += piece;
    n -= piece;
  }
  return crc;
}

/// Appends fields to a byte buffer.
class Out {
 public:
  explicit Out(std::vector<std::uint8_t>& buf) : buf_(buf) {}
  template <typename T>
  void put(T v) {
    static_assert(std::is_integral_v<T>);
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      buf_.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
    }
  }
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    buf_.insert(buf_.end(), b, b + n);
  }
  void str(std::string_view s) {
    put(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void strMap(const std::map<std::string, std::string>& m) {
    const std::size_t at = beginLength32();
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
    endLength32(at);
  }
  /// Reserves a u32 byte-length prefix; endLength32 fills it.
  std::size_t beginLength32() {
    put(std::uint32_t{0});
    return buf_.size();
  }
  void endLength32(std::size_t at) {
    const auto n = static_cast<std::uint32_t>(buf_.size() - at);
    for (std::size_t i = 0; i < 4; ++i) buf_[at - 4 + i] = static_cast<std::uint8_t>(n >> (8 * i));
  }
  /// Starts a record (opcode, u64 length); endRecord fills the length.
  std::size_t beginRecord(std::uint8_t opcode) {
    put(opcode);
    put(std::uint64_t{0});
    return buf_.size();
  }
  void endRecord(std::size_t at) {
    const std::uint64_t n = buf_.size() - at;
    for (std::size_t i = 0; i < 8; ++i) buf_[at - 8 + i] = static_cast<std::uint8_t>(n >> (8 * i));
  }

 private:
  std::vector<std::uint8_t>& buf_;
};

/// Reads fields from a byte range; every read checks the bounds and a failed one leaves
/// `ok()` false for good (the caller reports the first field that did not fit).
class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::size_t pos() const { return pos_; }
  [[nodiscard]] std::size_t left() const { return ok_ ? n_ - pos_ : 0; }
  [[nodiscard]] const std::uint8_t* here() const { return p_ + pos_; }

  template <typename T>
  T get() {
    static_assert(std::is_integral_v<T>);
    if (!need(sizeof(T))) return T{};
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= std::uint64_t{p_[pos_ + i]} << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string str() {
    const auto len = get<std::uint32_t>();
    if (!need(len)) return {};
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  /// A u32-prefixed byte string as a view into the range.
  std::string_view bytes32() {
    const auto len = get<std::uint32_t>();
    if (!need(len)) return {};
    std::string_view s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  std::map<std::string, std::string> strMap() {
    std::map<std::string, std::string> m;
    const auto len = get<std::uint32_t>();
    if (!need(len)) return m;
    Cursor inner(p_ + pos_, len);
    while (inner.ok() && inner.left() > 0) {
      std::string k = inner.str();
      std::string v = inner.str();
      if (inner.ok()) m.emplace(std::move(k), std::move(v));
    }
    if (!inner.ok()) ok_ = false;
    pos_ += len;
    return m;
  }
  /// A u32-prefixed map from u16 to u64 (channel message counts, message index offsets).
  std::map<std::uint16_t, std::uint64_t> idMap() {
    std::map<std::uint16_t, std::uint64_t> m;
    const auto len = get<std::uint32_t>();
    if (!need(len)) return m;
    if (len % 10 != 0) {
      ok_ = false;
      return m;
    }
    Cursor inner(p_ + pos_, len);
    while (inner.left() > 0) {
      const auto k = inner.get<std::uint16_t>();
      m[k] = inner.get<std::uint64_t>();
    }
    pos_ += len;
    return m;
  }
  void skip(std::size_t n) {
    if (need(n)) pos_ += n;
  }

 private:
  bool need(std::uint64_t n) {
    if (!ok_ || n > n_ - pos_) {
      ok_ = false;
      return false;
    }
    return true;
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace apscr::recording::detail
