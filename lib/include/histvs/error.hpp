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

// Thrown by a feature whose value the frame leaves undefined (a view with
// no gradient, say): bad content, not bad use. The servo turns it into the
// status scene-lost with the sentence; a desired frame that does it is
// still an error.
class UndefinedFeature : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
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
