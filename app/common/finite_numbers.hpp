#pragma once
// Every number option of an APSCR program refuses NaN and infinities: CLI11's ranges compare,
// and a NaN compares false with both ends, so `--duration nan` would pass a range and run
// forever.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace apscr::app {

/// A check for one value: refused when it reads as a number that is not finite.
inline CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        // As CLI11 reads it (strtold, then narrowed): a value finite as a long double but
        // past double's range would arrive as an infinity.
        char* end = nullptr;
        const long double value = std::strtold(text.c_str(), &end);
        if (end != text.c_str() && *end == '\0' &&
            (!std::isfinite(value) ||
             std::fabs(value) > static_cast<long double>(std::numeric_limits<double>::max()))) {
          return "'" + text + "' is not a finite number";
        }
        return {};
      },
      "", "finite");
}

/// Adds finiteNumber() to every option of `cli` and its subcommands whose values are FLOATs.
/// Call it after the options are declared, before parsing. The help text is unchanged.
inline void refuseNonFiniteNumbers(CLI::App& cli) {
  for (CLI::Option* option : cli.get_options()) {
    if (option->get_type_name().rfind("FLOAT", 0) == 0) option->check(finiteNumber());
  }
  for (CLI::App* sub : cli.get_subcommands([](CLI::App*) { return true; })) {
    refuseNonFiniteNumbers(*sub);
  }
}

}  // namespace apscr::app
