#pragma once
// Exceptions thrown by the library. The CLI maps InputError to exit code 2.
#include <stdexcept>
#include <string>

namespace hbvp {

/// Base of every error the library throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input from the user: a malformed file, an out-of-range option, a goal on an obstacle.
/// The message is one line that names the problem (file and offset, or field, value and rule).
class InputError : public Error {
 public:
  using Error::Error;
};

}  // namespace hbvp
