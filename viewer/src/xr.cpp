#include "viewer/xr.hpp"

#include <openxr/openxr.h>

#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

namespace hsim::viewer {

namespace {
std::string result_name(XrInstance inst, XrResult r) {
  char buf[XR_MAX_RESULT_STRING_SIZE] = {};
  if (inst != XR_NULL_HANDLE && xrResultToString(inst, r, buf) == XR_SUCCESS) return buf;
  switch (r) {
    case XR_ERROR_RUNTIME_UNAVAILABLE: return "XR_ERROR_RUNTIME_UNAVAILABLE";
    case XR_ERROR_RUNTIME_FAILURE: return "XR_ERROR_RUNTIME_FAILURE";
    case XR_ERROR_EXTENSION_NOT_PRESENT: return "XR_ERROR_EXTENSION_NOT_PRESENT";
    case XR_ERROR_INSTANCE_LOST: return "XR_ERROR_INSTANCE_LOST";
    default: return fmt::format("XrResult {}", static_cast<int>(r));
  }
}
}  // namespace

XrProbe probe_openxr() {
  XrProbe p;
  // The loader prints its own errors to stderr; the probe's one line says it.
  ::setenv("XR_LOADER_DEBUG", "none", 0);
  XrInstanceCreateInfo ci{};
  ci.type = XR_TYPE_INSTANCE_CREATE_INFO;
  std::strncpy(ci.applicationInfo.applicationName, "hsim view", XR_MAX_APPLICATION_NAME_SIZE - 1);
  std::strncpy(ci.applicationInfo.engineName, "hsim", XR_MAX_ENGINE_NAME_SIZE - 1);
  ci.applicationInfo.apiVersion = XR_CURRENT_API_VERSION;
  const char* ext[] = {"XR_KHR_opengl_enable"};
  ci.enabledExtensionCount = 1;
  ci.enabledExtensionNames = ext;
  XrInstance inst = XR_NULL_HANDLE;
  const XrResult r = xrCreateInstance(&ci, &inst);
  if (XR_FAILED(r)) {
    p.reason = r == XR_ERROR_RUNTIME_UNAVAILABLE || r == XR_ERROR_RUNTIME_FAILURE
                   ? fmt::format("no OpenXR runtime is installed or active ({})", result_name(inst, r))
                   : fmt::format("the OpenXR runtime refused an OpenGL instance ({})", result_name(inst, r));
    return p;
  }
  XrInstanceProperties props{};
  props.type = XR_TYPE_INSTANCE_PROPERTIES;
  if (XR_SUCCEEDED(xrGetInstanceProperties(inst, &props))) {
    p.runtime = fmt::format("{} {}.{}.{}", props.runtimeName, XR_VERSION_MAJOR(props.runtimeVersion),
                            XR_VERSION_MINOR(props.runtimeVersion), XR_VERSION_PATCH(props.runtimeVersion));
  }
  XrSystemGetInfo si{};
  si.type = XR_TYPE_SYSTEM_GET_INFO;
  si.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
  XrSystemId sys = XR_NULL_SYSTEM_ID;
  const XrResult rs = xrGetSystem(inst, &si, &sys);
  if (XR_FAILED(rs)) {
    p.reason = fmt::format("OpenXR runtime {} has no head-mounted display ({})", p.runtime, result_name(inst, rs));
  } else {
    p.available = true;
  }
  xrDestroyInstance(inst);
  return p;
}

Camera xr_eye_camera(const Camera& head, const std::array<double, 3>& pos, const std::array<double, 4>& q) noexcept {
  // OpenXR view space (x right, y up, z back) -> camera FRD (x forward, y right, z down).
  const Eigen::Matrix3d xr_to_frd = (Eigen::Matrix3d() << 0, 0, -1, 1, 0, 0, 0, -1, 0).finished();
  Camera c;
  c.eye_ned = head.eye_ned + head.q_world_cam * (xr_to_frd * Vec3(pos[0], pos[1], pos[2]));
  const Eigen::Matrix3d r_xr = Quat(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  const Eigen::Matrix3d r_frd = xr_to_frd * r_xr * xr_to_frd.transpose();
  c.q_world_cam = (head.q_world_cam * Quat(r_frd)).normalized();
  return c;
}

}  // namespace hsim::viewer
