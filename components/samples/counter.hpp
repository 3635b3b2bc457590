// Counter, a sample component (components/samples): the runtime's tests and the sample deployment use it.
#pragma once
#include <Eigen/Dense>

#include "runtime/component.hpp"

namespace safedoor::samples {

// Counts its cycles: `count` += `step` every update. Offers reset() and add(n).
// `error_at` / `throw_at` make it enter RunTimeError / throw when the count reaches them (tests).
class Counter : public Component {
 public:
  explicit Counter(const std::string& name);
  double reset();
  double add(double n);

 protected:
  Result configureHook() override;
  void updateHook(const Cycle& cycle) override;
  void errorHook(const Cycle& cycle) override;
  void cleanupHook() override;

 private:
  int64_t step_ = 1;
  double start_value_ = 0.0;
  int64_t error_at_ = -1;
  int64_t throw_at_ = -1;
  bool refuse_configure_ = false;
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();
  double count_ = 0.0;
  int64_t error_cycles_ = 0;
  OutputPort<double> count_out_{"count", "the count after this cycle"};
  OutputPort<double> time_out_{"time", "cycle time in seconds (simulated in lockstep)"};
  OutputPort<Eigen::Vector3d> vector_out_{"vector", "count times direction"};
};

}  // namespace safedoor::samples
