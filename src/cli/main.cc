// dtgcal: certify dynamically tuned gyroscopes on a two-axis stand with Earth rate and gravity.
// Exit status (docs/cli.md): 0 success, 2 bad usage or input, 3 the data cannot answer,
// 4 hardware or link failure.
#include <exception>
#include <iostream>
#include <string>

#include "cli_common.h"
#include "dtg/app/version.h"
#include "dtg/error.h"
#include "hw_cli.h"

int main(int argc, char** argv) {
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
  for (const dtg::cli::RegisteredCommand& c : dtg::cli::CommandRegistry())
    if (!known || wanted == c.name) c.registrar(app, &action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return action ? action() : 2;
  } catch (const dtg::Error& e) {
    std::cerr << "dtgcal: error: " << e.what() << " [" << e.id() << "]\n";
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::cerr << "dtgcal: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "dtgcal: internal error: " << e.what() << "\n";
    return 1;
  }
}
