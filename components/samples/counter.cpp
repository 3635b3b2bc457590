#include "samples/counter.hpp"

#include <stdexcept>

namespace safedoor::samples {

Counter::Counter(const std::string& name) : Component(name) {
  add_property("step", step_, "increment per cycle").range(-1000, 1000);
  add_property("start_value", start_value_, "count after configure");
  add_property("error_at", error_at_, "enter RunTimeError when the count reaches this (-1: never)");
  add_property("throw_at", throw_at_, "throw from updateHook when the count reaches this (-1: never)");
  add_property("refuse_configure", refuse_configure_, "configureHook refuses (for tests)");
  add_property("direction", direction_, "direction of the vector output");
  add_port(count_out_);
  add_port(time_out_);
  add_port(vector_out_);
  add_operation("reset", &Counter::reset, this, "set the count back to start_value; returns it");
  add_operation("add", &Counter::add, this, "add n to the count; returns the new count", {{"n", "amount to add"}});
}

double Counter::reset() { return count_ = start_value_; }

double Counter::add(double n) { return count_ += n; }

Result Counter::configureHook() {
  if (refuse_configure_) return Result::failure("refuse_configure is set");
  count_ = start_value_;
  error_cycles_ = 0;
  return Result::success();
}

void Counter::updateHook(const Cycle& cycle) {
  count_ += static_cast<double>(step_);
  count_out_.write(count_);
  time_out_.write(cycle.time_s);
  vector_out_.write(count_ * direction_);
  if (throw_at_ >= 0 && count_ >= static_cast<double>(throw_at_)) throw std::runtime_error("count reached throw_at");
  if (error_at_ >= 0 && count_ >= static_cast<double>(error_at_)) error("count reached error_at");
}

void Counter::errorHook(const Cycle&) { ++error_cycles_; }

void Counter::cleanupHook() { count_ = 0.0; }

}  // namespace safedoor::samples
