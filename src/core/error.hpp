#pragma once
// One error type for every user-facing failure: a message that says what is wrong and how to fix it; and one
// for vibrobed's own bugs.
#include <stdexcept>
#include <string>

namespace vb {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// A broken internal invariant (a caller inside vibrobed used an API wrongly): a bug, never the user's input.
// Not a vb::Error, so no handler of user errors swallows it; the program reports it as a bug with exit
// status 4.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

}  // namespace vb
