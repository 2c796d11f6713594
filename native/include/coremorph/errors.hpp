#pragma once
// Error types shared by the whole native library.
#include <stdexcept>
#include <string>

namespace coremorph {

/// Bad user input: the message says what is wrong and with which input.
/// The bindings turn it into a Python ValueError.
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace coremorph
