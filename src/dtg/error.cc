#include "dtg/error.h"

namespace dtg {

namespace {

// The largest cut <= `at` that is not inside a UTF-8 sequence.
std::size_t CharBoundary(std::string_view text, std::size_t at) {
  while (at > 0 && at < text.size() && (static_cast<unsigned char>(text[at]) & 0xC0) == 0x80) --at;
  return at;
}

std::string BoundLine(std::string_view line) {
  if (line.size() <= kMaxErrorLineBytes) return std::string(line);
  std::size_t head = CharBoundary(line, kMaxErrorLineBytes / 2);
  std::size_t tail = CharBoundary(line, line.size() - kMaxErrorLineBytes / 4);
  // Never split a field reference "{@...}": the front ends spell it whole.
  const std::size_t open = line.rfind("{@", head);
  if (open != std::string_view::npos && line.find('}', open) >= head) head = open;
  const std::size_t tail_open = line.rfind("{@", tail);
  if (tail_open != std::string_view::npos && line.find('}', tail_open) >= tail) tail = tail_open;
  return std::string(line.substr(0, head)) + " ... (" + std::to_string(tail - head) +
         " bytes left out) ... " + std::string(line.substr(tail));
}

}  // namespace

std::string BoundErrorLines(const std::string& message) {
  if (message.size() <= kMaxErrorLineBytes) return message;
  std::string out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = message.find('\n', begin);
    out += BoundLine(std::string_view(message).substr(
        begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) break;
    out += '\n';
    begin = end + 1;
  }
  return out;
}

std::string Excerpt(std::string_view text, std::size_t max_chars) {
  if (text.size() <= max_chars) return std::string(text);
  return std::string(text.substr(0, CharBoundary(text, max_chars - 3))) + "...";
}

Error::Error(ErrorKind kind, std::string id, const std::string& message, Reason reason,
             IterationState state, ErrorFacts facts)
    : std::runtime_error(""),
      kind_(kind),
      id_(std::move(id)),
      template_(BoundErrorLines(message)),
      reason_(reason),
      state_(state),
      facts_(std::move(facts)) {
  // what() is the neutral wording, fields by their own names, with the id as the CLI ends its
  // line, so that a C++ caller logging what() has the id to look up (docs/cli.md).
  static_cast<std::runtime_error&>(*this) =
      std::runtime_error(Render(NeutralField) + " [" + id_ + "]");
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

std::string InputField(std::string_view path) {
  if (path.empty() || path.find_first_of("{}") != std::string_view::npos) return "the input";
  return RequestField("", path);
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
  if (ref.field.empty()) return "the input";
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
