// A minimal OpenXR runtime for the viewer's tests: Debian 12 ships the
// OpenXR loader and no runtime, so `hsim view --xr` meets this one through
// the real loader (XR_RUNTIME_JSON=xr_test_runtime.json). It offers one
// head-mounted display with two 640x640 views (45 deg each way), IPD 64 mm,
// a head pose from HSIM_XR_TEST_POSE ("yaw,pitch,roll" in deg: yaw left,
// pitch up, roll right ear down), OpenGL swapchains on the viewer's own
// context, and checks what the viewer submits. After HSIM_XR_TEST_FRAMES
// frames (default 30) it writes the last left and right images as PNGs and
// a JSON of what it saw into HSIM_XR_TEST_OUT, then asks the session to end.
//
// The loader negotiation structures are those of the OpenXR loader's
// runtime interface (version 1), declared here: Debian's libopenxr-dev does
// not install their header.
#include <epoxy/gl.h>
#include <epoxy/glx.h>
#define XR_USE_PLATFORM_XLIB
#define XR_USE_GRAPHICS_API_OPENGL
#include <openxr/openxr.h>
#include <openxr/openxr_platform.h>
#include <stb_image_write.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <string>
#include <vector>

namespace {

enum LoaderStruct { kLoaderInfo = 1, kRuntimeRequest = 3 };
struct NegotiateLoaderInfo {
  int structType;
  std::uint32_t structVersion;
  std::size_t structSize;
  std::uint32_t minInterfaceVersion, maxInterfaceVersion;
  XrVersion minApiVersion, maxApiVersion;
};
struct NegotiateRuntimeRequest {
  int structType;
  std::uint32_t structVersion;
  std::size_t structSize;
  std::uint32_t runtimeInterfaceVersion;
  XrVersion runtimeApiVersion;
  PFN_xrGetInstanceProcAddr getInstanceProcAddr;
};

constexpr int kEye = 640;
constexpr double kPi = 3.14159265358979323846;

struct Swapchain {
  std::vector<GLuint> textures;
  std::uint32_t next = 0, acquired = 0, released = 0;
  int width = 0, height = 0;
};
struct State {
  bool instance = false, session = false, running = false;
  std::deque<XrSessionState> events;
  std::vector<Swapchain*> swapchains;
  int frames = 0, frames_wanted = 30;
  XrTime time = 1'000'000'000;
  std::string out, problems;
  XrPosef last_pose[2]{};
  XrFovf last_fov[2]{};
};
State g;

void problem(const std::string& p) {
  if (g.problems.find(p) == std::string::npos) g.problems += (g.problems.empty() ? "" : "; ") + p;
}

XrQuaternionf quat(double yaw_deg, double pitch_deg, double roll_deg) {
  // XR view space: x right, y up, z back. Yaw about +y (left), pitch about +x (up), roll right = about -z.
  const auto q = [](double ax, double ay, double az, double deg) {
    const double h = deg * kPi / 360.0;
    return std::array<double, 4>{std::cos(h), ax * std::sin(h), ay * std::sin(h), az * std::sin(h)};
  };
  const auto mul = [](std::array<double, 4> a, std::array<double, 4> b) {
    return std::array<double, 4>{
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
  };
  const auto r = mul(mul(q(0, 1, 0, yaw_deg), q(1, 0, 0, pitch_deg)), q(0, 0, -1, roll_deg));
  return {static_cast<float>(r[1]), static_cast<float>(r[2]), static_cast<float>(r[3]), static_cast<float>(r[0])};
}

XrVector3f rotate(const XrQuaternionf& q, XrVector3f v) {
  // v' = v + 2 w (u x v) + 2 u x (u x v)
  const float ux = q.x, uy = q.y, uz = q.z, w = q.w;
  const float cx = uy * v.z - uz * v.y, cy = uz * v.x - ux * v.z, cz = ux * v.y - uy * v.x;
  const float dx = uy * cz - uz * cy, dy = uz * cx - ux * cz, dz = ux * cy - uy * cx;
  return {v.x + 2 * (w * cx + dx), v.y + 2 * (w * cy + dy), v.z + 2 * (w * cz + dz)};
}

void dump_eye(const char* name, const Swapchain& sc) {
  std::vector<unsigned char> px(static_cast<std::size_t>(sc.width) * sc.height * 4), flipped(px.size());
  glBindTexture(GL_TEXTURE_2D, sc.textures[sc.released]);
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  const std::size_t row = static_cast<std::size_t>(sc.width) * 4;
  for (int y = 0; y < sc.height; ++y) std::memcpy(flipped.data() + y * row, px.data() + (sc.height - 1 - y) * row, row);
  stbi_write_png((g.out + "/" + name + ".png").c_str(), sc.width, sc.height, 4, flipped.data(), static_cast<int>(row));
}

XRAPI_ATTR XrResult XRAPI_CALL enumerate_extensions(const char*, std::uint32_t cap, std::uint32_t* n,
                                                    XrExtensionProperties* p) {
  *n = 1;
  if (cap == 0) return XR_SUCCESS;
  std::strcpy(p[0].extensionName, "XR_KHR_opengl_enable");
  p[0].extensionVersion = 10;
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL create_instance(const XrInstanceCreateInfo* ci, XrInstance* out) {
  bool gl = false;
  for (std::uint32_t i = 0; i < ci->enabledExtensionCount; ++i)
    gl |= std::strcmp(ci->enabledExtensionNames[i], "XR_KHR_opengl_enable") == 0;
  if (!gl) problem("instance without XR_KHR_opengl_enable");
  g.instance = true;
  if (const char* f = std::getenv("HSIM_XR_TEST_FRAMES")) g.frames_wanted = std::atoi(f);
  if (const char* o = std::getenv("HSIM_XR_TEST_OUT")) g.out = o;
  *out = reinterpret_cast<XrInstance>(&g);
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL destroy_instance(XrInstance) {
  g.instance = false;
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL instance_properties(XrInstance, XrInstanceProperties* p) {
  std::strcpy(p->runtimeName, "hsim test runtime");
  p->runtimeVersion = XR_MAKE_VERSION(1, 0, 0);
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL result_to_string(XrInstance, XrResult r, char out[XR_MAX_RESULT_STRING_SIZE]) {
  std::snprintf(out, XR_MAX_RESULT_STRING_SIZE, "XR_RESULT_%d", static_cast<int>(r));
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL get_system(XrInstance, const XrSystemGetInfo* i, XrSystemId* id) {
  if (i->formFactor != XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY) return XR_ERROR_FORM_FACTOR_UNSUPPORTED;
  *id = 1;
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL gl_requirements(XrInstance, XrSystemId, XrGraphicsRequirementsOpenGLKHR* r) {
  r->minApiVersionSupported = XR_MAKE_VERSION(3, 3, 0);
  r->maxApiVersionSupported = XR_MAKE_VERSION(4, 6, 0);
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL create_session(XrInstance, const XrSessionCreateInfo* ci, XrSession* out) {
  const auto* b = static_cast<const XrGraphicsBindingOpenGLXlibKHR*>(ci->next);
  if (b == nullptr || b->type != XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR) return XR_ERROR_GRAPHICS_DEVICE_INVALID;
  if (b->xDisplay == nullptr || b->glxContext != glXGetCurrentContext() || b->glxDrawable != glXGetCurrentDrawable()) {
    problem("the session's GLX binding is not the current context");
  }
  if (b->glxFBConfig == nullptr || b->visualid == 0) problem("the GLX binding has no FBConfig or visual");
  g.session = true;
  g.events.push_back(XR_SESSION_STATE_IDLE);
  g.events.push_back(XR_SESSION_STATE_READY);
  *out = reinterpret_cast<XrSession>(&g);
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL destroy_session(XrSession) {
  g.session = false;
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL poll_event(XrInstance, XrEventDataBuffer* e) {
  if (g.events.empty()) return XR_EVENT_UNAVAILABLE;
  auto* sc = reinterpret_cast<XrEventDataSessionStateChanged*>(e);
  sc->type = XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED;
  sc->next = nullptr;
  sc->session = reinterpret_cast<XrSession>(&g);
  sc->state = g.events.front();
  sc->time = g.time;
  g.events.pop_front();
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL begin_session(XrSession, const XrSessionBeginInfo* bi) {
  if (bi->primaryViewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO) problem("not stereo");
  g.running = true;
  g.events.push_back(XR_SESSION_STATE_SYNCHRONIZED);
  g.events.push_back(XR_SESSION_STATE_VISIBLE);
  g.events.push_back(XR_SESSION_STATE_FOCUSED);
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL end_session(XrSession) {
  g.running = false;
  g.events.push_back(XR_SESSION_STATE_IDLE);
  g.events.push_back(XR_SESSION_STATE_EXITING);
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL view_configuration_views(XrInstance, XrSystemId, XrViewConfigurationType,
                                                        std::uint32_t cap, std::uint32_t* n,
                                                        XrViewConfigurationView* v) {
  *n = 2;
  for (std::uint32_t i = 0; i < cap && i < 2; ++i) {
    v[i].recommendedImageRectWidth = v[i].maxImageRectWidth = kEye;
    v[i].recommendedImageRectHeight = v[i].maxImageRectHeight = kEye;
    v[i].recommendedSwapchainSampleCount = v[i].maxSwapchainSampleCount = 1;
  }
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL create_space(XrSession, const XrReferenceSpaceCreateInfo* ci, XrSpace* s) {
  if (ci->referenceSpaceType != XR_REFERENCE_SPACE_TYPE_LOCAL) problem("not the LOCAL space");
  *s = reinterpret_cast<XrSpace>(&g);
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL destroy_space(XrSpace) { return XR_SUCCESS; }
XRAPI_ATTR XrResult XRAPI_CALL swapchain_formats(XrSession, std::uint32_t cap, std::uint32_t* n, std::int64_t* f) {
  *n = 2;
  if (cap >= 2) {
    f[0] = GL_RGBA8;
    f[1] = GL_SRGB8_ALPHA8;
  }
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL create_swapchain(XrSession, const XrSwapchainCreateInfo* ci, XrSwapchain* out) {
  auto* sc = new Swapchain;
  sc->width = static_cast<int>(ci->width);
  sc->height = static_cast<int>(ci->height);
  sc->textures.resize(3);
  glGenTextures(3, sc->textures.data());
  for (GLuint t : sc->textures) {
    glBindTexture(GL_TEXTURE_2D, t);
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(ci->format), sc->width, sc->height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 nullptr);
  }
  g.swapchains.push_back(sc);
  *out = reinterpret_cast<XrSwapchain>(sc);
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL destroy_swapchain(XrSwapchain s) {
  auto* sc = reinterpret_cast<Swapchain*>(s);
  glDeleteTextures(static_cast<GLsizei>(sc->textures.size()), sc->textures.data());
  std::erase(g.swapchains, sc);
  delete sc;
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL swapchain_images(XrSwapchain s, std::uint32_t cap, std::uint32_t* n,
                                                XrSwapchainImageBaseHeader* h) {
  auto* sc = reinterpret_cast<Swapchain*>(s);
  *n = static_cast<std::uint32_t>(sc->textures.size());
  auto* img = reinterpret_cast<XrSwapchainImageOpenGLKHR*>(h);
  for (std::uint32_t i = 0; i < cap && i < *n; ++i) {
    if (img[i].type != XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR) problem("swapchain image of the wrong type");
    img[i].image = sc->textures[i];
  }
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL acquire(XrSwapchain s, const XrSwapchainImageAcquireInfo*, std::uint32_t* i) {
  auto* sc = reinterpret_cast<Swapchain*>(s);
  *i = sc->acquired = sc->next;
  sc->next = (sc->next + 1) % static_cast<std::uint32_t>(sc->textures.size());
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL wait_image(XrSwapchain, const XrSwapchainImageWaitInfo*) { return XR_SUCCESS; }
XRAPI_ATTR XrResult XRAPI_CALL release(XrSwapchain s, const XrSwapchainImageReleaseInfo*) {
  auto* sc = reinterpret_cast<Swapchain*>(s);
  sc->released = sc->acquired;
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL wait_frame(XrSession, const XrFrameWaitInfo*, XrFrameState* fs) {
  g.time += 11'111'111;  // 90 Hz
  fs->predictedDisplayTime = g.time;
  fs->predictedDisplayPeriod = 11'111'111;
  fs->shouldRender = XR_TRUE;
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL begin_frame(XrSession, const XrFrameBeginInfo*) { return XR_SUCCESS; }
XRAPI_ATTR XrResult XRAPI_CALL locate_views(XrSession, const XrViewLocateInfo* li, XrViewState* vs, std::uint32_t cap,
                                            std::uint32_t* n, XrView* v) {
  if (li->viewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO) problem("views of another configuration");
  *n = 2;
  vs->viewStateFlags = XR_VIEW_STATE_ORIENTATION_VALID_BIT | XR_VIEW_STATE_POSITION_VALID_BIT |
                       XR_VIEW_STATE_ORIENTATION_TRACKED_BIT | XR_VIEW_STATE_POSITION_TRACKED_BIT;
  double yaw = 0, pitch = 0, roll = 0;
  if (const char* p = std::getenv("HSIM_XR_TEST_POSE")) std::sscanf(p, "%lf,%lf,%lf", &yaw, &pitch, &roll);
  const XrQuaternionf q = quat(yaw, pitch, roll);
  for (std::uint32_t i = 0; i < cap && i < 2; ++i) {
    v[i].pose.orientation = q;
    v[i].pose.position = rotate(q, {i == 0 ? -0.032f : 0.032f, 0.0f, 0.0f});
    const float a = static_cast<float>(45.0 * kPi / 180.0);
    v[i].fov = {-a, a, a, -a};
  }
  return XR_SUCCESS;
}
XRAPI_ATTR XrResult XRAPI_CALL end_frame(XrSession, const XrFrameEndInfo* ei) {
  if (ei->layerCount != 1) {
    problem("a frame without exactly one layer");
    return XR_SUCCESS;
  }
  const auto* l = reinterpret_cast<const XrCompositionLayerProjection*>(ei->layers[0]);
  if (l->type != XR_TYPE_COMPOSITION_LAYER_PROJECTION || l->viewCount != 2) {
    problem("not a two-view projection layer");
    return XR_SUCCESS;
  }
  for (int e = 0; e < 2; ++e) {
    g.last_pose[e] = l->views[e].pose;
    g.last_fov[e] = l->views[e].fov;
    if (l->views[e].subImage.imageRect.extent.width != kEye) problem("sub-image not the eye's size");
  }
  ++g.frames;
  if (g.frames == g.frames_wanted) {
    if (!g.out.empty() && g.swapchains.size() == 2) {
      dump_eye("left", *reinterpret_cast<Swapchain*>(l->views[0].subImage.swapchain));
      dump_eye("right", *reinterpret_cast<Swapchain*>(l->views[1].subImage.swapchain));
      if (std::FILE* f = std::fopen((g.out + "/runtime.json").c_str(), "w")) {
        std::fprintf(
            f, "{\"frames\": %d, \"problems\": \"%s\", \"left_x\": %.4f, \"right_x\": %.4f, \"fov_left\": %.4f}\n",
            g.frames, g.problems.c_str(), g.last_pose[0].position.x, g.last_pose[1].position.x,
            g.last_fov[0].angleLeft);
        std::fclose(f);
      }
    }
    g.events.push_back(XR_SESSION_STATE_STOPPING);
  }
  return XR_SUCCESS;
}

const std::map<std::string, PFN_xrVoidFunction>& table() {
  static const std::map<std::string, PFN_xrVoidFunction> t = {
#define F(name, fn) {name, reinterpret_cast<PFN_xrVoidFunction>(fn)}
      F("xrEnumerateInstanceExtensionProperties", enumerate_extensions),
      F("xrCreateInstance", create_instance),
      F("xrDestroyInstance", destroy_instance),
      F("xrGetInstanceProperties", instance_properties),
      F("xrResultToString", result_to_string),
      F("xrGetSystem", get_system),
      F("xrGetOpenGLGraphicsRequirementsKHR", gl_requirements),
      F("xrCreateSession", create_session),
      F("xrDestroySession", destroy_session),
      F("xrPollEvent", poll_event),
      F("xrBeginSession", begin_session),
      F("xrEndSession", end_session),
      F("xrEnumerateViewConfigurationViews", view_configuration_views),
      F("xrCreateReferenceSpace", create_space),
      F("xrDestroySpace", destroy_space),
      F("xrEnumerateSwapchainFormats", swapchain_formats),
      F("xrCreateSwapchain", create_swapchain),
      F("xrDestroySwapchain", destroy_swapchain),
      F("xrEnumerateSwapchainImages", swapchain_images),
      F("xrAcquireSwapchainImage", acquire),
      F("xrWaitSwapchainImage", wait_image),
      F("xrReleaseSwapchainImage", release),
      F("xrWaitFrame", wait_frame),
      F("xrBeginFrame", begin_frame),
      F("xrLocateViews", locate_views),
      F("xrEndFrame", end_frame),
#undef F
  };
  return t;
}

XRAPI_ATTR XrResult XRAPI_CALL get_proc(XrInstance, const char* name, PFN_xrVoidFunction* fn) {
  if (std::strcmp(name, "xrGetInstanceProcAddr") == 0) {
    *fn = reinterpret_cast<PFN_xrVoidFunction>(get_proc);
    return XR_SUCCESS;
  }
  const auto& t = table();
  const auto it = t.find(name);
  if (it == t.end()) {
    *fn = nullptr;
    return XR_ERROR_FUNCTION_UNSUPPORTED;
  }
  *fn = it->second;
  return XR_SUCCESS;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) XrResult xrNegotiateLoaderRuntimeInterface(
    const NegotiateLoaderInfo* info, NegotiateRuntimeRequest* req) {
  if (info == nullptr || req == nullptr || info->structType != kLoaderInfo || req->structType != kRuntimeRequest ||
      info->minInterfaceVersion > 1 || info->maxInterfaceVersion < 1) {
    return XR_ERROR_INITIALIZATION_FAILED;
  }
  req->runtimeInterfaceVersion = 1;
  req->runtimeApiVersion = XR_CURRENT_API_VERSION;
  req->getInstanceProcAddr = get_proc;
  return XR_SUCCESS;
}
