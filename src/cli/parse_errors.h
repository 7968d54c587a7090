// CLI11's parse errors in dtgcal's voice (docs/cli.md, "Error messages and ids"): the one line
// "dtgcal: error: MESSAGE [ID]" and exit 2 of every other refusal, instead of CLI11's own text
// and "Run with --help". An unknown option gets the nearest of its subcommand's own options.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace dtg::cli {

struct ParseFailure {
  std::string message;  // quoting what was typed as excerpts (dtg::Excerpt)
  std::string id;       // cli.option (an option or its value), cli.usage (the command's shape)
};

// What `error`, thrown by app.parse(), means, for the subcommand it concerns (the deepest one
// parsed): an unknown option with "did you mean --method?", a missing value with what the option
// takes, a value CLI11 refused (not a number, not one of the choices: with the nearest choice),
// a required option or argument missing, arguments left over. Not for --help and --version,
// which are no failures (CLI::ParseError::get_exit_code() 0).
ParseFailure DescribeParseError(const CLI::App& app, const CLI::ParseError& error);

}  // namespace dtg::cli
