#include "gauntlet/sensors/camera_renderer.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>

#include "gauntlet/core/error.h"
#include "gauntlet/sim/mjcf_model.h"

namespace gauntlet::sensors {
namespace {

std::string Format(double x) {
  std::ostringstream ss;
  ss.precision(12);
  ss << x;
  return ss.str();
}

// The process's one EGL display and context (DESIGN §2 recipe): a
// surfaceless Mesa display (llvmpipe on CPU; a GPU's driver when one is
// there), RGBA8, depth 24, stencil 8, desktop OpenGL, no surface. Created
// on first use; released at exit.
class EglContext {
 public:
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  static EglContext& Get() {
    static EglContext context;
    return context;
  }

  // Makes the context current on the calling thread.
  void MakeCurrent() const {
    if (eglGetCurrentContext() == context_) return;
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
      throw RunError("EGL: eglMakeCurrent failed (error 0x" + Hex(eglGetError()) + ")");
    }
  }

  // Rendering is serialised: one GL context serves every renderer.
  std::mutex& mutex() { return mutex_; }

 private:
  EglContext() {
    const auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_display == nullptr) throw RunError("EGL: eglGetPlatformDisplayEXT is not available");
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || eglInitialize(display_, &major, &minor) != EGL_TRUE) {
      throw RunError("EGL: no surfaceless display (error 0x" + Hex(eglGetError()) +
                     "); are libegl-mesa0 and libgl1-mesa-dri installed?");
    }
    // Surfaceless displays have no window configs: ask for pbuffer ones (the
    // default surface type is a window).
    const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                 EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8,
                                 EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8,
                                 EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (eglChooseConfig(display_, attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
      eglTerminate(display_);
      throw RunError("EGL: no RGBA8 / depth 24 / stencil 8 OpenGL config");
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      eglTerminate(display_);
      throw RunError("EGL: cannot bind the OpenGL API");
    }
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) {
      eglTerminate(display_);
      throw RunError("EGL: cannot create a context (error 0x" + Hex(eglGetError()) + ")");
    }
  }

  ~EglContext() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }

  static std::string Hex(EGLint code) {
    std::ostringstream ss;
    ss << std::hex << code;
    return ss.str();
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::mutex mutex_;
};

}  // namespace

double PinholeIntrinsics::fy() const { return 0.5 * height / std::tan(0.5 * fovy_deg * std::numbers::pi / 180.0); }
double PinholeIntrinsics::fx() const { return fy(); }
double PinholeIntrinsics::cx() const { return 0.5 * width; }
double PinholeIntrinsics::cy() const { return 0.5 * height; }

void PinholeIntrinsics::Validate() const {
  const auto check = [](bool ok, const std::string& field, double value, const std::string& rule) {
    if (!ok) throw InputError("camera." + field + " = " + Format(value) + ": " + rule);
  };
  check(width >= 1 && width <= 8192, "width", width, "must be in [1, 8192]");
  check(height >= 1 && height <= 8192, "height", height, "must be in [1, 8192]");
  check(fovy_deg > 0.0 && fovy_deg < 180.0, "fovy_deg", fovy_deg, "must be in (0, 180)");
  check(znear_m > 0.0, "znear_m", znear_m, "must be > 0");
  check(zfar_m > znear_m, "zfar_m", zfar_m, "must be > znear_m (" + Format(znear_m) + ")");
}

struct CameraRenderer::Impl {
  PinholeIntrinsics intrinsics;
  sim::MjModelPtr model;
  sim::MjDataPtr data;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  std::vector<std::uint8_t> rgb_up;  // bottom-up rows, as GL reads them
  std::vector<float> depth_up;
};

CameraRenderer::CameraRenderer(const std::string& mjcf, const PinholeIntrinsics& intrinsics)
    : impl_(std::make_unique<Impl>()) {
  intrinsics.Validate();
  Impl& s = *impl_;
  s.intrinsics = intrinsics;
  s.model = sim::LoadMjcf(mjcf, "the camera's world");
  mjModel* m = s.model.get();
  // The offscreen buffer must hold the image.
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, intrinsics.width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, intrinsics.height);
  // No multisampling: MuJoCo resolves an MSAA depth buffer by taking one
  // sample per pixel, 0.375 px from its centre, which bends depth on sloped
  // surfaces by that much (measured: 0.6 % on the floor 2 m ahead).
  m->vis.quality.offsamples = 0;
  s.data = sim::MakeData(m);
  mj_forward(m, s.data.get());
  EglContext& egl = EglContext::Get();
  std::lock_guard<std::mutex> lock(egl.mutex());
  egl.MakeCurrent();
  mjv_defaultScene(&s.scene);
  mjv_makeScene(m, &s.scene, 10000);
  mjv_defaultOption(&s.option);
  mjv_defaultCamera(&s.camera);
  mjr_defaultContext(&s.context);
  mjr_makeContext(m, &s.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  if (s.context.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&s.context);
    mjv_freeScene(&s.scene);
    throw RunError("MuJoCo renderer: no offscreen buffer in the EGL context");
  }
}

CameraRenderer::~CameraRenderer() {
  EglContext& egl = EglContext::Get();
  std::lock_guard<std::mutex> lock(egl.mutex());
  egl.MakeCurrent();
  mjr_freeContext(&impl_->context);
  mjv_freeScene(&impl_->scene);
}

const PinholeIntrinsics& CameraRenderer::intrinsics() const { return impl_->intrinsics; }

RenderedImage CameraRenderer::Render(const Pose& X_WC) {
  Impl& s = *impl_;
  const PinholeIntrinsics& k = s.intrinsics;
  EglContext& egl = EglContext::Get();
  std::lock_guard<std::mutex> lock(egl.mutex());
  egl.MakeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  mjv_updateScene(s.model.get(), s.data.get(), &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  // Both eyes at the camera: forward = z_C, up = -y_C in W; a symmetric
  // frustum of the vertical field of view (the horizontal follows from the
  // viewport's aspect ratio, so pixels are square).
  const Eigen::Vector3d p = X_WC.translation();
  const Eigen::Vector3d forward = X_WC.linear().col(2);
  const Eigen::Vector3d up = -X_WC.linear().col(1);
  const double half_height = k.znear_m * std::tan(0.5 * k.fovy_deg * std::numbers::pi / 180.0);
  for (mjvGLCamera& eye : s.scene.camera) {
    for (int a = 0; a < 3; ++a) {
      eye.pos[a] = static_cast<float>(p[a]);
      eye.forward[a] = static_cast<float>(forward[a]);
      eye.up[a] = static_cast<float>(up[a]);
    }
    eye.frustum_center = 0.0f;
    eye.frustum_bottom = static_cast<float>(-half_height);
    eye.frustum_top = static_cast<float>(half_height);
    eye.frustum_near = static_cast<float>(k.znear_m);
    eye.frustum_far = static_cast<float>(k.zfar_m);
  }
  const mjrRect viewport = {0, 0, k.width, k.height};
  mjr_render(viewport, &s.scene, &s.context);
  const auto pixels = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
  s.rgb_up.resize(3 * pixels);
  s.depth_up.resize(pixels);
  mjr_readPixels(s.rgb_up.data(), s.depth_up.data(), viewport, &s.context);

  // Rows top-down; the depth buffer's d to metres: z = zn / (1 - d (1 - zn/zf)).
  RenderedImage out;
  out.width = k.width;
  out.height = k.height;
  out.rgb.resize(3 * pixels);
  out.depth_m.resize(pixels);
  const double zn = k.znear_m, ratio = 1.0 - k.znear_m / k.zfar_m;
  const auto row_bytes = static_cast<std::size_t>(3 * k.width);
  for (int r = 0; r < k.height; ++r) {
    const auto from = static_cast<std::size_t>(k.height - 1 - r), to = static_cast<std::size_t>(r);
    std::copy_n(s.rgb_up.begin() + static_cast<std::ptrdiff_t>(from * row_bytes), row_bytes,
                out.rgb.begin() + static_cast<std::ptrdiff_t>(to * row_bytes));
    for (int c = 0; c < k.width; ++c) {
      const double d = s.depth_up[from * static_cast<std::size_t>(k.width) + static_cast<std::size_t>(c)];
      out.depth_m[to * static_cast<std::size_t>(k.width) + static_cast<std::size_t>(c)] =
          d >= 1.0 ? std::numeric_limits<float>::infinity() : static_cast<float>(zn / (1.0 - d * ratio));
    }
  }
  return out;
}

}  // namespace gauntlet::sensors
