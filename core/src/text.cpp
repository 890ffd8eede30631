#include "apscr/core/text.hpp"

#include <atomic>
#include <cstddef>
#include <vector>

namespace apscr::text {
namespace {
std::atomic<Translator> g_translator{nullptr};
}  // namespace

void setTranslator(Translator translator) { g_translator.store(translator); }

std::string translate(const char* context, const char* source) {
  const Translator t = g_translator.load(std::memory_order_relaxed);
  if (t != nullptr) {
    if (std::string shown = t(context, source); !shown.empty()) return shown;
  }
  return source;
}

std::string arg(std::string_view pattern, std::initializer_list<std::string_view> args) {
  const std::vector<std::string_view> a(args);
  std::string out;
  out.reserve(pattern.size() + 16 * a.size());
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c == '%' && i + 1 < pattern.size()) {
      const char n = pattern[i + 1];
      if (n == '%') {
        out += '%';
        ++i;
        continue;
      }
      if (n >= '1' && n <= '9' && static_cast<std::size_t>(n - '1') < a.size()) {
        out += a[static_cast<std::size_t>(n - '1')];
        ++i;
        continue;
      }
    }
    out += c;
  }
  return out;
}

}  // namespace apscr::text
