#include "apscr/core/resources.hpp"

#include <cstdlib>
#include <system_error>

namespace apscr::core {

std::filesystem::path findResource(std::string_view relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto exists = [&](const fs::path& p) { return fs::exists(p, ec); };
  if (const char* dir = std::getenv("APSCR_RESOURCE_DIR"); dir != nullptr && *dir != '\0') {
    if (const fs::path p = fs::path(dir) / relative; exists(p)) return p;
  }
  if (const fs::path exe = fs::read_symlink("/proc/self/exe", ec); !ec) {
    if (const fs::path p = exe.parent_path().parent_path() / "share/apscr/resources" / relative;
        exists(p)) {
      return p;
    }
  }
  if (const fs::path p = fs::path(APSCR_SOURCE_RESOURCE_DIR) / relative; exists(p)) return p;
  return {};
}

}  // namespace apscr::core
