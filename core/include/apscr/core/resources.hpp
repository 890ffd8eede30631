#pragma once

#include <filesystem>
#include <string_view>

namespace apscr::core {

/// Finds a file under resources/ by its relative name ("dds/loopback.xml"). Looks in
/// $APSCR_RESOURCE_DIR, then beside the running executable (../share/apscr/resources), then
/// in the source tree this build was configured from. Returns an empty path when not found.
[[nodiscard]] std::filesystem::path findResource(std::string_view relative);

}  // namespace apscr::core
