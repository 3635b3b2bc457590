#include "video/scene_recorder.hpp"
#include "video/register.hpp"
#include "runtime/factory.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace safedoor::video {

SceneRecorder::SceneRecorder(const std::string& name) : Component(name) {
  add_property("path", path_, "file written at stop (CSV: t_s, qpos0..); checked writable at configure");
  add_property("capacity", capacity_, "samples kept; later ones are counted as dropped").range(1, 10000000);
  add_port(scene_in_);
  add_port(recorded_);
}

Result SceneRecorder::configureHook() {
  if (path_.empty()) return Result::failure("path: no file to write the recording to");
  std::FILE* f = std::fopen(path_.c_str(), "w");  // refused here, before the run, not at its end
  if (!f) return Result::failure("path " + path_ + ": cannot write (" + std::strerror(errno) + ")");
  std::fclose(f);
  rows_.assign(static_cast<std::size_t>(capacity_) * kRow, 0.0);
  count_ = nq_ = 0;
  dropped_ = 0;
  recorded_.write(0);
  return Result::success();
}

void SceneRecorder::updateHook(const Cycle& cycle) {
  if (scene_in_.read(sample_) == FlowStatus::NoData) return;
  if (count_ >= capacity_) {
    ++dropped_;
    return;
  }
  nq_ = sample_.nq;
  double* row = rows_.data() + static_cast<std::size_t>(count_) * kRow;
  row[0] = cycle.time_s;
  std::copy(sample_.qpos, sample_.qpos + sim::kSceneStateMaxQpos, row + 1);
  recorded_.write(++count_);
}

Result SceneRecorder::write_file() const {
  std::FILE* f = std::fopen(path_.c_str(), "w");
  if (!f) return Result::failure(path_ + ": " + std::strerror(errno));
  std::fprintf(f, "# SceneRecorder %s: %d samples, %lld dropped (capacity %d)\nt_s", name().c_str(), count_,
               static_cast<long long>(dropped_), capacity_);
  for (int i = 0; i < nq_; ++i) std::fprintf(f, ",qpos%d", i);
  std::fputc('\n', f);
  for (int k = 0; k < count_; ++k) {
    const double* row = rows_.data() + static_cast<std::size_t>(k) * kRow;
    std::fprintf(f, "%.9f", row[0]);
    for (int i = 0; i < nq_; ++i) std::fprintf(f, ",%.9g", row[1 + i]);
    std::fputc('\n', f);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) return Result::failure(path_ + ": write failed");
  return Result::success();
}

void SceneRecorder::stopHook() {
  if (Result r = write_file(); !r) std::fprintf(stderr, "SceneRecorder %s: %s\n", name().c_str(), r.message.c_str());
}

void SceneRecorder::cleanupHook() {
  rows_.clear();
  rows_.shrink_to_fit();
}

void register_components() {
  ComponentFactory::instance().add<SceneRecorder>(
      "SceneRecorder", "records LWRSim's sceneState at its period, for a video rendered after the run "
                       "(components/video)");
}

}  // namespace safedoor::video
