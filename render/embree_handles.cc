#include "render/embree_handles.h"

namespace gtforge::embree {

Device NewDevice(const char* config) {
  RTCDevice raw = rtcNewDevice(config);
  if (!raw) {
    throw std::runtime_error("Embree: cannot create a device (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  return Device(raw);
}

void CheckDevice(RTCDevice device, const std::string& what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw std::runtime_error("Embree error " + std::to_string(static_cast<int>(err)) + " in " + what);
  }
}

}  // namespace gtforge::embree
