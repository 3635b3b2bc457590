#include "fault_proxy/udp_fault_proxy.hpp"
#include "fault_proxy/register.hpp"

#include "fri/fri_types.hpp"
#include "runtime/activity.hpp"
#include "runtime/factory.hpp"

#include <algorithm>
#include <exception>
#include <stdexcept>

namespace safedoor::faults {
namespace {

// Where the all-float parts begin (docs/fri-1.0-wire.md): a measurement's robot data, a command's
// robot command after cmdFlags. A NaN written there is a NaN in a field the controller would use.
constexpr std::size_t kMeasurementRobotData = 216;
constexpr std::size_t kCommandRobotCommand = 144;
constexpr std::size_t kHeaderSize = 8;
constexpr std::uint32_t kQuietNaN = 0x7fc00000u;

// Simulated times are whole nanoseconds turned into seconds: a datagram due "now" is due.
constexpr double kTimeTolerance_s = 1e-9;

// What set_fault may change while the proxy runs; the sockets and the seed are set at configure.
bool is_link_property(const std::string& name) {
  return name == "link" || name == "local_host" || name == "krc_side_port" || name == "remote_host" || name == "remote_port" ||
         name == "seed";
}

Result mode_problem(const std::string& m) {
  return m == "flip" || m == "nan" || m == "mixed" ? Result::success()
                                                   : Result::failure("'" + m + "' is not one of 'flip', 'nan', 'mixed'");
}

UdpFaultProxy::Mode parse_mode(const std::string& m) {
  return m == "flip" ? UdpFaultProxy::Mode::Flip : m == "nan" ? UdpFaultProxy::Mode::Nan : UdpFaultProxy::Mode::Mixed;
}

}  // namespace

Strings UdpFaultProxy::stat_names() {
  Strings out;
  for (const char* prefix : {"msr_", "cmd_"})
    for (const char* n : kDirectionStatNames) out.push_back(std::string(prefix) + n);
  for (const char* n : kSharedStatNames) out.emplace_back(n);
  return out;
}

void UdpFaultProxy::add_direction_properties(const char* prefix, const char* what, Rates& r) {
  const std::string p = prefix, w = what;
  add_property(p + "drop_rate", r.drop, "fraction of " + w + " dropped").range(0.0, 1.0);
  add_property(p + "corrupt_rate", r.corrupt, "fraction of " + w + " corrupted (see corrupt_mode)").range(0.0, 1.0);
  add_property(p + "delay_rate", r.delay, "fraction of " + w + " delayed by delay_s (+ jitter)").range(0.0, 1.0);
  add_property(p + "reorder_rate", r.reorder,
               "fraction of " + w + " held until the next one of their direction has gone out")
      .range(0.0, 1.0);
  add_property(p + "duplicate_rate", r.duplicate, "fraction of " + w + " sent twice").range(0.0, 1.0);
}

UdpFaultProxy::UdpFaultProxy(const std::string& name) : Component(name) {
  add_property("link", link_kind_, std::string("how datagrams travel, on both sides (datagram_link.hpp): ") +
               net::kLinkPropertyHelp).validate(net::link_kind_problem);
  add_property("local_host", local_host_, "address both sockets bind (dotted IPv4)");
  add_property("krc_side_port", krc_side_port_,
               "UDP port the KRC sends its measurements to (its remote_port); 0 = ephemeral, see "
               "operation bound_port")
      .range(0, 65535);
  add_property("remote_host", remote_host_, "where measurements are forwarded: the remote's address");
  add_property("remote_port", remote_port_, "where measurements are forwarded: the remote's port (FRI.local_port)")
      .range(1, 65535);
  add_direction_properties("msr_", "measurements (KRC -> remote)", rates_[kToRemote]);
  add_direction_properties("cmd_", "commands (remote -> KRC)", rates_[kToKrc]);
  add_property("delay_s", delay_s_, "how long a delayed datagram is held (on the KRC's 1 ms cycle, "
               "an answer later than the next measurement is a miss)", "s")
      .range(0.0, 1.0);
  add_property("delay_jitter_s", delay_jitter_s_, "a delayed datagram is held delay_s plus uniform [0, this)", "s")
      .range(0.0, 1.0);
  add_property("max_hold_s", max_hold_s_, "a reordered datagram goes out after this if no other of its "
               "direction comes", "s")
      .range(1e-4, 1.0);
  add_property("corrupt_mode", corrupt_mode_, "'flip': flip_bytes random bytes changed anywhere; 'nan': a NaN "
               "over a random float of the robot data or command; 'mixed': either, evenly")
      .validate(mode_problem);
  add_property("flip_bytes", flip_bytes_, "bytes changed per datagram in the 'flip' mode").range(1, 64);
  add_property("faults_from_s", faults_from_s_, "faults apply from this time of the component's clock on "
               "(lockstep: simulated time since the deployment started)", "s")
      .range(0.0, 1e9);
  add_property("faults_until_s", faults_until_s_, "faults end at this time; 0 = never", "s").range(0.0, 1e9);
  add_property("seed", seed_, "seed of the fault decisions (std::mt19937_64, reseeded at configure)");

  add_port(stats_out_);

  add_operation("bound_port", &UdpFaultProxy::krc_side_port, this,
                "the krc_side_port actually bound (0 before configure): the KRC's remote_port");
  add_operation("stat_names", &UdpFaultProxy::stat_names, this, "the names of the stats port's counters, in order");
  add_operation("set_fault", &UdpFaultProxy::set_fault, this,
                "change a fault property while the proxy runs, e.g. set_fault('msr_drop_rate', 0.4)",
                {{"name", "a fault property"}, {"value", "its new value"}});
}

// Runs between two cycles (in the component's thread when it has one), so the cycle never sees a
// half-changed value.
Result UdpFaultProxy::set_fault(const std::string& name, const Value& value) {
  PropertyBase* p = property(name);
  if (!p || is_link_property(name))
    return Result::failure("'" + name + "' is not a fault property of " + this->name() +
                           " (a rate, delay_s, delay_jitter_s, max_hold_s, corrupt_mode, flip_bytes, "
                           "faults_from_s or faults_until_s)");
  if (Result r = p->set(value); !r) return Result::failure(name + ": " + r.message);
  mode_ = parse_mode(corrupt_mode_);
  return Result::success();
}

Result UdpFaultProxy::configureHook() {
  if (const Activity* a = activity()) {
    if (a->kind() != ActivityKind::EventDriven || a->spec().timeout_s <= 0.0)
      return Result::failure(
          "UdpFaultProxy needs an event-driven activity (FileDescriptorActivity) with a Timeout, "
          "the resolution of its delays; it has a " + std::string(to_string(a->kind())) +
          (a->kind() == ActivityKind::EventDriven ? " without a Timeout" : ""));
  }
  cleanupHook();
  krc_socket_ = net::make_datagram_link(net::parse_link_kind(link_kind_));
  remote_socket_ = net::make_datagram_link(net::parse_link_kind(link_kind_));
  try {
    remote_ = net::UdpAddress::resolve(remote_host_, remote_port_);
    krc_socket_->bind(local_host_, krc_side_port_);
    remote_socket_->bind(local_host_, 0);
  } catch (const std::exception& e) {
    krc_socket_.reset();
    remote_socket_.reset();
    return Result::failure(e.what());
  }
  for (net::DatagramLink* l : {krc_socket_.get(), remote_socket_.get()}) {
    if (l->wake_fd() >= 0) add_event_fd(l->wake_fd());
    else if (Activity* a = activity()) l->set_wake_trigger(&a->trigger());
  }
  mode_ = parse_mode(corrupt_mode_);
  rng_.seed(static_cast<std::uint64_t>(seed_));
  unit_.reset();
  stats_.setZero();
  return Result::success();
}

Result UdpFaultProxy::startHook() {
  // What queued while stopped belongs to a session that is over.
  krc_socket_->discard_waiting();
  remote_socket_->discard_waiting();
  for (Slot& s : slots_) s.use = Slot::Use::Free;
  krc_ = net::UdpAddress{};
  return Result::success();
}

void UdpFaultProxy::cleanupHook() {
  for (auto* l : {&krc_socket_, &remote_socket_}) {
    if (*l && (*l)->wake_fd() >= 0) remove_event_fd((*l)->wake_fd());
    l->reset();
  }
}

void UdpFaultProxy::updateHook(const Cycle& cycle) {
  const double now = cycle.time_s;
  const bool active = now + kTimeTolerance_s >= faults_from_s_ && (faults_until_s_ <= 0.0 || now < faults_until_s_);
  release_due(now);
  receive_all(kToRemote, now, active);
  receive_all(kToKrc, now, active);
  stats_out_.write(stats_);
}

void UdpFaultProxy::receive_all(Direction dir, double now, bool active) noexcept {
  net::DatagramLink& in = dir == kToRemote ? *krc_socket_ : *remote_socket_;
  for (int i = 0; i < kMaxDatagramsPerCycle; ++i) {
    const ssize_t n = in.receive(rx_, from_);
    if (n < 0) break;
    if (dir == kToRemote) {
      krc_ = from_;  // answers go where the measurements come from
    } else if (from_ != remote_) {
      ++shared(kForeign);
      continue;
    }
    ++stat(dir, kReceived);
    std::size_t size = static_cast<std::size_t>(n);
    if (size > kMaxDatagram) {
      ++shared(kOversize);
      size = kMaxDatagram;
    }
    if (active) decide(dir, size, now);
    else forward(dir, rx_.data(), size);
  }
}

void UdpFaultProxy::decide(Direction dir, std::size_t size, double now) noexcept {
  const Rates& r = rates_[dir];
  if (chance(r.drop)) {
    ++stat(dir, kDropped);
    return;
  }
  if (chance(r.corrupt)) {
    corrupt(dir, rx_.data(), size);
    ++stat(dir, kCorrupted);
  }
  const int copies = chance(r.duplicate) ? 2 : 1;
  if (copies == 2) ++stat(dir, kDuplicated);
  Slot::Use use = Slot::Use::Free;
  double due = now;
  if (chance(r.delay)) {
    use = Slot::Use::Delayed;
    due = now + delay_s_ + delay_jitter_s_ * unit_(rng_);
    ++stat(dir, kDelayed);
  } else if (chance(r.reorder)) {
    use = Slot::Use::Reordered;
    due = now + max_hold_s_;
    ++stat(dir, kReordered);
  }
  for (int c = 0; c < copies; ++c)
    if (use == Slot::Use::Free || !hold(dir, rx_.data(), size, use, due)) forward(dir, rx_.data(), size);
}

void UdpFaultProxy::corrupt(Direction dir, std::uint8_t* bytes, std::size_t size) noexcept {
  if (size == 0) return;
  const bool nan = mode_ == Mode::Nan || (mode_ == Mode::Mixed && unit_(rng_) < 0.5);
  if (nan) {
    std::size_t begin = kHeaderSize;  // an unknown layout: any word after the header
    if (dir == kToRemote && size == fri::kMeasurementSize) begin = kMeasurementRobotData;
    if (dir == kToKrc && size == fri::kCommandSize) begin = kCommandRobotCommand;
    if (size >= begin + 4) {
      const std::size_t words = (size - begin) / 4;
      const std::size_t at = begin + 4 * std::uniform_int_distribution<std::size_t>(0, words - 1)(rng_);
      for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<std::uint8_t>(kQuietNaN >> (8 * i));  // little endian
      return;
    }
  }
  for (int k = 0; k < flip_bytes_; ++k) {
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, size - 1)(rng_);
    bytes[at] ^= static_cast<std::uint8_t>(std::uniform_int_distribution<int>(1, 255)(rng_));
  }
}

UdpFaultProxy::Slot* UdpFaultProxy::hold(Direction dir, const std::uint8_t* bytes, std::size_t size, Slot::Use use,
                                         double due_s) noexcept {
  for (Slot& s : slots_) {
    if (s.use != Slot::Use::Free) continue;
    s.use = use;
    s.dir = dir;
    s.size = static_cast<std::uint16_t>(size);
    s.due_s = due_s;
    s.order = arrivals_++;
    std::copy(bytes, bytes + size, s.bytes.begin());
    return &s;
  }
  ++shared(kPoolFull);
  return nullptr;
}

void UdpFaultProxy::release_due(double now) noexcept {
  for (int n = 0; n < kSlots; ++n) {
    Slot* next = nullptr;
    for (Slot& s : slots_) {
      if (s.use == Slot::Use::Free || s.due_s > now + kTimeTolerance_s) continue;
      if (!next || s.due_s < next->due_s || (s.due_s == next->due_s && s.order < next->order)) next = &s;
    }
    if (!next) return;
    const Slot::Use use = next->use;
    next->use = Slot::Use::Free;  // its bytes stay intact until a later hold()
    if (use == Slot::Use::Delayed) forward(next->dir, next->bytes.data(), next->size);
    else send(next->dir, next->bytes.data(), next->size);  // a reordered one whose wait ran out
  }
}

void UdpFaultProxy::release_reordered(Direction dir) noexcept {
  for (int n = 0; n < kSlots; ++n) {
    Slot* first = nullptr;
    for (Slot& s : slots_)
      if (s.use == Slot::Use::Reordered && s.dir == dir && (!first || s.order < first->order)) first = &s;
    if (!first) return;
    first->use = Slot::Use::Free;
    send(dir, first->bytes.data(), first->size);
  }
}

void UdpFaultProxy::forward(Direction dir, const std::uint8_t* bytes, std::size_t size) noexcept {
  send(dir, bytes, size);
  release_reordered(dir);
}

void UdpFaultProxy::send(Direction dir, const std::uint8_t* bytes, std::size_t size) noexcept {
  bool ok;
  if (dir == kToRemote) {
    ok = remote_socket_->send_to(remote_, bytes, size);
  } else {
    if (!krc_.valid()) {  // an answer before any measurement: nowhere to send it
      ++shared(kUnroutable);
      return;
    }
    ok = krc_socket_->send_to(krc_, bytes, size);
  }
  ++stat(dir, ok ? kForwarded : kSendFailures);
}

bool UdpFaultProxy::chance(double rate) noexcept {
  if (rate <= 0.0) return false;
  if (rate >= 1.0) return true;
  return unit_(rng_) < rate;
}

void register_components() {
  ComponentFactory::instance().add<UdpFaultProxy>(
      "UdpFaultProxy", "a bad network between KRC and remote: drops, delays, duplicates, reorders and "
                       "corrupts FRI datagrams at given rates (fault-injection runs; components/fault_proxy)");
}

}  // namespace safedoor::faults
