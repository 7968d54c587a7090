// Project exception for bad input and hardware faults (docs/developing.md rule 7).
// Library code never prints or exits; the CLI maps ErrorKind to the exit status of docs/formats.md.
#pragma once

#include <stdexcept>
#include <string>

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

class Error : public std::runtime_error {
 public:
  // `id` is a stable, greppable identifier such as "csv.missing-column".
  Error(ErrorKind kind, std::string id, const std::string& message,
        Reason reason = Reason::kUnspecified, IterationState state = {})
      : std::runtime_error(message),
        kind_(kind),
        id_(std::move(id)),
        reason_(reason),
        state_(state) {}
  ErrorKind kind() const { return kind_; }
  const std::string& id() const { return id_; }
  int exit_code() const { return static_cast<int>(kind_); }
  Reason reason() const { return reason_; }
  const IterationState& iteration_state() const { return state_; }

 private:
  ErrorKind kind_;
  std::string id_;
  Reason reason_;
  IterationState state_;
};

// "file:line:column: message", the form compilers use, so editors can jump to it.
std::string Where(const std::string& file, int line, int column);

[[noreturn]] void ThrowBadInput(const std::string& id, const std::string& message);
[[noreturn]] void ThrowUnanswerable(const std::string& id, const std::string& message,
                                    Reason reason = Reason::kUnspecified,
                                    IterationState state = {});

}  // namespace dtg
