// RAII handles over Embree 3's reference-counted objects (device, scene, geometry), built on
// rtcRetain*/rtcRelease*. Only render/ (and the benchmark) includes this header.
#pragma once

#include <embree3/rtcore.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace gtforge::embree {

template <typename T, void (*Retain)(T), void (*Release)(T)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(T raw) : raw_(raw) {}  // takes ownership of one reference
  Handle(const Handle& o) : raw_(o.raw_) {
    if (raw_) Retain(raw_);
  }
  Handle(Handle&& o) noexcept : raw_(std::exchange(o.raw_, nullptr)) {}
  Handle& operator=(Handle o) noexcept {
    std::swap(raw_, o.raw_);
    return *this;
  }
  ~Handle() {
    if (raw_) Release(raw_);
  }
  T get() const { return raw_; }
  explicit operator bool() const { return raw_ != nullptr; }

 private:
  T raw_ = nullptr;
};

using Device = Handle<RTCDevice, rtcRetainDevice, rtcReleaseDevice>;
using Scene = Handle<RTCScene, rtcRetainScene, rtcReleaseScene>;
using Geometry = Handle<RTCGeometry, rtcRetainGeometry, rtcReleaseGeometry>;

// A device whose errors are thrown from CheckDevice() (never from inside Embree's callback).
Device NewDevice(const char* config = nullptr);

// Throws std::runtime_error if the device recorded an error since the last call.
void CheckDevice(RTCDevice device, const std::string& what);

}  // namespace gtforge::embree
