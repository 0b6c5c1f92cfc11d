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
// An instance with XR_KHR_opengl_enable, or XR_NULL_HANDLE and why not.
XrInstance create_instance(std::string& why) {
  // The loader prints its own errors to stderr; the caller's one line says it.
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
    why = r == XR_ERROR_RUNTIME_UNAVAILABLE || r == XR_ERROR_RUNTIME_FAILURE
              ? fmt::format("no OpenXR runtime is installed or active ({})", result_name(XR_NULL_HANDLE, r))
              : fmt::format("the OpenXR runtime refused an OpenGL instance ({})", result_name(XR_NULL_HANDLE, r));
    return XR_NULL_HANDLE;
  }
  return inst;
}
}  // namespace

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

// ---------------------------------------------------------------------------
// The stereo session.

#include <SDL.h>
#include <SDL_syswm.h>
#include <epoxy/gl.h>
#include <epoxy/glx.h>
#define XR_USE_PLATFORM_XLIB
#define XR_USE_GRAPHICS_API_OPENGL
#include <openxr/openxr_platform.h>

#include <vector>

namespace hsim::viewer {

struct XrStereo::Impl {
  XrInstance instance = XR_NULL_HANDLE;
  XrSystemId system = XR_NULL_SYSTEM_ID;
  XrSession session = XR_NULL_HANDLE;
  XrSpace space = XR_NULL_HANDLE;
  XrSessionState state = XR_SESSION_STATE_UNKNOWN;
  struct Eye {
    XrSwapchain swapchain = XR_NULL_HANDLE;
    int width = 0, height = 0;
    std::vector<XrSwapchainImageOpenGLKHR> images;
    GLuint depth = 0;
  };
  std::array<Eye, 2> eyes{};
  GLuint fbo = 0;

  ~Impl() {
    for (Eye& e : eyes) {
      if (e.swapchain != XR_NULL_HANDLE) xrDestroySwapchain(e.swapchain);
      if (e.depth != 0) glDeleteRenderbuffers(1, &e.depth);
    }
    if (fbo != 0) glDeleteFramebuffers(1, &fbo);
    if (space != XR_NULL_HANDLE) xrDestroySpace(space);
    if (session != XR_NULL_HANDLE) xrDestroySession(session);
    if (instance != XR_NULL_HANDLE) xrDestroyInstance(instance);
  }
};

namespace {
template <class T>
T typed(XrStructureType t) {
  T x{};
  x.type = t;
  return x;
}
}  // namespace

std::unique_ptr<XrStereo> XrStereo::open(void* sdl_window, std::string& why) {
  auto xr = std::unique_ptr<XrStereo>(new XrStereo());
  xr->impl_ = std::make_unique<Impl>();
  Impl& m = *xr->impl_;
  m.instance = create_instance(why);
  if (m.instance == XR_NULL_HANDLE) return nullptr;
  XrResult r = XR_SUCCESS;
  auto props = typed<XrInstanceProperties>(XR_TYPE_INSTANCE_PROPERTIES);
  if (XR_SUCCEEDED(xrGetInstanceProperties(m.instance, &props))) xr->runtime_ = props.runtimeName;
  auto si = typed<XrSystemGetInfo>(XR_TYPE_SYSTEM_GET_INFO);
  si.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
  if (XR_FAILED(r = xrGetSystem(m.instance, &si, &m.system))) {
    why = fmt::format("OpenXR runtime {} has no head-mounted display ({})", xr->runtime_, result_name(m.instance, r));
    return nullptr;
  }
  // The spec requires asking for the OpenGL requirements before the session.
  PFN_xrGetOpenGLGraphicsRequirementsKHR gl_req = nullptr;
  xrGetInstanceProcAddr(m.instance, "xrGetOpenGLGraphicsRequirementsKHR",
                        reinterpret_cast<PFN_xrVoidFunction*>(&gl_req));
  auto req = typed<XrGraphicsRequirementsOpenGLKHR>(XR_TYPE_GRAPHICS_REQUIREMENTS_OPENGL_KHR);
  if (gl_req == nullptr || XR_FAILED(r = gl_req(m.instance, m.system, &req))) {
    why = fmt::format("OpenXR runtime {} gave no OpenGL requirements ({})", xr->runtime_, result_name(m.instance, r));
    return nullptr;
  }
  // The window's X11 display and its current GLX context, drawable and configuration.
  SDL_SysWMinfo wm;
  SDL_VERSION(&wm.version);
  if (SDL_GetWindowWMInfo(static_cast<SDL_Window*>(sdl_window), &wm) != SDL_TRUE || wm.subsystem != SDL_SYSWM_X11) {
    why = "the OpenXR path needs an X11 window (GLX)";
    return nullptr;
  }
  auto bind = typed<XrGraphicsBindingOpenGLXlibKHR>(XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR);
  bind.xDisplay = wm.info.x11.display;
  bind.glxContext = glXGetCurrentContext();
  bind.glxDrawable = glXGetCurrentDrawable();
  int fb_id = 0, n = 0;
  glXQueryContext(bind.xDisplay, bind.glxContext, GLX_FBCONFIG_ID, &fb_id);
  const int attrs[] = {GLX_FBCONFIG_ID, fb_id, None};
  GLXFBConfig* cfg = glXChooseFBConfig(bind.xDisplay, DefaultScreen(bind.xDisplay), attrs, &n);
  if (cfg != nullptr && n > 0) {
    bind.glxFBConfig = cfg[0];
    if (XVisualInfo* vi = glXGetVisualFromFBConfig(bind.xDisplay, cfg[0])) {
      bind.visualid = static_cast<std::uint32_t>(vi->visualid);
      XFree(vi);
    }
  }
  if (cfg != nullptr) XFree(cfg);
  auto sci = typed<XrSessionCreateInfo>(XR_TYPE_SESSION_CREATE_INFO);
  sci.next = &bind;
  sci.systemId = m.system;
  if (XR_FAILED(r = xrCreateSession(m.instance, &sci, &m.session))) {
    why = fmt::format("OpenXR runtime {} refused a session on this OpenGL context ({})", xr->runtime_,
                      result_name(m.instance, r));
    return nullptr;
  }
  auto rs = typed<XrReferenceSpaceCreateInfo>(XR_TYPE_REFERENCE_SPACE_CREATE_INFO);
  rs.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_LOCAL;
  rs.poseInReferenceSpace.orientation.w = 1.0f;
  if (XR_FAILED(r = xrCreateReferenceSpace(m.session, &rs, &m.space))) {
    why = fmt::format("OpenXR: no LOCAL reference space ({})", result_name(m.instance, r));
    return nullptr;
  }
  std::uint32_t views = 0;
  xrEnumerateViewConfigurationViews(m.instance, m.system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, 0, &views,
                                    nullptr);
  std::vector<XrViewConfigurationView> vc(views, typed<XrViewConfigurationView>(XR_TYPE_VIEW_CONFIGURATION_VIEW));
  if (views != 2 || XR_FAILED(xrEnumerateViewConfigurationViews(
                        m.instance, m.system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, views, &views, vc.data()))) {
    why = fmt::format("OpenXR runtime {} has no stereo view configuration", xr->runtime_);
    return nullptr;
  }
  std::uint32_t nf = 0;
  xrEnumerateSwapchainFormats(m.session, 0, &nf, nullptr);
  std::vector<std::int64_t> formats(nf);
  xrEnumerateSwapchainFormats(m.session, nf, &nf, formats.data());
  std::int64_t format = 0;
  for (std::int64_t want : {std::int64_t{GL_SRGB8_ALPHA8}, std::int64_t{GL_RGBA8}}) {
    for (std::int64_t f : formats) {
      if (f == want && format == 0) format = f;
    }
  }
  if (format == 0) {
    why = fmt::format("OpenXR runtime {} offers no RGBA8 swapchain", xr->runtime_);
    return nullptr;
  }
  glGenFramebuffers(1, &m.fbo);
  for (std::size_t e = 0; e < 2; ++e) {
    Impl::Eye& eye = m.eyes[e];
    eye.width = static_cast<int>(vc[e].recommendedImageRectWidth);
    eye.height = static_cast<int>(vc[e].recommendedImageRectHeight);
    auto sc = typed<XrSwapchainCreateInfo>(XR_TYPE_SWAPCHAIN_CREATE_INFO);
    sc.usageFlags = XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT | XR_SWAPCHAIN_USAGE_SAMPLED_BIT;
    sc.format = format;
    sc.sampleCount = 1;
    sc.width = vc[e].recommendedImageRectWidth;
    sc.height = vc[e].recommendedImageRectHeight;
    sc.faceCount = 1;
    sc.arraySize = 1;
    sc.mipCount = 1;
    if (XR_FAILED(r = xrCreateSwapchain(m.session, &sc, &eye.swapchain))) {
      why = fmt::format("OpenXR: swapchain refused ({})", result_name(m.instance, r));
      return nullptr;
    }
    std::uint32_t ni = 0;
    xrEnumerateSwapchainImages(eye.swapchain, 0, &ni, nullptr);
    eye.images.assign(ni, typed<XrSwapchainImageOpenGLKHR>(XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR));
    xrEnumerateSwapchainImages(eye.swapchain, ni, &ni,
                               reinterpret_cast<XrSwapchainImageBaseHeader*>(eye.images.data()));
    glGenRenderbuffers(1, &eye.depth);
    glBindRenderbuffer(GL_RENDERBUFFER, eye.depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, eye.width, eye.height);
  }
  return xr;
}

XrStereo::~XrStereo() {
  if (impl_ && running_) xrEndSession(impl_->session);
}

bool XrStereo::poll() {
  Impl& m = *impl_;
  for (;;) {
    auto ev = typed<XrEventDataBuffer>(XR_TYPE_EVENT_DATA_BUFFER);
    const XrResult r = xrPollEvent(m.instance, &ev);
    if (r != XR_SUCCESS) break;
    if (ev.type == XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING) return false;
    if (ev.type != XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED) continue;
    const auto& sc = *reinterpret_cast<const XrEventDataSessionStateChanged*>(&ev);
    m.state = sc.state;
    if (sc.state == XR_SESSION_STATE_READY) {
      auto bi = typed<XrSessionBeginInfo>(XR_TYPE_SESSION_BEGIN_INFO);
      bi.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
      running_ = XR_SUCCEEDED(xrBeginSession(m.session, &bi));
    } else if (sc.state == XR_SESSION_STATE_STOPPING) {
      xrEndSession(m.session);
      running_ = false;
    } else if (sc.state == XR_SESSION_STATE_EXITING || sc.state == XR_SESSION_STATE_LOSS_PENDING) {
      running_ = false;
      return false;
    }
  }
  return true;
}

bool XrStereo::frame(const Camera& head, double near_m, double far_m, const DrawEye& draw) {
  Impl& m = *impl_;
  if (!running_) return false;
  auto fs = typed<XrFrameState>(XR_TYPE_FRAME_STATE);
  auto wi = typed<XrFrameWaitInfo>(XR_TYPE_FRAME_WAIT_INFO);
  if (XR_FAILED(xrWaitFrame(m.session, &wi, &fs))) return false;
  auto bi = typed<XrFrameBeginInfo>(XR_TYPE_FRAME_BEGIN_INFO);
  if (XR_FAILED(xrBeginFrame(m.session, &bi))) return false;
  std::array<XrCompositionLayerProjectionView, 2> pv{};
  auto layer = typed<XrCompositionLayerProjection>(XR_TYPE_COMPOSITION_LAYER_PROJECTION);
  const XrCompositionLayerBaseHeader* layers[] = {reinterpret_cast<const XrCompositionLayerBaseHeader*>(&layer)};
  auto ei = typed<XrFrameEndInfo>(XR_TYPE_FRAME_END_INFO);
  ei.displayTime = fs.predictedDisplayTime;
  ei.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
  bool drawn = false;
  if (fs.shouldRender) {
    auto li = typed<XrViewLocateInfo>(XR_TYPE_VIEW_LOCATE_INFO);
    li.viewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
    li.displayTime = fs.predictedDisplayTime;
    li.space = m.space;
    auto vs = typed<XrViewState>(XR_TYPE_VIEW_STATE);
    std::array<XrView, 2> v{typed<XrView>(XR_TYPE_VIEW), typed<XrView>(XR_TYPE_VIEW)};
    std::uint32_t nv = 0;
    if (XR_SUCCEEDED(xrLocateViews(m.session, &li, &vs, 2, &nv, v.data())) && nv == 2 &&
        (vs.viewStateFlags & XR_VIEW_STATE_ORIENTATION_VALID_BIT) != 0) {
      glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
      for (int e = 0; e < 2; ++e) {
        Impl::Eye& eye = m.eyes[static_cast<std::size_t>(e)];
        std::uint32_t idx = 0;
        auto ai = typed<XrSwapchainImageAcquireInfo>(XR_TYPE_SWAPCHAIN_IMAGE_ACQUIRE_INFO);
        xrAcquireSwapchainImage(eye.swapchain, &ai, &idx);
        auto swi = typed<XrSwapchainImageWaitInfo>(XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO);
        swi.timeout = XR_INFINITE_DURATION;
        xrWaitSwapchainImage(eye.swapchain, &swi);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, eye.images[idx].image, 0);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, eye.depth);
        glViewport(0, 0, eye.width, eye.height);
        const XrPosef& p = v[static_cast<std::size_t>(e)].pose;
        const XrFovf& f = v[static_cast<std::size_t>(e)].fov;
        const Camera cam = xr_eye_camera(head, {p.position.x, p.position.y, p.position.z},
                                         {p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z});
        draw(e, cam, perspective_fov(f.angleLeft, f.angleRight, f.angleUp, f.angleDown, near_m, far_m), eye.width,
             eye.height);
        auto ri = typed<XrSwapchainImageReleaseInfo>(XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO);
        xrReleaseSwapchainImage(eye.swapchain, &ri);
        auto& out = pv[static_cast<std::size_t>(e)];
        out = typed<XrCompositionLayerProjectionView>(XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW);
        out.pose = p;
        out.fov = f;
        out.subImage.swapchain = eye.swapchain;
        out.subImage.imageRect.extent = {eye.width, eye.height};
      }
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      layer.space = m.space;
      layer.viewCount = 2;
      layer.views = pv.data();
      ei.layerCount = 1;
      ei.layers = layers;
      drawn = true;
    }
  }
  if (XR_FAILED(xrEndFrame(m.session, &ei))) return false;
  if (drawn) ++submitted_;
  return drawn;
}

}  // namespace hsim::viewer
