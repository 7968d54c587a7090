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

class Error : public std::runtime_error {
 public:
  // `id` is a stable, greppable identifier such as "csv.missing-column".
  Error(ErrorKind kind, std::string id, const std::string& message)
      : std::runtime_error(message), kind_(kind), id_(std::move(id)) {}
  ErrorKind kind() const { return kind_; }
  const std::string& id() const { return id_; }
  int exit_code() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
  std::string id_;
};

// "file:line:column: message", the form compilers use, so editors can jump to it.
std::string Where(const std::string& file, int line, int column);

[[noreturn]] void ThrowBadInput(const std::string& id, const std::string& message);
[[noreturn]] void ThrowUnanswerable(const std::string& id, const std::string& message);

}  // namespace dtg
