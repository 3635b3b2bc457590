#include "video/scene_renderer.hpp"

#define GL_GLEXT_PROTOTYPES  // glBindFramebuffer, glBlitFramebuffer: exported by libOSMesa
#include <GL/osmesa.h>
#include <GL/glext.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace safedoor::video {
namespace {

// The tool's z axis marker: an arrow parallel to z, beside the tool (along its x, down at the handle), since
// on the axis itself the tool and the wrist would hide it.
constexpr double kArrowLengthM = 0.2;
constexpr double kArrowWidthM = 0.014;
constexpr double kArrowAsideM = 0.075;
// Walls behind the cabinet and beyond the door's free edge, for the picture only (not in the physics):
// a backdrop instead of black.
constexpr double kWallBehindHingeM = 0.45;
constexpr double kWallBesideHingeM = 1.6;
constexpr float kWallRgba[4] = {0.78f, 0.8f, 0.84f, 1.0f};
// The light's shadow map, in texels a side. MuJoCo's default, 4096, draws 16.7 M depth texels a frame, half
// of a frame's time in llvmpipe; at 1024 the shadows of the arm and the door differ from it in about 0.02 %
// of a 960x540 picture's pixels (bench/bench_video.py).
constexpr int kShadowMapTexels = 1024;

struct View {
  double lookat[3];
  double distance, azimuth_deg, elevation_deg, fovy_deg;
};

// Free cameras placed from the door's layout, mirrored for a left hinge (side = -1).
View view_of(const std::string& name, const sim::DoorLayout& l) {
  const double s = l.side;
  const Eigen::Vector3d& h = l.hinge_point;
  if (name == "front") return {{0.40, h.y() + s * 0.12, h.z() + 0.06}, 2.2, s * 25.0, -36.0, 45.0};
  if (name == "top") return {{h.x() - 0.2, h.y() + s * 0.14, h.z()}, 2.6, 0.0, -89.9, 26.0};
  if (name == "side") return {{0.36, h.y() + s * 0.10, h.z() - 0.02}, 2.0, s * 90.0, -12.0, 45.0};
  throw std::invalid_argument("camera '" + name + "': unknown (front, top or side)");
}

int font_scale(int height) { return height < 400 ? mjFONTSCALE_100 : height < 800 ? mjFONTSCALE_150 : mjFONTSCALE_200; }

}  // namespace

const std::vector<std::string>& camera_names() {
  static const std::vector<std::string> names = {"front", "top", "side"};
  return names;
}

Result osmesa_available() {
  OSMesaContext gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl) return Result::failure("OSMesa cannot create a context");
  std::vector<unsigned char> pixels(16 * 16 * 4);
  Result r = Result::success();
  if (!OSMesaMakeCurrent(gl, pixels.data(), GL_UNSIGNED_BYTE, 16, 16))
    r = Result::failure("OSMesa cannot make a context current");
  else if (!glGetString(GL_VERSION))
    r = Result::failure("OSMesa gives no OpenGL version");
  OSMesaDestroyContext(gl);
  return r;
}

struct SceneRenderer::Impl {
  int width = 0, height = 0;
  std::vector<unsigned char> window;  // OSMesa's own colour buffer; MuJoCo draws to its FBO
  OSMesaContext gl = nullptr;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  sim::DoorLayout layout;
  int tcp_site = -1, hinge_qpos = -1;
  std::vector<unsigned char> rgba_up;  // rows from the bottom, as OpenGL reads them
  bool gl_resources = false;

  ~Impl() {
    if (gl) {
      OSMesaMakeCurrent(gl, window.data(), GL_UNSIGNED_BYTE, width, height);
      if (gl_resources) {
        mjr_freeContext(&context);
        mjv_freeScene(&scene);
      }
      OSMesaDestroyContext(gl);
    }
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }

  void make_current() {
    if (!OSMesaMakeCurrent(gl, window.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesa: cannot make the context current");
  }

  void pose(const double* qpos, int nq, const std::string& camera_name) {
    if (nq != model->nq)
      throw std::invalid_argument("qpos has " + std::to_string(nq) + " values; the scene has " +
                                  std::to_string(model->nq));
    const View v = view_of(camera_name, layout);
    std::copy(qpos, qpos + nq, data->qpos);
    mj_forward(model, data);
    mjv_defaultCamera(&camera);
    camera.type = mjCAMERA_FREE;
    std::copy(v.lookat, v.lookat + 3, camera.lookat);
    camera.distance = v.distance;
    camera.azimuth = v.azimuth_deg;
    camera.elevation = v.elevation_deg;
    model->vis.global.fovy = static_cast<float>(v.fovy_deg);
    make_current();
    mjv_updateScene(model, data, &option, nullptr, &camera, mjCAT_ALL, &scene);
  }

  void add_tool_axis() {
    if (tcp_site < 0 || scene.ngeom >= scene.maxgeom) return;
    const mjtNum* p = data->site_xpos + 3 * tcp_site;
    const mjtNum* R = data->site_xmat + 9 * tcp_site;  // row-major: columns are the site's x, y, z axes
    mjtNum from[3], to[3];
    for (int i = 0; i < 3; ++i) {
      from[i] = p[i] + kArrowAsideM * R[3 * i];
      to[i] = from[i] + kArrowLengthM * R[3 * i + 2];
    }
    mjvGeom* g = scene.geoms + scene.ngeom++;
    const float rgba[4] = {0.9f, 0.1f, 0.1f, 1.0f};
    mjv_initGeom(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
    mjv_makeConnector(g, mjGEOM_ARROW, kArrowWidthM, from[0], from[1], from[2], to[0], to[1], to[2]);
    std::strncpy(g->label, "z", sizeof g->label - 1);
  }

  void add_walls() {
    const double back = layout.hinge_point.x() + kWallBehindHingeM;
    const double beside = layout.hinge_point.y() + layout.side * kWallBesideHingeM;
    const mjtNum mat[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const mjtNum back_size[3] = {0.01, 3.0, 1.2}, back_pos[3] = {back, 0.0, 1.2};
    const mjtNum side_size[3] = {2.0, 0.01, 1.2}, side_pos[3] = {back - 2.0, beside, 1.2};
    if (scene.ngeom + 2 > scene.maxgeom) return;
    mjv_initGeom(scene.geoms + scene.ngeom++, mjGEOM_BOX, back_size, back_pos, mat, kWallRgba);
    mjv_initGeom(scene.geoms + scene.ngeom++, mjGEOM_BOX, side_size, side_pos, mat, kWallRgba);
  }

  // The framebuffer pictures are read from: MuJoCo's multisampled one resolved into its plain one
  // (offFBO_r), or the plain one itself without multisampling. Left bound for drawing and reading, so that
  // the overlay is drawn on the resolved picture: text and its box are pixel-aligned, multisampling would
  // only multiply their cost.
  void resolve() {
    if (context.offSamples > 0) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, context.offFBO);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, context.offFBO_r);
      glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, context.offFBO_r);
    }
  }

  // RGB rows from the top into `out`. RGBA is what llvmpipe reads without converting.
  void read(unsigned char* out) {
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba_up.data());
    glBindFramebuffer(GL_FRAMEBUFFER, context.offFBO);  // where mjr_render draws
    const std::size_t w = static_cast<std::size_t>(width);
    for (int y = 0; y < height; ++y) {
      const unsigned char* src = rgba_up.data() + static_cast<std::size_t>(height - 1 - y) * w * 4;
      unsigned char* dst = out + static_cast<std::size_t>(y) * w * 3;
      for (std::size_t x = 0; x < w; ++x, src += 4, dst += 3) {
        dst[0] = src[0];
        dst[1] = src[1];
        dst[2] = src[2];
      }
    }
  }
};

SceneRenderer::SceneRenderer(const sim::DoorSceneParams& scene, const std::string& models_dir, int width,
                             int height, int samples)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  if (width < 16 || height < 16 || width > 4096 || height > 4096)
    throw std::invalid_argument("size " + std::to_string(width) + "x" + std::to_string(height) +
                                ": each side must be within [16, 4096] pixels");
  if (samples < 0 || samples > 16) throw std::invalid_argument("samples must be within [0, 16]");
  r.width = width;
  r.height = height;
  r.layout = sim::door_layout(scene);
  r.model = sim::load_model_from_string(sim::build_door_scene_mjcf(scene, models_dir));
  r.model->vis.global.offwidth = width;
  r.model->vis.global.offheight = height;
  r.model->vis.quality.offsamples = samples;
  r.model->vis.quality.shadowsize = kShadowMapTexels;
  // Softer than MuJoCo's defaults under the scene's light from above: surfaces facing up stay below white.
  for (int i = 0; i < 3; ++i) {
    r.model->vis.headlight.ambient[i] = 0.3f;
    r.model->vis.headlight.diffuse[i] = 0.4f;
    r.model->vis.headlight.specular[i] = 0.1f;
    for (int l = 0; l < r.model->nlight; ++l) r.model->light_diffuse[3 * l + i] = 0.45f;
  }
  r.data = mj_makeData(r.model);
  r.tcp_site = mj_name2id(r.model, mjOBJ_SITE, sim::kTcpSite);
  const int hinge = mj_name2id(r.model, mjOBJ_JOINT, sim::kHingeJoint);
  r.hinge_qpos = hinge >= 0 ? r.model->jnt_qposadr[hinge] : -1;
  r.rgba_up.resize(static_cast<std::size_t>(width) * height * 4);
  r.window.resize(static_cast<std::size_t>(width) * height * 4);

  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.gl) {
    throw std::runtime_error("OSMesa: cannot create a context (Mesa's libOSMesa, Debian package libosmesa6)");
  }
  mjv_defaultScene(&r.scene);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.context);
  r.make_current();
  mjv_makeScene(r.model, &r.scene, 2000);
  mjr_makeContext(r.model, &r.context, font_scale(height));
  r.gl_resources = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN || r.context.offWidth < width || r.context.offHeight < height) {
    throw std::runtime_error("MuJoCo: no offscreen framebuffer of " + std::to_string(width) + "x" +
                             std::to_string(height) + " in this OpenGL context");
  }
}

SceneRenderer::~SceneRenderer() = default;

int SceneRenderer::width() const { return impl_->width; }
int SceneRenderer::height() const { return impl_->height; }
int SceneRenderer::nq() const { return impl_->model->nq; }
int SceneRenderer::hinge_qpos() const { return impl_->hinge_qpos; }

std::vector<std::string> SceneRenderer::body_names() const {
  std::vector<std::string> out;
  for (int b = 0; b < impl_->model->nbody; ++b) {
    const char* n = mj_id2name(impl_->model, mjOBJ_BODY, b);
    out.emplace_back(n ? n : "");
  }
  return out;
}

void SceneRenderer::render(const double* qpos, int nq, const std::string& camera,
                           const std::vector<OverlayText>& overlay, unsigned char* rgb) {
  Impl& r = *impl_;
  r.pose(qpos, nq, camera);
  r.add_walls();
  r.add_tool_axis();
  r.scene.flags[mjRND_SEGMENT] = r.scene.flags[mjRND_IDCOLOR] = 0;
  const mjrRect viewport = {0, 0, r.width, r.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  mjr_render(viewport, &r.scene, &r.context);
  r.resolve();
  for (const OverlayText& t : overlay)
    mjr_overlay(mjFONT_NORMAL, t.corner, viewport, t.left.c_str(), t.right.empty() ? nullptr : t.right.c_str(),
                &r.context);
  r.read(rgb);
}

void SceneRenderer::segment(const double* qpos, int nq, const std::string& camera, int* body) {
  Impl& r = *impl_;
  r.pose(qpos, nq, camera);
  r.scene.flags[mjRND_SEGMENT] = r.scene.flags[mjRND_IDCOLOR] = 1;
  const mjrRect viewport = {0, 0, r.width, r.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  mjr_render(viewport, &r.scene, &r.context);
  r.scene.flags[mjRND_SEGMENT] = r.scene.flags[mjRND_IDCOLOR] = 0;
  r.resolve();
  std::vector<unsigned char> rgb(static_cast<std::size_t>(r.width) * r.height * 3);
  r.read(rgb.data());
  // IDCOLOR: the colour is (index of the scene geom) + 1, little-endian in r, g, b.
  for (std::size_t i = 0; i < static_cast<std::size_t>(r.width) * r.height; ++i) {
    const int id = rgb[3 * i] + 256 * rgb[3 * i + 1] + 65536 * rgb[3 * i + 2] - 1;
    const mjvGeom* g = id >= 0 && id < r.scene.ngeom ? r.scene.geoms + id : nullptr;
    body[i] = g && g->objtype == mjOBJ_GEOM && g->objid >= 0 ? r.model->geom_bodyid[g->objid] : -1;
  }
}

}  // namespace safedoor::video
