// Pieces shared by the subcommands: site options, error reporting.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dtg/app/session_site.h"
#include "dtg/app/site_spec.h"
#include "dtg/output_set.h"
#include "dtg/site.h"

namespace dtg::cli {

// A subcommand registers its options and sets the action to run after parsing.
using Action = std::function<int()>;
using CommandRegistrar = void (*)(CLI::App& app, Action* action);

// Each *_command.cc holds one `const CommandRegistration r("name", &RegisterX);`. main() adds
// only the subcommand named on the command line when there is one (building every
// subcommand's options costs ~0.8 ms of a ~17 ms `dtgcal solve`), else all of them (--help,
// typos: CLI11 then lists or suggests them).
struct RegisteredCommand {
  const char* name;
  CommandRegistrar registrar;
};
std::vector<RegisteredCommand>& CommandRegistry();
struct CommandRegistration {
  CommandRegistration(const char* name, CommandRegistrar r) {
    CommandRegistry().push_back({name, r});
  }
};

// The name of `names` nearest to `word` (Levenshtein distance) within two edits; empty when none
// is that near.
std::string NearestName(const std::string& word, const std::vector<std::string>& names);

// "unknown subcommand 'certfy' (did you mean certify?)": the nearest registered name within two
// edits, else the list of subcommands.
std::string UnknownSubcommand(const std::string& name);

// --lat DEG (decimal or DMS) [--height M] | --site FILE.yaml bound to `site`.
void RegisterSiteOptions(CLI::App* app, app::SiteSpec* site);

// The site options of a subcommand; Resolve() throws dtg::Error (bad input) naming the option
// when neither or both are given.
struct SiteOptions : app::SiteSpec {
  void Register(CLI::App* app) { RegisterSiteOptions(app, this); }
};

using app::SiteJson;

// Where a command's own text (a result table, "wrote ...") goes: standard output, unless an output
// file was given as `-` and standard output carries its bytes; then standard error, so that
// `dtgcal solve M.csv --json - | jq` reads nothing but the JSON.
inline std::ostream& TextOut() { return StandardOutputIsData() ? std::cerr : std::cout; }

}  // namespace dtg::cli
