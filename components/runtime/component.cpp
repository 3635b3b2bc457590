#include "runtime/component.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "runtime/activity.hpp"

namespace safedoor {

std::string PortBase::full_name() const { return (owner_ ? owner_->name() : std::string("?")) + "." + name_; }

Expected<Value> Operation::invoke(const std::vector<Value>& args) const {
  if (args.size() != args_.size())
    return Result::failure("takes " + std::to_string(args_.size()) + " argument(s), got " +
                           std::to_string(args.size()));
  return fn_(args);
}

const std::vector<const Component*> Component::no_peers_;

Component::Component(std::string name) : name_(std::move(name)) {}

Component::~Component() = default;

void Component::set_message(const char* text) noexcept {
  message_seq_.fetch_add(1, std::memory_order_acq_rel);  // odd: being written
  std::strncpy(message_, text, sizeof message_ - 1);
  message_[sizeof message_ - 1] = '\0';
  message_seq_.fetch_add(1, std::memory_order_acq_rel);
}

std::string Component::message() const {
  char copy[sizeof message_];
  for (;;) {
    uint32_t s0 = message_seq_.load(std::memory_order_acquire);
    if (s0 & 1u) continue;
    std::memcpy(copy, message_, sizeof copy);
    if (message_seq_.load(std::memory_order_acquire) == s0) break;
  }
  copy[sizeof copy - 1] = '\0';
  return copy;
}

void Component::error(const char* why) noexcept {
  set_message(why);
  TaskState expected = TaskState::Running;
  state_.compare_exchange_strong(expected, TaskState::RunTimeError, std::memory_order_acq_rel);
}

// The hook's own refusal as it is, or its exception as a refusal that leaves the component in Exception.
Result Component::run_hook(Result (Component::*hook)()) {
  std::string why;
  try {
    Result r = (this->*hook)();
    if (!r && r.message.empty()) r.message = "the hook refused without a reason";
    return r;
  } catch (const std::exception& e) {
    why = e.what();
  } catch (...) {
    why = "unknown exception";
  }
  set_message(("exception: " + why).c_str());
  state_.store(TaskState::Exception, std::memory_order_release);
  return Result::failure("exception: " + why);
}

// stopHook or cleanupHook: its exception leaves the component in Exception, refused as "<name>: <verb>: exception".
Result Component::run_closing_hook(void (Component::*hook)(), const char* verb) {
  try {
    (this->*hook)();
  } catch (const std::exception& e) {
    set_message((std::string("exception: ") + e.what()).c_str());
    state_.store(TaskState::Exception, std::memory_order_release);
    return Result::failure(name_ + ": " + verb + ": exception: " + e.what());
  }
  return Result::success();
}

Result Component::enter(TaskState ok1, TaskState ok2, TaskState to, const char* verb, Result (Component::*hook)()) {
  std::lock_guard<std::mutex> lock(host_mutex_);
  TaskState from = state();
  if (from != ok1 && from != ok2) {
    std::string why = std::string("cannot ") + verb + " " + name_ + ": it is " + to_string(from);
    if (from == TaskState::Exception) why += " (" + message() + "); call cleanup() first";
    return Result::failure(why);
  }
  if (Result r = run_hook(hook); !r) return Result::failure(name_ + ": " + verb + " refused: " + r.message);
  state_.store(to, std::memory_order_release);
  if (to == TaskState::Running || to == TaskState::Stopped) set_message("");
  return Result::success();
}

Result Component::configure() {
  return enter(TaskState::PreOperational, TaskState::Stopped, TaskState::Stopped, "configure", &Component::configureHook);
}

Result Component::start() {
  return enter(TaskState::Stopped, TaskState::Stopped, TaskState::Running, "start", &Component::startHook);
}

Result Component::stop() {
  std::lock_guard<std::mutex> lock(host_mutex_);
  TaskState from = state();
  if (from != TaskState::Running && from != TaskState::RunTimeError)
    return Result::failure("cannot stop " + name_ + ": it is " + std::string(to_string(from)));
  // Leave Running first so that the activity no longer calls updateHook while stopHook runs.
  state_.store(TaskState::Stopped, std::memory_order_release);
  return run_closing_hook(&Component::stopHook, "stop");
}

Result Component::cleanup() {
  std::lock_guard<std::mutex> lock(host_mutex_);
  TaskState from = state();
  if (from != TaskState::Stopped && from != TaskState::Exception)
    return Result::failure("cannot clean up " + name_ + ": it is " + std::string(to_string(from)) +
                           (from == TaskState::PreOperational ? " already" : "; stop it first"));
  if (Result r = run_closing_hook(&Component::cleanupHook, "cleanup"); !r) return r;
  state_.store(TaskState::PreOperational, std::memory_order_release);
  set_message("");
  return Result::success();
}

Result Component::recover() {
  std::lock_guard<std::mutex> lock(host_mutex_);
  TaskState from = state();
  if (from != TaskState::RunTimeError)
    return Result::failure("cannot recover " + name_ + ": it is " + std::string(to_string(from)) +
                           (from == TaskState::Exception ? "; an Exception is left with cleanup()" : ""));
  state_.store(TaskState::Running, std::memory_order_release);
  set_message("");
  return Result::success();
}

void Component::update(const Cycle& cycle) noexcept {
  TaskState s = state();
  if (s != TaskState::Running && s != TaskState::RunTimeError) return;
  slaves_ran_ = false;
  run_pending_operation();
  try {
    if (state() == TaskState::Running) updateHook(cycle);
    else errorHook(cycle);
  } catch (const std::exception& e) {
    set_message(e.what());
    state_.store(TaskState::Exception, std::memory_order_release);
  } catch (...) {
    set_message("unknown exception in updateHook");
    state_.store(TaskState::Exception, std::memory_order_release);
  }
  if (!slaves_ran_) run_slaves(cycle);
}

void Component::run_slaves(const Cycle& cycle) noexcept {
  if (slaves_ran_) return;
  slaves_ran_ = true;
  if (activity_) activity_->run_slaves(cycle);
}

void Component::add_property_base(std::unique_ptr<PropertyBase> p) {
  if (property(p->name())) throw std::logic_error(name_ + ": property " + p->name() + " declared twice");
  properties_.push_back(std::move(p));
}

void Component::add_port(PortBase& port) {
  if (this->port(port.name())) throw std::logic_error(name_ + ": port " + port.name() + " declared twice");
  port.set_owner(this);
  ports_.push_back(&port);
}

void Component::add_operation_base(Operation op) {
  if (operation(op.name())) throw std::logic_error(name_ + ": operation " + op.name() + " declared twice");
  operations_.push_back(std::make_unique<Operation>(std::move(op)));
}

void Component::remove_event_fd(int fd) {
  event_fds_.erase(std::remove(event_fds_.begin(), event_fds_.end(), fd), event_fds_.end());
}

PropertyBase* Component::property(const std::string& name) const {
  for (auto& p : properties_)
    if (p->name() == name) return p.get();
  return nullptr;
}

PortBase* Component::port(const std::string& name) const {
  for (auto* p : ports_)
    if (p->name() == name) return p;
  return nullptr;
}

const Operation* Component::operation(const std::string& name) const {
  for (auto& o : operations_)
    if (o->name() == name) return o.get();
  return nullptr;
}

// The property `name` if it may be set now, else nullptr with the reason in `why`.
PropertyBase* Component::settable_property(const std::string& name, Result& why) const {
  PropertyBase* p = property(name);
  if (!p) why = Result::failure(name_ + " has no property '" + name + "'");
  else if (is_running())
    why = Result::failure(name_ + "." + name + ": cannot set a property while " + name_ + " runs; stop it first");
  else return p;
  return nullptr;
}

Result Component::set_property(const std::string& name, const Value& v) {
  Result r;
  PropertyBase* p = settable_property(name, r);
  if (!p) return r;
  if (Result r = p->set(v); !r) return Result::failure(name_ + "." + name + ": " + r.message);
  return Result::success();
}

Result Component::set_property_text(const std::string& name, const std::string& text) {
  Result r;
  PropertyBase* p = settable_property(name, r);
  if (!p) return r;
  if (Result r = p->set_text(text); !r) return Result::failure(name_ + "." + name + ": " + r.message);
  return Result::success();
}

namespace {
// An operation's outcome; an exception (a bug: operations refuse with a Result) becomes a refusal too.
Expected<Value> invoke_guarded(const Operation& op, const std::vector<Value>& args) noexcept {
  try {
    return op.invoke(args);
  } catch (const std::exception& e) {
    return Result::failure(std::string("exception: ") + e.what());
  } catch (...) {
    return Result::failure("unknown exception");
  }
}
}  // namespace

void Component::run_pending_operation() noexcept {
  if (!op_posted_.load(std::memory_order_acquire)) return;
  op_result_ = invoke_guarded(*op_pending_, *op_args_);
  op_posted_.store(false, std::memory_order_release);
  op_done_.store(true, std::memory_order_release);
  op_cv_.notify_all();
}

Expected<Value> Component::call(const std::string& name, const std::vector<Value>& args, double timeout_s) {
  const Operation* op = operation(name);
  if (!op) return Result::failure(name_ + " has no operation '" + name + "'");
  const std::string prefix = name_ + "." + name + ": ";
  Activity* root = activity_;
  while (root && root->master()) root = root->master();
  bool threaded = root && root->threaded() && is_running();
  Expected<Value> out;
  if (!threaded) {
    std::lock_guard<std::mutex> lock(host_mutex_);
    out = invoke_guarded(*op, args);
  } else {
    std::unique_lock<std::mutex> lock(op_mutex_);  // one caller at a time; the component's thread never takes it
    op_pending_ = op;
    op_args_ = &args;
    op_done_.store(false, std::memory_order_release);
    op_posted_.store(true, std::memory_order_release);
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!op_done_.load(std::memory_order_acquire)) {
      // Short waits: the component's thread notifies without the mutex, so a wake-up may be missed.
      op_cv_.wait_for(lock, std::chrono::milliseconds(1));
      if (std::chrono::steady_clock::now() > deadline && !op_done_.load(std::memory_order_acquire)) {
        bool withdrawn = op_posted_.exchange(false, std::memory_order_acq_rel);
        if (withdrawn)
          return Result::failure(prefix + "not executed within " + std::to_string(timeout_s) +
                                 " s (is the component's activity running?)");
      }
    }
    out = std::move(op_result_);
  }
  if (!out) out.message = prefix + out.message;
  return out;
}

}  // namespace safedoor
