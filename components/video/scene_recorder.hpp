// SceneRecorder: samples the scene's configuration (LWRSim's sceneState, lwr_sim/scene_state.hpp)
// once a cycle of its own activity, for a video rendered after the run (scene_renderer.hpp). Run it
// at the frame rate on a non-real-time periodic activity, off the 1 ms path: it only reads a port.
//
// The buffer is sized at configure (`capacity` samples); a full buffer keeps the first samples and
// counts the rest as dropped. The file is written at stop: a comment line, a header
// `t_s,qpos0,...`, then one line a sample, where t_s is the cycle's time (Cycle::time_s: simulated in
// lockstep, CLOCK_MONOTONIC in real time).
#pragma once

#include "lwr_sim/scene_state.hpp"
#include "runtime/component.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace safedoor::video {

class SceneRecorder : public Component {
 public:
  explicit SceneRecorder(const std::string& name);

 protected:
  Result configureHook() override;
  void updateHook(const Cycle& cycle) override;
  void stopHook() override;
  void cleanupHook() override;

 private:
  static constexpr int kRow = 1 + sim::kSceneStateMaxQpos;  // time, then qpos
  Result write_file() const;

  std::string path_;
  int capacity_ = 30000;
  std::vector<double> rows_;  // capacity_ * kRow, sized at configure
  int count_ = 0;
  int nq_ = 0;
  std::int64_t dropped_ = 0;
  sim::SceneState sample_;
  InputPort<sim::SceneState> scene_in_{"sceneState", "the scene's qpos (LWRSim.sceneState)"};
  OutputPort<int> recorded_{"recorded", "samples recorded since configure"};
};

}  // namespace safedoor::video
