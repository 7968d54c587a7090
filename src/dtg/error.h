// Project exception for bad input and hardware faults (docs/developing.md rule 7).
// Library code never prints or exits, and speaks no front end's dialect: it throws a kind, a
// stable id and facts (the request field at fault, the value, what is allowed, the unit, the
// request fields that would help). The CLI words them with its flags, Python with its keywords,
// a web page with its form fields (Error::Render); the CLI maps ErrorKind to the exit status of
// docs/cli.md.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dtg {

enum class ErrorKind {
  kBadInput = 2,      // a file, an option or a value is malformed: exit 2
  kUnanswerable = 3,  // singular, unobservable or divergent problem: exit 3
  kHardware = 4,      // hardware or link failure: exit 4
};

// Why the data cannot answer (kUnanswerable), for callers that steer by it (studies count each
// reason) instead of matching ids.
enum class Reason {
  kUnspecified,
  kSingular,      // the method's system is singular (e.g. the seed's 4x4)
  kDiverged,      // an iteration diverged or did not converge
  kUnobservable,  // directions of parameter space the data do not determine
  kInconsistent,  // the residuals are too large for the stated noise (the consistency gate)
};

// What a failed iteration had reached, for callers that report it (studies): 0 when not known.
struct IterationState {
  int iterations = 0;
  double spectral_radius = 0.0;
};

// A request field as a message names it: the field alone ({"lat_deg", ""}: "the latitude") or
// with a value to give it ({"model", "kinematic"}; "true" for a switch, {"allow_unobservable",
// "true"}). Remedies are FieldRefs too: the request fields that would help.
struct FieldRef {
  std::string field;
  std::string value;
};
using Remedy = FieldRef;

// The facts of an error about a request field. Field names are the request structs' member names
// (dtg/app/*_request.h), which are also the Python keywords; empty: the error is not about one
// field (a file's content, the data, the hardware).
struct ErrorFacts {
  std::string field;    // e.g. "lat_deg"
  std::string value;    // the value given, as text: "200"
  std::string allowed;  // what is allowed: "[-90, 90]", "(0, 1)", "analytic, iterative, joint"
  std::string unit;     // of value and allowed: "deg"; empty: none
  std::vector<Remedy> remedies;
};

// How a front end words a field reference: the CLI as the option that fills the field, with its
// value or as a switch (src/cli/field_flags.cc); Python as the keyword, with its value in Python's
// syntax (src/python/bind_errors.cc).
using FieldSpeller = std::function<std::string(const FieldRef& ref)>;

class Error : public std::runtime_error {
 public:
  // `id` is a stable, greppable identifier such as "csv.missing-column". `message` may refer to
  // request fields as RequestField("name") ("{@name}") or RequestField("name", "value") (...=...);
  // what() is "MESSAGE [ID]", each field by its own name (Render(NeutralField) without the id).
  Error(ErrorKind kind, std::string id, const std::string& message,
        Reason reason = Reason::kUnspecified, IterationState state = {}, ErrorFacts facts = {});
  ErrorKind kind() const { return kind_; }
  const std::string& id() const { return id_; }
  int exit_code() const { return static_cast<int>(kind_); }
  Reason reason() const { return reason_; }
  const IterationState& iteration_state() const { return state_; }
  const ErrorFacts& facts() const { return facts_; }
  // The message with every field reference spelled by `spell`, and the remedies it does not
  // name already appended as "; would help: R1, R2", spelled alike.
  std::string Render(const FieldSpeller& spell) const;
  const std::string& message_template() const { return template_; }

 private:
  ErrorKind kind_;
  std::string id_;
  std::string template_;
  Reason reason_;
  IterationState state_;
  ErrorFacts facts_;
};

// A reference to a request field inside an error message: RequestField("lat_deg") is "{@lat_deg}",
// RequestField("model", "kinematic") "{@model=kinematic}".
std::string RequestField(std::string_view name, std::string_view value = {});
// A reference to the request field that named the input file `path`, for a reader, which knows
// the path but not which field gave it: "{@=PATH}", FieldRef{"", PATH}. The CLI spells it as its
// option that was given that path (--passport), neutrally it is "the input". A path with a brace
// is not made a reference (it would end the token): "the input".
std::string InputField(std::string_view path);
// The message with each Field reference replaced by spell(ref) (the other text unchanged).
std::string SpellFields(const std::string& message, const FieldSpeller& spell);
// The neutral words of what(): "lat_deg", "model=kinematic"; an InputField: "the input".
std::string NeutralField(const FieldRef& ref);

// An input's text as quoted in a message: at most kExcerptChars bytes, cut at a UTF-8 character
// boundary and ended with "..." when longer (a 2 MB field must not make a 2 MB message).
inline constexpr std::size_t kExcerptChars = 80;
std::string Excerpt(std::string_view text, std::size_t max_chars = kExcerptChars);
// Every message line is at most this long: a longer one (input quoted without Excerpt) keeps its
// head and tail around "... (N bytes left out) ...".
inline constexpr std::size_t kMaxErrorLineBytes = 1024;
// `message` with every line longer than kMaxErrorLineBytes cut so (what Error does to its
// message), for the front ends' own texts: a command-line parser's, an exception's what().
std::string BoundErrorLines(const std::string& message);

// "file:line:column: message", the form compilers use, so editors can jump to it.
std::string Where(const std::string& file, int line, int column);

[[noreturn]] void ThrowBadInput(const std::string& id, const std::string& message);
// A bad request field: `message` names it (RequestField(facts.field)) and says what is wrong.
[[noreturn]] void ThrowBadField(const std::string& id, const std::string& message,
                                ErrorFacts facts);
[[noreturn]] void ThrowUnanswerable(const std::string& id, const std::string& message,
                                    Reason reason = Reason::kUnspecified, IterationState state = {},
                                    std::vector<Remedy> remedies = {});

}  // namespace dtg
