#pragma once
#include <stdexcept>
#include <string>

namespace munes {

/// An error caused by the user's input (a file, a spec, an option). Its
/// message is one line that names what is wrong; the CLI prints it and exits
/// with a non-zero code.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace munes
