#include "apscr/presenter/operator_session.hpp"

#include "apscr/presenter/command_offers.hpp"
#include "apscr/presenter/robot_clock.hpp"

#include <nlohmann/json.hpp>

#include <utility>

namespace apscr::presenter {
namespace {

// A name as an operator types it: printable, valid UTF-8 (Korean names among them).
bool validUtf8WithoutControls(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) return false;
    int extra = 0;
    if (c < 0x80) {
      extra = 0;
    } else if ((c & 0xe0) == 0xc0 && c >= 0xc2) {
      extra = 1;
    } else if ((c & 0xf0) == 0xe0) {
      extra = 2;
    } else if ((c & 0xf8) == 0xf0 && c <= 0xf4) {
      extra = 3;
    } else {
      return false;
    }
    if (i + static_cast<std::size_t>(extra) >= s.size()) return false;  // cut short
    for (int k = 1; k <= extra; ++k) {
      if ((static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]) & 0xc0) != 0x80)
        return false;
    }
    i += static_cast<std::size_t>(extra) + 1;
  }
  return true;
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
  if (trimmed.empty()) return {core::ErrorCode::InvalidArgument, "type your name to sign in"};
  if (trimmed.size() > kMaxName) {
    return {core::ErrorCode::InvalidArgument,
            "a name of at most " + std::to_string(kMaxName) + " bytes, please"};
  }
  if (!validUtf8WithoutControls(trimmed)) {
    return {core::ErrorCode::InvalidArgument,
            "the name has a control character or is not valid text"};
  }
  if (signedIn()) signOut(utc);
  name_ = trimmed;
  journal_.push_back({utc, name_ + " signed in at " + station_});
  return {};
}

void OperatorSession::signOut(std::int64_t utc, const std::string& why) {
  if (!signedIn()) return;
  journal_.push_back({utc, name_ + " signed out" + (why.empty() ? "" : " (" + why + ")")});
  name_.clear();
}

std::string OperatorSession::who() const {
  if (signedIn()) return name_;
  return required_ ? std::string() : station_;
}

std::string OperatorSession::onlyStopWhy() const {
  return who().empty() ? std::string(kSignedOutWhy) : std::string();
}

std::string OperatorSession::text() const {
  if (signedIn()) return "Operator: " + name_;
  return required_ ? "Nobody signed in: only the emergency stop works"
                   : "Nobody signed in (not required at this station)";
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
