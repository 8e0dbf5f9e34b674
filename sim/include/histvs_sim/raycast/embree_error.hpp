#pragma once
// The exception for failures inside Embree (out of memory, unsupported CPU,
// an API misuse that validation did not catch). Bad input to histvs itself is
// reported as histvs::InvalidArgument before Embree is ever called.
#include <stdexcept>
#include <string>

namespace histvs::sim {

class EmbreeError : public std::runtime_error {
 public:
  // `code` is Embree's RTCError value, `message` the text Embree reported,
  // `operation` what histvs was doing when the error occurred.
  EmbreeError(int code, std::string message, const std::string& operation);

  int code() const noexcept { return code_; }
  // RTC_ERROR_* spelled out, e.g. "RTC_ERROR_OUT_OF_MEMORY".
  const char* codeName() const noexcept;
  // Embree could not allocate (RTC_ERROR_OUT_OF_MEMORY): the machine's
  // limit, not a fault of histvs.
  bool outOfMemory() const noexcept;
  const std::string& embreeMessage() const noexcept { return message_; }

 private:
  int code_;
  std::string message_;
};

}  // namespace histvs::sim
