#pragma once
// The --version flag every APSCR program has.

#include "apscr/core/version.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

namespace apscr::app {

/// Adds --version, printing "<program> <version>" and exiting 0.
inline void addVersionFlag(CLI::App& cli, const std::string& program) {
  cli.add_flag_callback(
      "--version",
      [program] {
        std::cout << program << " " << core::kVersion << "\n";
        throw CLI::Success();
      },
      "print the version and exit");
}

}  // namespace apscr::app
