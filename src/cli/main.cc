// dtgcal: certify dynamically tuned gyroscopes on a two-axis stand with Earth rate and gravity.
// Exit status (docs/cli.md): 0 success, 2 bad usage or input, 3 the data cannot answer,
// 4 hardware or link failure. No exception leaves main() and none exits 1 (contract).
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli_common.h"
#include "dtg/app/version.h"
#include "dtg/error.h"
#include "dtg/input_file.h"
#include "field_flags.h"
#include "hw_cli.h"
#include "parse_errors.h"

namespace {

// Every error line is bounded (dtg::kMaxErrorLineBytes), also the texts no dtg::Error carried:
// an exception's what(), CLI11's.
int Fail(const std::string& message, const std::string& id, int code = 2) {
  std::cerr << dtg::BoundErrorLines("dtgcal: error: " + message + " [" + id + "]") << "\n";
  return code;
}

// `dtgcal --help` lists the commands in the order of the lab's day (docs/lab-day.md): acquire on
// the stand, the stand's passport, analyse, report; the tools last. A command not listed here
// (added later) is still listed, under "Other commands".
struct CommandGroup {
  const char* title;
  std::vector<std::string> commands;
};
const std::vector<CommandGroup>& CommandGroups() {
  static const std::vector<CommandGroup> groups = {
      {"Acquire (on the stand, into the session archive)",
       {"run", "certify", "sessions", "archive", "audit", "equipment"}},
      {"The stand (its passport from sessions)", {"passport"}},
      {"Analyse", {"solve", "allan", "plan", "apply"}},
      {"Report (certificates, history, exports)",
       {"report", "keygen", "approve", "verify", "history", "export", "coefficients", "serve"}},
      {"Tools (simulator, emulator, studies)", {"emulator", "simulate", "study"}},
  };
  return groups;
}

// What the parsed subcommand was given, for dtg::cli::FlagOf of a reader's dtg::InputField.
void RecordGivenOptions(const CLI::App& app, const std::string& command) {
  const CLI::App* sub = &app;
  while (!sub->get_subcommands().empty()) sub = sub->get_subcommands().front();
  std::vector<std::pair<std::string, std::string>> given;
  for (const CLI::Option* o : sub->get_options()) {
    const std::string name =
        o->get_positional() && o->get_lnames().empty() && o->get_snames().empty()
            ? dtg::cli::FlagOf(command, {o->get_name(true), ""})
            : o->get_name();
    for (const std::string& value : o->results()) given.emplace_back(name, value);
  }
  dtg::cli::RecordGivenValues(std::move(given));
}

// Registers every command, grouped and ordered as CommandGroups() says.
void RegisterAllCommands(CLI::App& app, dtg::cli::Action* action) {
  std::vector<const dtg::cli::RegisteredCommand*> left;
  for (const dtg::cli::RegisteredCommand& c : dtg::cli::CommandRegistry()) left.push_back(&c);
  auto add = [&](const std::string& name, const std::string& group) {
    for (auto it = left.begin(); it != left.end(); ++it)
      if (name == (*it)->name) {
        (*it)->registrar(app, action);
        app.get_subcommand(name)->group(group);
        left.erase(it);
        return;
      }
  };
  for (const CommandGroup& g : CommandGroups())
    for (const std::string& name : g.commands) add(name, g.title);
  while (!left.empty()) add(left.front()->name, "Other commands");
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

// Every command that writes a file says in its --help that `-` is standard output (the file
// options' own texts would repeat it a hundred times).
void MentionStandardOutput(CLI::App& app) {
  static const std::set<std::string> kFileOutputs = {"json",       "csv",  "samples-out", "samples",
                                                     "truth-json", "plot", "out"};
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    MentionStandardOutput(*sub);
    bool writes = false;
    for (const CLI::Option* o : sub->get_options())
      for (const std::string& name : o->get_lnames()) writes = writes || kFileOutputs.count(name);
    if (writes)
      sub->footer(
          "An output FILE (not a directory) may be '-' for standard output; outputs are "
          "written atomically and never overwrite each other or an input (docs/cli.md, "
          "Conventions).");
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
  app.footer(
      "The lab's day, command by command: docs/lab-day.md. Every command and option: docs/cli.md, "
      "or dtgcal COMMAND --help.");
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
  if (known) {
    for (const dtg::cli::RegisteredCommand& c : dtg::cli::CommandRegistry())
      if (wanted == c.name) c.registrar(app, &action);
  } else {
    RegisterAllCommands(app, &action);
  }
  MentionStandardOutput(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    const dtg::cli::ParseFailure failure = dtg::cli::DescribeParseError(app, e);
    return Fail(failure.message, failure.id);
  }
  RecordGivenOptions(app, wanted);
  return RunAction(wanted, action);
}
