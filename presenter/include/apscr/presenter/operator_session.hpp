#pragma once

#include "apscr/core/status.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace apscr::presenter {

/// One line of the station's own journal: a sign-in, a command given, who gave it.
struct StationJournalEntry {
  std::int64_t utc = 0;
  std::string text;  ///< "Kim signed in", "COMMAND reset (station#12) by Kim"
};

/// One station journal line as a JSON object ("utc", "what": "note", "text", "station").
[[nodiscard]] std::string stationJournalJson(const StationJournalEntry& e,
                                             const std::string& station);

/// Who is at the desk: an operator signed in by name, or nobody. Where sign-in is required
/// (apscr-station), nobody signed in means nothing but the emergency stop is offered; where
/// it is not (a test, a bench), this station's identity on the link stands for its operator
/// until someone signs in. Qt-free; one thread.
class OperatorSession {
 public:
  static constexpr std::size_t kMaxName = 64;  ///< characters (code points)

  OperatorSession(bool required, std::string station)
      : required_(required), station_(std::move(station)) {}

  /// Signs `name` in (trimmed of spaces); whoever was signed in is signed out first. Refused,
  /// with what is wrong, for an empty or invisible name, one longer than kMaxName characters,
  /// or one with a control character, a line or paragraph separator, a bidirectional control,
  /// or malformed UTF-8 (an overlong form, a surrogate); then whoever was signed in stays.
  [[nodiscard]] core::Status signIn(const std::string& name, std::int64_t utc);
  /// Nobody at the desk now; `why` goes in the journal ("the screen locked").
  void signOut(std::int64_t utc, const std::string& why = {});

  [[nodiscard]] bool required() const { return required_; }
  [[nodiscard]] bool signedIn() const { return !name_.empty(); }
  /// Who commands and acknowledges now: the name signed in, else the station's identity
  /// where sign-in is not required; empty when nobody may.
  [[nodiscard]] std::string who() const;
  /// Empty when commands are offered; else why not (kSignedOutWhy).
  [[nodiscard]] std::string onlyStopWhy() const;
  /// What the station's operator line says: "Operator: Kim", "Nobody signed in: ...". No
  /// identity in it (one long word would widen the window); who() is in its tooltip.
  [[nodiscard]] std::string text() const;

  /// A line for the journal (a command given, by whom), from the window.
  void note(std::string text, std::int64_t utc);
  /// The journal since the last call, oldest first.
  [[nodiscard]] std::vector<StationJournalEntry> takeJournal();

 private:
  bool required_;
  std::string station_;
  std::string name_;
  std::vector<StationJournalEntry> journal_;
};

}  // namespace apscr::presenter
