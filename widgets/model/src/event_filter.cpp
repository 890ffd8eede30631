#include "apscr/widgets/model/event_filter.hpp"

#include <algorithm>
#include <cctype>

namespace apscr::widgets::model {

bool eventMatches(const EventFilter& filter, core::RobotEventKind kind, std::string_view text) {
  if (filter.kind && *filter.kind != kind) return false;
  if (filter.text.empty()) return true;
  const auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  return std::search(text.begin(), text.end(), filter.text.begin(), filter.text.end(),
                     [&](char a, char b) { return lower(a) == lower(b); }) != text.end();
}

}  // namespace apscr::widgets::model
