#pragma once
// Errors caused by what the user gave: a scene or sweep file, a `--set`, an input
// artifact, the command line. The command line catches them once and exits 2; every
// other failure is a failed run and exits 1. ConfigError (core/config.hpp) adds the
// scene position and the offending line with a caret under the column.
#include <stdexcept>
#include <string>

namespace tidalfrag {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  // What to print: the message, plus whatever context the subclass can add.
  virtual std::string report() const { return what(); }
};

}  // namespace tidalfrag
