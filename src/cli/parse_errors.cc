#include "parse_errors.h"

#include <sstream>
#include <vector>

#include "cli_common.h"
#include "dtg/error.h"
#include "field_flags.h"

namespace dtg::cli {

namespace {

// The subcommand the command line reached: "plan optimize" is plan's optimize.
const CLI::App* DeepestParsed(const CLI::App& app) {
  const CLI::App* at = &app;
  while (!at->get_subcommands().empty()) at = at->get_subcommands().front();
  return at;
}

// "dtgcal plan optimize" as the user types it; "dtgcal" at the top.
std::string CommandPath(const CLI::App* app) {
  std::string path;
  for (const CLI::App* a = app; a && a->get_parent(); a = a->get_parent())
    path = a->get_name() + (path.empty() ? "" : " " + path);
  return path;
}

// Every option name `app` takes: "--method", "-h"; positionals are no options.
std::vector<std::string> OptionNames(const CLI::App* app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app->get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

// The option `typed` (without its "=value") was meant to be: within two edits, else the one option
// it begins (a unit suffix left off: --sample-rate for --sample-rate-hz).
std::string Suggestion(const std::string& typed, const std::vector<std::string>& names) {
  const std::string near = NearestName(typed, names);
  if (!near.empty() || typed.size() < 4) return near;
  std::string prefixed;
  for (const std::string& n : names)
    if (n.compare(0, typed.size(), typed) == 0) {
      if (!prefixed.empty()) return "";  // ambiguous
      prefixed = n;
    }
  return prefixed;
}

const CLI::Option* FindOption(const CLI::App* app, const std::string& name) {
  for (const CLI::Option* o : app->get_options())
    if (o->get_name() == name || o->get_name(true) == name) return o;
  return nullptr;
}

// A positional's name as the command line's messages spell it (field_flags.cc: ARCHIVE).
std::string ArgumentName(const std::string& command, const CLI::Option* o) {
  if (!o || !o->get_positional() || o->nonpositional()) return o ? o->get_name() : "";
  return FlagOf(command.substr(0, command.find(' ')), {o->get_name(true), ""});
}

// What the option is for, from its help: the text up to the first ';' or '.', as an excerpt.
std::string Purpose(const CLI::Option* o) {
  if (!o) return "";
  const std::string& d = o->get_description();
  return Excerpt(d.substr(0, d.find_first_of(";.\n")));
}

std::string Quoted(const std::string& value) { return "'" + Excerpt(value) + "'"; }

ParseFailure Extras(const CLI::App& app, const CLI::App* sub, const std::string& command) {
  const std::string where = command.empty() ? "dtgcal" : command;
  const std::vector<std::string> names = OptionNames(sub);
  std::vector<std::string> options;  // each "--metod (did you mean --method?)"
  std::string arguments;
  for (const std::string& item : app.remaining(true)) {
    if (item.size() > 1 && item[0] == '-' && item != "--") {
      const std::string typed = Excerpt(item.substr(0, item.find('=')));
      const std::string near = Suggestion(typed, names);
      options.push_back(typed + (near.empty() ? "" : " (did you mean " + near + "?)"));
    } else {
      arguments += std::string(arguments.empty() ? "" : ", ") + Quoted(item);
    }
  }
  const std::string help = "dtgcal " + (command.empty() ? "" : command + " ") + "--help";
  if (!options.empty()) {
    std::string list;
    for (const std::string& o : options) list += (list.empty() ? "" : ", ") + o;
    return {where + " has no option" + (options.size() > 1 ? "s " : " ") + list +
                (arguments.empty() ? "" : "; not expected either: " + arguments) + "; " + help +
                " lists its options",
            "cli.option"};
  }
  return {"unexpected argument" +
              std::string(arguments.find(", ") == std::string::npos ? "" : "s") + " " + arguments +
              " to " + where + "; " + help + " says what it takes",
          "cli.usage"};
}

// CLI11's type names, in words.
std::string TypeWords(const CLI::Option* o) {
  const std::string type = o ? o->get_type_name() : "";
  if (type.rfind("UINT", 0) == 0) return "a whole number >= 0";
  if (type.rfind("INT", 0) == 0) return "a whole number";
  if (type.rfind("FLOAT", 0) == 0) return "a number";
  return "a valid value";
}

}  // namespace

ParseFailure DescribeParseError(const CLI::App& app, const CLI::ParseError& e) {
  const CLI::App* sub = DeepestParsed(app);
  const std::string command = CommandPath(sub);
  const std::string help = "dtgcal " + (command.empty() ? "" : command + " ") + "--help";
  // CLI11's texts quote what was typed, of any length: they are taken apart by plain string
  // search (std::regex recurses per character and would overflow the stack on a 2 MB value).
  const std::string text = e.what();
  const std::string name = text.substr(0, text.find(": "));  // "--lat" of "--lat: ..."
  const std::string rest = name.size() < text.size() ? text.substr(name.size() + 2) : "";
  auto ends_with = [&](const std::string& tail) {
    return text.size() >= tail.size() &&
           text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) return Extras(app, sub, command);
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    if (ends_with(" missing") && rest.find(" required ") != std::string::npos) {
      // "--lat: 1 required TEXT missing": the option was last, with nothing after it.
      const std::string purpose = Purpose(FindOption(sub, name));
      return {Excerpt(name) + " needs a value" + (purpose.empty() ? "" : ": " + purpose) + " (" +
                  help + ")",
              "cli.option"};
    }
    if (ends_with(" was given a disallowed flag override"))
      return {Excerpt(text.substr(0, text.find(' '))) + " is a switch and takes no value",
              "cli.option"};
    return {Excerpt(text, 200) + " (" + help + ")", "cli.option"};
  }
  if (dynamic_cast<const CLI::ValidationError*>(&e)) {
    // CLI::IsMember: "--method: analytc not in {analytic,iterative,joint}".
    const std::size_t in = rest.rfind(" not in {");
    if (in != std::string::npos && ends_with("}")) {
      const std::string value = rest.substr(0, in);
      std::vector<std::string> choices;
      std::string listed;
      std::stringstream list(rest.substr(in + 9, rest.size() - in - 10));
      for (std::string c; std::getline(list, c, ',');) {
        choices.push_back(c);
        listed += (listed.empty() ? "" : ", ") + c;
      }
      const std::string near = NearestName(Excerpt(value), choices);
      return {Excerpt(name) + " " + Quoted(value) + " is not one of " + listed +
                  (near.empty() ? "" : " (did you mean " + near + "?)"),
              "cli.option"};
    }
    return {Excerpt(text, 200), "cli.option"};
  }
  if (dynamic_cast<const CLI::ConversionError*>(&e)) {
    static const std::string kConvert = "Could not convert: ";
    if (text.rfind(kConvert, 0) == 0) {
      // "Could not convert: --seed = abc".
      const std::size_t eq = text.find(" = ", kConvert.size());
      const std::string option = text.substr(kConvert.size(), eq - kConvert.size());
      const std::string value = eq == std::string::npos ? "" : text.substr(eq + 3);
      return {
          Excerpt(option) + " " + Quoted(value) + " is not " + TypeWords(FindOption(sub, option)),
          "cli.option"};
    }
    if (ends_with(": too many inputs for a flag") ||
        ends_with(": Should be true/false or a number"))
      return {Excerpt(name) + " is a switch and takes no value", "cli.option"};
    return {Excerpt(text, 200), "cli.option"};
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e)) {
    if (text.rfind("A subcommand", 0) == 0) {
      std::string names;
      for (const CLI::App* s : sub->get_subcommands([](const CLI::App*) { return true; }))
        names += (names.empty() ? "" : ", ") + s->get_name();
      return {(command.empty() ? "dtgcal" : command) + " needs a subcommand: " + names + " (" +
                  help + ")",
              "cli.usage"};
    }
    if (ends_with(" is required")) {
      const std::string option = text.substr(0, text.size() - 12);
      const CLI::Option* o = FindOption(sub, option);
      if (o && o->get_positional() && !o->nonpositional())
        return {ArgumentName(command, o) + " is required (" + help + ")", "cli.usage"};
      const std::string purpose = Purpose(o);
      return {Excerpt(option) + " is required" + (purpose.empty() ? "" : ": " + purpose) + " (" +
                  help + ")",
              "cli.option"};
    }
    return {Excerpt(text, 200) + " (" + help + ")", "cli.option"};
  }
  if (dynamic_cast<const CLI::RequiresError*>(&e) || dynamic_cast<const CLI::ExcludesError*>(&e))
    return {Excerpt(text, 200), "cli.option"};
  return {Excerpt(text, 200) + " (" + help + ")", "cli.usage"};
}

}  // namespace dtg::cli
