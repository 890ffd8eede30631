#include "apscr/presenter/operator_session.hpp"

#include "apscr/core/text.hpp"
#include "apscr/presenter/command_offers.hpp"
#include "apscr/presenter/robot_clock.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <utility>

namespace apscr::presenter {
namespace {

// A name as an operator types it: well-formed UTF-8 (RFC 3629: no overlong form, no
// surrogate, nothing past U+10FFFF), any script, no control character (C0, DEL, C1), no line
// or paragraph separator and no bidirectional control (either could make a journal line read
// as something else), and something visible. Returns its length in code points, or -1.
int nameLength(const std::string& s) {
  int count = 0;
  bool visible = false;
  for (std::size_t i = 0; i < s.size();) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    std::uint32_t cp = 0;
    int extra = 0;
    unsigned char lo = 0x80;
    unsigned char hi = 0xbf;
    if (b0 < 0x80) {
      cp = b0;
    } else if (b0 >= 0xc2 && b0 <= 0xdf) {
      cp = b0 & 0x1fu;
      extra = 1;
    } else if (b0 >= 0xe0 && b0 <= 0xef) {
      cp = b0 & 0x0fu;
      extra = 2;
      if (b0 == 0xe0) lo = 0xa0;  // overlong
      if (b0 == 0xed) hi = 0x9f;  // surrogates
    } else if (b0 >= 0xf0 && b0 <= 0xf4) {
      cp = b0 & 0x07u;
      extra = 3;
      if (b0 == 0xf0) lo = 0x90;  // overlong
      if (b0 == 0xf4) hi = 0x8f;  // past U+10FFFF
    } else {
      return -1;
    }
    if (i + static_cast<std::size_t>(extra) >= s.size() + (extra == 0 ? 1 : 0)) return -1;
    for (int k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xbf)) return -1;
      cp = (cp << 6) | (b & 0x3fu);
    }
    i += static_cast<std::size_t>(extra) + 1;
    const bool control = cp < 0x20 || (cp >= 0x7f && cp <= 0x9f);
    const bool separator = cp == 0x2028 || cp == 0x2029;
    const bool bidi = cp == 0x061c || cp == 0x200e || cp == 0x200f ||
                      (cp >= 0x202a && cp <= 0x202e) || (cp >= 0x2066 && cp <= 0x2069);
    if (control || separator || bidi) return -1;
    const bool blank = cp == 0x20 || cp == 0xa0 || cp == 0x3000 || cp == 0xfeff ||
                       (cp >= 0x2000 && cp <= 0x200d) || cp == 0x202f || cp == 0x205f;
    visible |= !blank;
    ++count;
  }
  return visible ? count : -1;
}

}  // namespace

std::string stationJournalJson(const StationJournalEntry& e, const std::string& station) {
  const nlohmann::json j{
      {"utc", utcIsoText(e.utc)}, {"what", "note"}, {"text", e.text}, {"station", station}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

core::Status OperatorSession::signIn(const std::string& name, std::int64_t utc) {
  const std::size_t first = name.find_first_not_of(" \t");
  const std::size_t last = name.find_last_not_of(" \t");
  const std::string trimmed =
      first == std::string::npos ? std::string() : name.substr(first, last - first + 1);
  if (trimmed.empty()) {
    return {core::ErrorCode::InvalidArgument,
            text::translate("Operator", "type your name to sign in")};
  }
  const int length = nameLength(trimmed);
  if (length < 0) {
    return {core::ErrorCode::InvalidArgument,
            text::translate("Operator",
                            "the name has a control character, a direction or line mark, nothing "
                            "visible, or is not valid text")};
  }
  if (static_cast<std::size_t>(length) > kMaxName) {
    return {core::ErrorCode::InvalidArgument,
            text::arg(text::translate("Operator", "a name of at most %1 characters, please"),
                      {std::to_string(kMaxName)})};
  }
  if (signedIn()) signOut(utc);
  name_ = trimmed;
  journal_.push_back(
      {utc, text::arg(text::translate("Operator", "%1 signed in at %2"), {name_, station_})});
  return {};
}

void OperatorSession::signOut(std::int64_t utc, const std::string& why) {
  if (!signedIn()) return;
  journal_.push_back(
      {utc, why.empty()
                ? text::arg(text::translate("Operator", "%1 signed out"), {name_})
                : text::arg(text::translate("Operator", "%1 signed out (%2)"), {name_, why})});
  name_.clear();
}

std::string OperatorSession::who() const {
  if (signedIn()) return name_;
  return required_ ? std::string() : station_;
}

std::string OperatorSession::onlyStopWhy() const {
  return who().empty() ? signedOutWhy() : std::string();
}

std::string OperatorSession::text() const {
  if (signedIn()) return text::arg(text::translate("Operator", "Operator: %1"), {name_});
  return required_ ? text::translate("Operator", "Nobody signed in: only the emergency stop works")
                   : text::translate("Operator", "Nobody signed in (not required at this station)");
}

void OperatorSession::note(std::string text, std::int64_t utc) {
  journal_.push_back({utc, std::move(text)});
}

std::vector<StationJournalEntry> OperatorSession::takeJournal() {
  std::vector<StationJournalEntry> out;
  out.swap(journal_);
  return out;
}

}  // namespace apscr::presenter
