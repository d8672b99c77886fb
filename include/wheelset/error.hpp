// wheelset/error.hpp — the library's exception types.
//
//  - InputError: what the user gave is wrong (a file, a line, a value, a set-up). Thrown at the
//    boundaries (file readers, set-up validation) with a message that names the input and says
//    what to do.
//  - ComputationError: a computation failed that the input did not make fail (a solver library
//    that cannot be set up, a result that cannot be computed); the message says what failed.
// Misuse of the API (a precondition broken by the calling code) throws std::invalid_argument or
// std::logic_error. Numerical routines in hot loops do not throw: they return a status the caller
// must check (ContactStatus, Orbit::ok).
#pragma once

#include <stdexcept>
#include <string>

namespace wheelset {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}

  // "FILE:LINE: problem" — the form compilers use, so editors can jump to it.
  InputError(const std::string& file, int line, const std::string& problem)
      : std::runtime_error(located(file, line, problem)) {}

 private:
  // Built step by step: a single concatenation expression trips a false -Wrestrict in GCC 12
  // (GCC bug 105329).
  static std::string located(const std::string& file, int line, const std::string& problem) {
    std::string message = file;
    if (line > 0) message.append(":").append(std::to_string(line));
    message.append(": ").append(problem);
    return message;
  }
};

class ComputationError : public std::runtime_error {
 public:
  explicit ComputationError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace wheelset
