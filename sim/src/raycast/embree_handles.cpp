#include "embree_handles.hpp"

#include <string>

#include "histvs_sim/raycast/embree_error.hpp"

namespace histvs::sim {

EmbreeError::EmbreeError(int code, std::string message, const std::string& operation)
    : std::runtime_error("Embree failed while " + operation + ": " + message + " (code " + std::to_string(code) + ")."),
      code_(code),
      message_(std::move(message)) {}

const char* EmbreeError::codeName() const noexcept {
  switch (code_) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
    default: return "unknown Embree error code";
  }
}

bool EmbreeError::outOfMemory() const noexcept { return code_ == RTC_ERROR_OUT_OF_MEMORY; }

namespace embree {
namespace {

struct PendingError {
  RTCError code = RTC_ERROR_NONE;
  std::string message;
};

thread_local PendingError pending;

// Keeps the first error: later ones are usually consequences of it.
void recordError(void*, RTCError code, const char* message) {
  if (pending.code != RTC_ERROR_NONE) return;
  pending.code = code;
  pending.message = message ? message : "";
}

}  // namespace

void throwIfError(const char* operation) {
  if (pending.code == RTC_ERROR_NONE) return;
  PendingError e = std::exchange(pending, PendingError{});
  throw EmbreeError(e.code, std::move(e.message), operation);
}

Device newDevice(const char* config) {
  RTCDevice d = rtcNewDevice(config);
  if (!d) {
    // Without a device there is no callback yet; Embree keeps this error in
    // its per-thread slot for the null device.
    throw EmbreeError(rtcGetDeviceError(nullptr), "the device could not be created", "creating the Embree device");
  }
  rtcSetDeviceErrorFunction(d, recordError, nullptr);
  return Device(d);
}

Scene newScene(const Device& device) {
  Scene s(rtcNewScene(device.get()));
  throwIfError("creating a scene");
  return s;
}

Geometry newGeometry(const Device& device, RTCGeometryType type) {
  Geometry g(rtcNewGeometry(device.get(), type));
  throwIfError("creating a geometry");
  return g;
}

void commitGeometry(const Geometry& geometry) {
  rtcCommitGeometry(geometry.get());
  throwIfError("committing a geometry");
}

unsigned attach(const Scene& scene, const Geometry& geometry) {
  const unsigned id = rtcAttachGeometry(scene.get(), geometry.get());
  throwIfError("attaching a geometry to the scene");
  return id;
}

void commitScene(const Scene& scene) {
  rtcCommitScene(scene.get());
  throwIfError("building the scene's acceleration structure");
}

}  // namespace embree
}  // namespace histvs::sim
