#pragma once
#include <sstream>
#include <stdexcept>
#include <string>

namespace histvs {

// Thrown by every public entry point on bad input; the message is a sentence
// that names the offending value.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {
template <class... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  std::ostringstream os;
  (os << ... << parts);
  throw InvalidArgument(os.str());
}
}  // namespace detail

}  // namespace histvs
