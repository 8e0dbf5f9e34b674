#pragma once
// What the machine refused, not the input: a folder or file that cannot be
// created, written, synced or renamed (a read-only or full disk, a path
// under a regular file, /proc), or a study folder another process holds.
// Like InvalidArgument, the message is a sentence naming the path and the
// option it came from, so the program prints it as an error (exit code 2)
// and not as a failure of its own.
#include <stdexcept>
#include <string>

namespace histvs::sim {

class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace histvs::sim
