#pragma once
// --security DIR --security-identity NAME: every program that joins the link takes them.

#include "apscr/link/link_config.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace apscr::app {

/// Adds the two options to `cmd`; once parsed, `config.security` holds NAME's files in DIR.
/// `config` must outlive the parse.
inline void addSecurityOptions(CLI::App* cmd, link::LinkConfig& config) {
  auto dir = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>();
  CLI::Option* d =
      cmd->add_option("--security", *dir,
                      "DDS Security: this host's bundle, DIR/NAME/ of scripts/make_pki.sh (the "
                      "CA certificates, governance, permissions, this host's certificate and "
                      "key)");
  CLI::Option* n =
      cmd->add_option("--security-identity", *name,
                      "DDS Security: this participant's name in that folder (NAME_cert.pem)");
  d->needs(n);
  n->needs(d);
  cmd->parse_complete_callback([dir, name, &config] {
    if (!dir->empty()) config.security = link::securityFromDirectory(*dir, *name);
  });
}

}  // namespace apscr::app
