#pragma once
// Error kinds used across articover (after Drake's assert/demand/throw split):
//  - InputError: bad user input (a file, a command-line value, a config). Always names the file,
//    the element and what is wrong, formatted as one line "FILE: ELEMENT: PROBLEM". The command
//    line turns it into exit code 2.
//  - ARTICOVER_CHECK: a broken internal invariant; aborts loudly with file:line.
//  - Expected outcomes (no path, nothing left to see) are return values, never exceptions.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace articover {

/// Bad user input. what() is "FILE: ELEMENT: PROBLEM" (empty parts are left out).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string element, std::string problem)
      : std::runtime_error(Format(file, element, problem)),
        file_(std::move(file)),
        element_(std::move(element)),
        problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  const std::string& element() const { return element_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string Format(const std::string& f, const std::string& e, const std::string& p) {
    std::string s;
    if (!f.empty()) s += f + ": ";
    if (!e.empty()) s += e + ": ";
    s += p;
    // One line, always: newlines inside a problem text (a driver log) are flattened.
    for (char& c : s) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    return s;
  }
  std::string file_, element_, problem_;
};

/// A failure of the runtime environment (no EGL display, no GLES 3.2 context, a GL error).
/// Distinct from InputError so callers can choose a fallback; exit code 3 on the command line.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace articover

/// Internal invariant: abort with a message. Never used for user input.
#define ARTICOVER_CHECK(cond)                                                                \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "articover: internal error: %s:%d: check failed: %s\n", __FILE__, \
                   __LINE__, #cond);                                                         \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)
