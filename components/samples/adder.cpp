#include "samples/adder.hpp"

namespace safedoor::samples {

Adder::Adder(const std::string& name) : Component(name) {
  add_property("gain", gain_, "factor applied to the sum").range(-1e6, 1e6);
  add_event_port(a_);
  add_port(b_);
  add_port(vector_in_);
  add_port(sum_);
  add_port(vector_out_);
  add_port(updates_out_);
}

void Adder::updateHook(const Cycle&) {
  double a = 0.0, b = 0.0;
  a_.read(a);
  b_.read(b);
  sum_.write(gain_ * (a + b));
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (vector_in_.read(v) != FlowStatus::NoData) vector_out_.write(gain_ * v);
  updates_out_.write(static_cast<double>(++updates_));
}

}  // namespace safedoor::samples
