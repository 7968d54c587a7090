// dtgcal: certify dynamically tuned gyroscopes on a two-axis stand with Earth rate and gravity.
// Exit status (docs/cli.md): 0 success, 2 bad usage or input, 3 the data cannot answer,
// 4 hardware or link failure. No exception leaves main() and none exits 1 (contract).
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_common.h"
#include "dtg/app/version.h"
#include "dtg/error.h"
#include "dtg/input_file.h"
#include "field_flags.h"
#include "hw_cli.h"

namespace {

int Fail(const std::string& message, const std::string& id, int code = 2) {
  std::cerr << "dtgcal: error: " << message << " [" << id << "]\n";
  return code;
}

// The action, with every exception mapped to an exit status of the contract. Readers throw
// dtg::Error with file:line:column; what reaches the other handlers has no place to give.
// The libraries' errors name request fields; they are worded here with `command`'s options.
int RunAction(const std::string& command, const dtg::cli::Action& action) {
  try {
    return action ? action() : 2;
  } catch (const dtg::Error& e) {
    return Fail(dtg::cli::CliMessage(command, e), e.id(), e.exit_code());
  } catch (const std::bad_alloc&) {
    return Fail("out of memory (is an input far larger than a measurement needs?)",
                "cli.out-of-memory");
  } catch (const std::filesystem::filesystem_error& e) {
    return Fail(e.what(), "cli.filesystem");
  } catch (const nlohmann::json::exception& e) {
    // type_error 316: text that is not UTF-8 on its way into a JSON document.
    return Fail(e.what(), e.id == 316 ? "output.encoding" : "cli.json");
  } catch (const std::exception& e) {
    return Fail(std::string("unexpected error: ") + e.what(), "cli.unexpected");
  } catch (...) {
    return Fail("unexpected error", "cli.unexpected");
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Arguments become session names, paths and JSON text: refuse what is not UTF-8 up front.
  for (int i = 1; i < argc; ++i)
    if (dtg::FirstInvalidUtf8(argv[i]) != std::string::npos)
      return Fail("argument " + std::to_string(i) + " is not valid UTF-8", "cli.encoding");
  CLI::App app{
      "dtgcal: certify dynamically tuned gyroscopes (DTG) on a two-axis test stand, using only "
      "Earth rate and gravity as references.\nExit status: 0 success, 2 bad usage or input, "
      "3 the data cannot answer, 4 hardware or link failure."};
  app.require_subcommand(1);
  app.set_version_flag("--version", dtg::app::kSoftwareVersion);
  dtg::cli::Action action;
  // The subcommand is the first argument that is not an option (dtgcal has no top-level option
  // taking a value); when it names a registered command only that one is built.
  std::string wanted;
  for (int i = 1; i < argc && wanted.empty(); ++i)
    if (argv[i][0] != '-') wanted = argv[i];
  bool known = false;
  for (const dtg::cli::RegisteredCommand& c : dtg::cli::CommandRegistry())
    known = known || wanted == c.name;
  if (!wanted.empty() && !known) return Fail(dtg::cli::UnknownSubcommand(wanted), "cli.usage");
  for (const dtg::cli::RegisteredCommand& c : dtg::cli::CommandRegistry())
    if (!known || wanted == c.name) c.registrar(app, &action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return RunAction(wanted, action);
}
