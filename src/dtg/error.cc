#include "dtg/error.h"

namespace dtg {

Error::Error(ErrorKind kind, std::string id, const std::string& message, Reason reason,
             IterationState state, ErrorFacts facts)
    : std::runtime_error(""),
      kind_(kind),
      id_(std::move(id)),
      template_(message),
      reason_(reason),
      state_(state),
      facts_(std::move(facts)) {
  // what() is the neutral wording: fields by their own names.
  static_cast<std::runtime_error&>(*this) = std::runtime_error(Render(NeutralField));
}

std::string Error::Render(const FieldSpeller& spell) const {
  std::string text = SpellFields(template_, spell);
  bool first = true;
  for (const Remedy& r : facts_.remedies) {
    if (template_.find(RequestField(r.field, r.value)) != std::string::npos)
      continue;  // named already
    text += (first ? "; would help: " : ", ") + spell(r);
    first = false;
  }
  return text;
}

std::string RequestField(std::string_view name, std::string_view value) {
  std::string token = "{@" + std::string(name);
  if (!value.empty()) token += "=" + std::string(value);
  return token + "}";
}

std::string SpellFields(const std::string& message, const FieldSpeller& spell) {
  std::string out;
  out.reserve(message.size());
  std::size_t at = 0;
  while (true) {
    const std::size_t open = message.find("{@", at);
    const std::size_t close = open == std::string::npos ? open : message.find('}', open);
    if (close == std::string::npos) break;
    out.append(message, at, open - at);
    const std::string token = message.substr(open + 2, close - open - 2);
    const std::size_t eq = token.find('=');
    out += eq == std::string::npos ? spell({token, ""})
                                   : spell({token.substr(0, eq), token.substr(eq + 1)});
    at = close + 1;
  }
  out.append(message, at, std::string::npos);
  return out;
}

std::string NeutralField(const FieldRef& ref) {
  return ref.value.empty() ? ref.field : ref.field + "=" + ref.value;
}

std::string Where(const std::string& file, int line, int column) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && column > 0) s += ":" + std::to_string(column);
  return s;
}

void ThrowBadInput(const std::string& id, const std::string& message) {
  throw Error(ErrorKind::kBadInput, id, message);
}

void ThrowBadField(const std::string& id, const std::string& message, ErrorFacts facts) {
  throw Error(ErrorKind::kBadInput, id, message, Reason::kUnspecified, {}, std::move(facts));
}

void ThrowUnanswerable(const std::string& id, const std::string& message, Reason reason,
                       IterationState state, std::vector<Remedy> remedies) {
  ErrorFacts facts;
  facts.remedies = std::move(remedies);
  throw Error(ErrorKind::kUnanswerable, id, message, reason, state, std::move(facts));
}

}  // namespace dtg
