// The component base, after RTT's TaskCore: a lifecycle of virtual hooks, and an interface (properties,
// ports, operations) declared in the constructor. Unlike RTT, configureHook and startHook return a
// Result, so a refusal carries its reason, and a hook that throws leaves the component in Exception with
// the message kept.
//
// Lifecycle: PreOperational -configure-> Stopped -start-> Running -stop-> Stopped -cleanup-> PreOperational.
// Running -error()-> RunTimeError -recover()-> Running. A throwing hook -> Exception -cleanup-> PreOperational.
//
// Constructors only declare the interface: they open no file, socket or thread (the deployer builds
// components to validate a deployment). Resources are taken in configureHook and released in cleanupHook.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "runtime/cycle.hpp"
#include "runtime/operation.hpp"
#include "runtime/port.hpp"
#include "runtime/property.hpp"
#include "runtime/result.hpp"
#include "runtime/task_state.hpp"

namespace safedoor {

class Activity;
class DeploymentLoader;

class Component {
 public:
  explicit Component(std::string name);
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }
  const std::string& type() const { return type_; }
  void set_type(std::string t) { type_ = std::move(t); }

  // Lifecycle. Each returns a failure with the reason when the transition is not allowed or a hook refuses.
  Result configure();
  Result start();
  Result stop();
  Result cleanup();
  Result recover();

  TaskState state() const { return state_.load(std::memory_order_acquire); }
  bool is_running() const { auto s = state(); return s == TaskState::Running || s == TaskState::RunTimeError; }
  // Why the component is in RunTimeError or Exception, or why the last transition was refused.
  std::string message() const;

  // One cycle, called by the activity: pending operation, then updateHook (errorHook in RunTimeError),
  // then the slaves, with this cycle, if the hook did not run them. Never throws.
  void update(const Cycle& cycle) noexcept;

  // Interface.
  const std::vector<std::unique_ptr<PropertyBase>>& properties() const { return properties_; }
  const std::vector<PortBase*>& ports() const { return ports_; }
  const std::vector<std::unique_ptr<Operation>>& operations() const { return operations_; }
  PropertyBase* property(const std::string& name) const;
  PortBase* port(const std::string& name) const;
  const Operation* operation(const std::string& name) const;
  // Calls an operation: in the component's own thread between cycles when it has one and runs,
  // otherwise in the caller's thread. Its result, or why it was refused ("Instance.operation: ...").
  Expected<Value> call(const std::string& name, const std::vector<Value>& args, double timeout_s = 5.0);
  // Sets a property; refused while the component runs (its thread reads properties unguarded).
  Result set_property(const std::string& name, const Value& v);
  Result set_property_text(const std::string& name, const std::string& text);

  // Execution context.
  void set_activity(Activity* a) { activity_ = a; }
  Activity* activity() const { return activity_; }
  // Every component of the deployment, this one included, in declaration order: one list held by the
  // deployment, so that a supervisor can read their state and cycle statistics
  // (both thread-safe). Empty outside a deployment.
  const std::vector<const Component*>& peers() const { return peers_ ? *peers_ : no_peers_; }
  // File descriptors whose readability should wake an event-driven activity (for example a UDP socket).
  const std::vector<int>& event_fds() const { return event_fds_; }

 protected:
  // `return Result::failure("why");` refuses the transition with that reason.
  virtual Result configureHook() { return Result::success(); }
  virtual Result startHook() { return Result::success(); }
  virtual void updateHook(const Cycle&) {}
  virtual void errorHook(const Cycle&) {}
  virtual void stopHook() {}
  virtual void cleanupHook() {}

  // From inside updateHook: enter RunTimeError with a reason. No allocation (the text is truncated at 255).
  void error(const char* why) noexcept;
  // Runs this component's slave activities now (at most once per cycle), in `cycle`: a master that
  // knows its clock better than its activity does (FRI: the KRC's) passes it on.
  void run_slaves(const Cycle& cycle) noexcept;
  // Keeps the slaves from running this cycle: a master with nothing new for them (an FRI wake-up
  // without a valid measurement) says so, instead of the runtime running them after updateHook.
  void skip_slaves() noexcept { slaves_ran_ = true; }

  template <typename T>
  Property<T>& add_property(const std::string& name, T& ref, const std::string& description,
                            const std::string& unit = "") {
    auto p = std::make_unique<Property<T>>(name, ref, description, unit);
    Property<T>& out = *p;
    add_property_base(std::move(p));
    return out;
  }
  void add_port(PortBase& port);
  // An input port whose new data wakes this component when its activity is event-driven.
  void add_event_port(PortBase& port) {
    add_port(port);
    port.mark_event_port();
  }
  // `add_operation("reset", &Counter::reset, this, "set the count back")`; `args` names and
  // describes each parameter of the method, in order.
  template <typename Method, typename Self>
  void add_operation(const std::string& name, Method method, Self* self, const std::string& description,
                     std::vector<OperationArg> args = {}) {
    add_operation_base(make_operation(name, method, self, description, std::move(args)));
  }
  void add_event_fd(int fd) { event_fds_.push_back(fd); }
  void remove_event_fd(int fd);

 private:
  friend class Deployment;
  friend class DeploymentLoader;
  void set_name(std::string n) { name_ = std::move(n); }
  void set_peers(const std::vector<const Component*>* p) { peers_ = p; }
  void add_property_base(std::unique_ptr<PropertyBase> p);
  void add_operation_base(Operation op);
  PropertyBase* settable_property(const std::string& name, Result& why) const;
  void set_message(const char* text) noexcept;
  Result enter(TaskState from_ok1, TaskState from_ok2, TaskState to, const char* verb, Result (Component::*hook)());
  Result run_hook(Result (Component::*hook)());
  Result run_closing_hook(void (Component::*hook)(), const char* verb);
  void run_pending_operation() noexcept;

  std::string name_;
  std::string type_;
  std::atomic<TaskState> state_{TaskState::PreOperational};
  std::vector<std::unique_ptr<PropertyBase>> properties_;
  std::vector<PortBase*> ports_;
  std::vector<std::unique_ptr<Operation>> operations_;
  std::vector<int> event_fds_;
  const std::vector<const Component*>* peers_ = nullptr;
  static const std::vector<const Component*> no_peers_;
  Activity* activity_ = nullptr;
  bool slaves_ran_ = false;

  // Message buffer: written by the component's thread, read by the host (sequence-checked copy).
  std::atomic<uint32_t> message_seq_{0};
  char message_[256] = {};
  mutable std::mutex host_mutex_;  // serialises host-side lifecycle calls and direct operation calls

  // Operation mailbox: the caller posts, the component's thread runs it between cycles.
  std::mutex op_mutex_;
  std::condition_variable op_cv_;
  const Operation* op_pending_ = nullptr;
  const std::vector<Value>* op_args_ = nullptr;
  Expected<Value> op_result_;
  std::atomic<bool> op_posted_{false};
  std::atomic<bool> op_done_{false};
};

}  // namespace safedoor
