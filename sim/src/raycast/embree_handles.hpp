#pragma once
// Owning wrappers for Embree's reference-counted handles, and the routing of
// Embree's error callback to exceptions.
//
// Embree reports errors through a C callback invoked inside its API calls.
// Throwing from that callback would unwind through Embree's C ABI, so the
// callback only records the error for the calling thread; every wrapper
// below, and the renderer after each intersection call, then turns a
// recorded error into an EmbreeError. Errors are per thread because Embree
// reports them on the thread that made the failing call, and the renderer
// calls Embree from several threads at once.
#include <embree3/rtcore.h>

#include <utility>

namespace histvs::sim::embree {

// Throws EmbreeError if an Embree call made by this thread since the last
// check reported an error; `operation` says what histvs was doing.
void throwIfError(const char* operation);

template <class H, void (*Release)(H)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(H h) noexcept : h_(h) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : h_(std::exchange(other.h_, nullptr)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      h_ = std::exchange(other.h_, nullptr);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  H get() const noexcept { return h_; }

 private:
  void reset() noexcept {
    if (h_) Release(std::exchange(h_, nullptr));
  }
  H h_ = nullptr;
};

using Device = Handle<RTCDevice, rtcReleaseDevice>;
using Scene = Handle<RTCScene, rtcReleaseScene>;
using Geometry = Handle<RTCGeometry, rtcReleaseGeometry>;

// A device whose errors are routed to this thread's error slot; `config` is
// Embree's configuration string (empty for the defaults).
Device newDevice(const char* config = "");
Scene newScene(const Device& device);
Geometry newGeometry(const Device& device, RTCGeometryType type);

// A new buffer of `count` elements owned by the geometry; `Element` is the
// type of one element (e.g. three floats for RTC_FORMAT_FLOAT3).
template <class Element>
Element* newBuffer(const Geometry& geometry, RTCBufferType type, RTCFormat format, std::size_t count) {
  void* p = rtcSetNewGeometryBuffer(geometry.get(), type, 0, format, sizeof(Element), count);
  throwIfError("allocating a geometry buffer");
  return static_cast<Element*>(p);
}

void commitGeometry(const Geometry& geometry);
// Attaches the geometry to the scene and returns its geometry id.
unsigned attach(const Scene& scene, const Geometry& geometry);
void commitScene(const Scene& scene);

}  // namespace histvs::sim::embree
