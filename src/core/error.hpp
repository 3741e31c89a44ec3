#pragma once
// One error type for every user-facing failure: a message that says what is wrong and how to fix it.
#include <stdexcept>
#include <string>

namespace vb {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace vb
