// apscr: the command line for localization, calibration, recording and inspection.
#include "apscr/core/version.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App cli{
      "apscr: command-line tools of the APSCR gas-cutting robot.\n\n"
      "Examples:\n"
      "  apscr --version\n"
      "  apscr --help\n",
      "apscr"};
  cli.add_flag_callback(
      "--version",
      [] {
        std::cout << "apscr " << apscr::core::kVersion << "\n";
        throw CLI::Success();
      },
      "print the version and exit");
  cli.require_subcommand(0, 1);
  CLI11_PARSE(cli, argc, argv);
  if (cli.get_subcommands().empty()) {
    std::cout << cli.help();
  }
  return 0;
}
