// SceneRenderer: pictures of the door scene (lwr_sim/door_scene.hpp) at a recorded configuration
// (lwr_sim/scene_state.hpp), by MuJoCo 2.2's own renderer in an OSMesa context: no display, no GPU.
// It builds the same model as the emulator from the same parameters, sets qpos, and renders into
// MuJoCo's offscreen framebuffer (mjFB_OFFSCREEN), with text overlays and an arrow along the
// tool's z axis (the pulling direction of the strategy).
//
// Host-side only, after a run: it allocates, and its calls take milliseconds. Not thread-safe; each
// call makes its own OSMesa context current, so several renderers may live in one process.
#pragma once

#include "lwr_sim/door_scene.hpp"
#include "runtime/result.hpp"

#include <memory>
#include <string>
#include <vector>

namespace safedoor::video {

// Text in a corner of the picture: `left` and `right` are two columns, lines separated by '\n'.
struct OverlayText {
  enum Corner { TopLeft = 0, TopRight, BottomLeft, BottomRight };
  Corner corner = TopLeft;
  std::string left, right;
};

// The fixed views. "front" (the default): the arm, the door, its cabinet and the box, from above and
// behind the robot, a little to the hinge side; "top": from above the hinge, looking down on the door's sweep and
// the box; "side": from the hinge side, level with the counter.
const std::vector<std::string>& camera_names();

// Whether an OSMesa context can be made in this process, or why not: checked before a run that is to be
// rendered, so that it is refused at once rather than after the run.
Result osmesa_available();

class SceneRenderer {
 public:
  // Throws std::runtime_error (no OSMesa context, a bad scene, an unknown size) with the reason.
  // `samples`: multisampling of the offscreen buffer (0: none, as segment() wants it exact).
  SceneRenderer(const sim::DoorSceneParams& scene, const std::string& models_dir, int width, int height,
                int samples = 4);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const;
  int height() const;
  int nq() const;                  // qpos values a configuration must have
  int hinge_qpos() const;          // index of the door's hinge angle in qpos
  std::vector<std::string> body_names() const;

  // RGB, rows from the top, width * height * 3 bytes into `rgb`. Throws std::invalid_argument for a
  // wrong nq or an unknown camera.
  void render(const double* qpos, int nq, const std::string& camera, const std::vector<OverlayText>& overlay,
              unsigned char* rgb);
  // The body seen at each pixel (-1: none), rows from the top, width * height ints into `body`.
  void segment(const double* qpos, int nq, const std::string& camera, int* body);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace safedoor::video
