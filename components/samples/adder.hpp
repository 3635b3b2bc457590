// Adder, a sample component (components/samples): the runtime's tests and the sample deployment use it.
#pragma once
#include <Eigen/Dense>

#include "runtime/component.hpp"

namespace safedoor::samples {

// sum = gain * (a + b); `a` is an event port, so an event-driven Adder runs when `a` receives data.
class Adder : public Component {
 public:
  explicit Adder(const std::string& name);

 protected:
  void updateHook(const Cycle& cycle) override;

 private:
  double gain_ = 1.0;
  int64_t updates_ = 0;
  InputPort<double> a_{"a", "first addend"};
  InputPort<double> b_{"b", "second addend"};
  InputPort<Eigen::Vector3d> vector_in_{"vector_in", "a vector, passed through scaled by gain"};
  OutputPort<double> sum_{"sum", "gain * (a + b)"};
  OutputPort<Eigen::Vector3d> vector_out_{"vector_out", "gain * vector_in"};
  OutputPort<double> updates_out_{"updates", "number of updates so far"};
};

}  // namespace safedoor::samples
