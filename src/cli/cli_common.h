// Pieces shared by the subcommands: site options, error reporting.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dtg/site.h"

namespace dtg::cli {

// A subcommand registers its options and sets the action to run after parsing.
using Action = std::function<int()>;
using CommandRegistrar = void (*)(CLI::App& app, Action* action);

// Each *_command.cc holds one `static CommandRegistration r(&RegisterX);`; main() adds them all.
std::vector<CommandRegistrar>& CommandRegistry();
struct CommandRegistration {
  explicit CommandRegistration(CommandRegistrar r) { CommandRegistry().push_back(r); }
};

// --lat DEG (decimal or DMS) [--height M] | --site FILE.yaml, and an optional --g-mps2.
struct SiteOptions {
  std::string latitude_text;
  double height_m = 0.0;
  std::string site_file;
  void Register(CLI::App* app);
  // Throws dtg::Error (bad input) naming the option when neither or both are given.
  Site Resolve() const;
};

nlohmann::ordered_json SiteJson(const Site& site);

}  // namespace dtg::cli
