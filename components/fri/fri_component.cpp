#include "fri/fri_component.hpp"
#include "fri/register.hpp"

#include "runtime/activity.hpp"
#include "runtime/factory.hpp"

#include <cstdio>
#include <exception>

namespace safedoor::fri {
namespace {

// Simulated times are whole nanoseconds turned into seconds; do not let rounding decide whether
// a silence of exactly timeout_s is a timeout.
constexpr double kTimeTolerance_s = 1e-6;

// No LWR4+ joint turns beyond +-170 degrees (A1, A3, A5, A7; +-120 the others): a measured or
// commanded angle beyond +-pi is a corrupt datagram, not a pose, and must not reach the controllers.
constexpr double kMaxPlausibleJoint_rad = 3.14159265358979323846;

bool plausible_joints(const FriMeasurement& m) noexcept {
  return m.msr_jnt_pos.cwiseAbs().maxCoeff() <= kMaxPlausibleJoint_rad &&
         (m.cmd_jnt_pos + m.cmd_jnt_pos_fri_offset).cwiseAbs().maxCoeff() <= kMaxPlausibleJoint_rad;
}

// FRI 1.0 has no checksum: a flipped bit that leaves a joint angle finite and in range may still move it
// further in one cycle than any arm moves, and such a measurement is refused rather than turned into a
// spring force. The bound is generous (0.05 rad per cycle is 50 rad/s, over ten times the LWR4+'s
// fastest joint), so that a fast but real motion, or the emulator's stiff position steps, always pass.
constexpr double kMaxJointStepPerCycle_rad = 0.05;

bool reachable(const JointVector& from, const FriMeasurement& m, int steps) noexcept {
  return (m.msr_jnt_pos - from).cwiseAbs().maxCoeff() <= kMaxJointStepPerCycle_rad * steps;
}

const char* outcome_text(RemoteModeRequester::Outcome o) {
  switch (o) {
    case RemoteModeRequester::Outcome::None: return "none";
    case RemoteModeRequester::Outcome::Pending: return "pending";
    case RemoteModeRequester::Outcome::Accepted: return "accepted";
    case RemoteModeRequester::Outcome::Refused: return "refused";
  }
  return "none";
}

}  // namespace

FRIComponent::FRIComponent(const std::string& name) : Component(name) {
  add_property("local_port", local_port_,
               "UDP port the remote binds (FRI default 49938; a second arm 49948 or 49939; "
               "0 = ephemeral, see operation bound_port)")
      .range(0, 65535);
  add_property("local_host", local_host_,
               "address the remote binds: 127.0.0.1 for the emulator, 0.0.0.0 for a real KRC");
  add_property("krc_host", krc_host_,
               "the KRC's address (dotted IPv4): datagrams from any other host are ignored and counted "
               "(friStatus.foreign); empty: the first valid sender of the session locks the link");
  add_property("krc_port", krc_port_,
               "the KRC's source port: datagrams from any other port are ignored and counted; 0 = any "
               "(the first valid sender's port then locks the link)")
      .range(0, 65535);
  add_property("timeout_s", timeout_s_,
               "no valid measurement for this long -> RunTimeError; the activity's Timeout "
               "must not be longer", "s")
      .range(1e-3, 60.0);
  add_property("velocity_filter", velocity_filter_,
               "weight of the previous estimate in the first-order low-pass on msrJntVel: "
               "v = a v_prev + (1 - a) dq/dt; 0 = raw differences (default: the lag of a filter "
               "inside the impedance loop costs more damping than float32 noise does), "
               "1 would freeze the estimate")
      .range(0.0, 1.0)
      .validate([](const double& a) {
        return a < 1.0 ? Result::success() : Result::failure("1 would freeze the velocity estimate");
      });
  add_property("link", link_kind_, std::string("how datagrams travel (datagram_link.hpp): ") + net::kLinkPropertyHelp)
      .validate(net::link_kind_problem);

  add_port(msr_jnt_pos_);
  add_port(msr_jnt_vel_);
  add_port(msr_cart_pos_);
  add_port(jacobian_);
  add_port(mass_matrix_);
  add_port(gravity_);
  add_port(msr_jnt_trq_);
  add_port(est_ext_jnt_trq_);
  add_port(est_ext_tcp_ft_);
  add_port(fri_status_);
  add_port(cmd_jnt_pos_);
  add_port(cmd_jnt_trq_);
  add_port(cmd_jnt_stiff_);
  add_port(cmd_jnt_damp_);

  add_operation("request_command_mode", &RemoteModeRequester::request_command_mode, &requester_,
                "start the KRL handshake for FRISTART (intData[0] = 1, boolData bit 0); "
                "false if a handshake is in progress");
  add_operation("request_monitor_mode", &RemoteModeRequester::request_monitor_mode, &requester_,
                "start the KRL handshake for FRISTOP (intData[0] = 2, boolData bit 0); "
                "false if a handshake is in progress");
  add_operation("handshake_outcome", &FRIComponent::handshake_outcome, this,
                "outcome of the last handshake: none, pending, accepted or refused");
  add_operation("bound_port", &FRIComponent::bound_port, this, "the port actually bound (0 before configure)");
}

std::string FRIComponent::handshake_outcome() const { return outcome_text(requester_.outcome()); }

Result FRIComponent::configureHook() {
  cleanupHook();
  try {
    krc_allowed_ = net::UdpAddress::resolve(krc_host_.empty() ? "0.0.0.0" : krc_host_, krc_port_);
  } catch (const std::exception& e) {
    return Result::failure(std::string("krc_host/krc_port: ") + e.what());
  }
  link_ = net::make_datagram_link(net::parse_link_kind(link_kind_));
  try {
    link_->bind(local_host_, local_port_);
  } catch (const std::exception& e) {
    link_.reset();
    return Result::failure(e.what());
  }
  std::snprintf(endpoint_, sizeof endpoint_, "%s:%u", local_host_.c_str(),
                static_cast<unsigned>(link_->local_port()));
  if (link_->wake_fd() >= 0) add_event_fd(link_->wake_fd());
  else if (Activity* a = activity()) link_->set_wake_trigger(&a->trigger());

  status_ = FriStatus{};
  seq_.reset();
  requester_ = RemoteModeRequester{};
  krl_out_ = KrlData{};
  send_seq_ = 0;
  return Result::success();
}

Result FRIComponent::startHook() {
  // Whatever queued while stopped is old; worse, a full socket buffer keeps the oldest datagrams
  // and drops the new ones. Answer only what arrives from now on.
  link_->discard_waiting();
  seq_.reset();  // the KRC's counter ran on meanwhile, maybe past half its range
  peer_.reset(krc_allowed_);  // a new session: its first valid sender locks the link
  has_reference_ = false;
  has_previous_ = false;
  has_accepted_ = false;
  velocity_.setZero();
  return Result::success();
}

void FRIComponent::cleanupHook() {
  if (!link_) return;
  if (link_->wake_fd() >= 0) remove_event_fd(link_->wake_fd());
  link_.reset();
}

void FRIComponent::updateHook(const Cycle& cycle) {
  if (drain()) {
    has_reference_ = true;
    last_valid_s_ = cycle.time_s;
    publish();
    run_slaves({cycle.time_s, krc_period_s_, cycle.timed_out});
    answer(true);
  } else {
    skip_slaves();  // nothing new: the controllers must not integrate or command on a refused datagram
    check_timeout(cycle);
  }
  status_.handshake = static_cast<std::uint8_t>(requester_.outcome());
  fri_status_.write(status_);
}

void FRIComponent::errorHook(const Cycle& cycle) {
  if (drain()) {
    last_valid_s_ = cycle.time_s;
    publish();
    run_slaves({cycle.time_s, krc_period_s_, cycle.timed_out});
    answer(false);
  } else {
    skip_slaves();
  }
  status_.handshake = static_cast<std::uint8_t>(requester_.outcome());
  fri_status_.write(status_);
}

bool FRIComponent::drain() noexcept {
  bool got = false;
  const std::uint64_t resyncs_before = seq_.resyncs();
  for (int i = 0; i < kMaxDatagramsPerCycle; ++i) {
    const ssize_t n = link_->receive(rx_bytes_, rx_from_);
    if (n < 0) break;
    ++status_.received;
    // n may exceed the buffer (MSG_TRUNC); the decoder refuses it on size before reading.
    const DecodeStatus d = decode_measurement(rx_bytes_.data(), static_cast<std::size_t>(n), rx_);
    const bool absurd = d == DecodeStatus::Ok && !plausible_joints(rx_);
    if (d != DecodeStatus::Ok || absurd) {
      ++status_.rejected;
      if (d == DecodeStatus::WrongDatagramId) ++status_.rejected_id;
      else if (d == DecodeStatus::NonFiniteValue || absurd) ++status_.rejected_nonfinite;  // values no arm has
      else ++status_.rejected_size;
      continue;
    }
    // A malformed datagram is refused as such whatever its source; a valid one from another
    // source than the KRC the link is locked to never reaches the sequence tracker or a port.
    if (!peer_.admits(rx_from_)) {
      refuse_foreign();
      continue;
    }
    const SeqResult r = seq_.on_received(rx_.send_seq_count);
    if (r.kind == SeqClass::Stale) {
      ++status_.stale;
      continue;
    }
    if (r.kind == SeqClass::Duplicate) {
      ++status_.duplicate;
      continue;
    }
    if (has_accepted_ && !reachable(accepted_pos_, rx_, r.kind == SeqClass::Gap ? r.missed + 1 : 1)) {
      ++status_.rejected;
      ++status_.rejected_nonfinite;  // values no arm has: a joint jumped further than it can move
      continue;
    }
    peer_.lock(rx_from_);
    accepted_pos_ = rx_.msr_jnt_pos;
    has_accepted_ = true;
    status_.missed += r.missed;
    if (got) ++status_.superseded;
    msr_ = rx_;
    krc_ = rx_from_;
    got = true;
  }
  if (seq_.resyncs() != resyncs_before) {
    status_.resyncs += seq_.resyncs() - resyncs_before;
    has_previous_ = false;  // the counter restarted: sequence steps say nothing about time
    has_accepted_ = false;
  }
  return got;
}

void FRIComponent::refuse_foreign() noexcept {
  ++status_.foreign;
  status_.foreign_host = address_number(rx_from_);
  status_.foreign_port = rx_from_.port();
  peer_.refuse(rx_from_, name().c_str());
}

void FRIComponent::update_velocity() noexcept {
  const double sample_time = msr_.intf.desired_msr_sample_time;
  if (has_previous_) {
    // The KRC's float32 timestamp loses milliseconds after a few hours of uptime, so the time
    // between samples is the sample time times the sequence steps; the timestamp only when the
    // KRC does not state a sample time.
    const auto steps = static_cast<std::uint16_t>(msr_.send_seq_count - previous_seq_);
    const double dt = sample_time > 0.0 ? steps * sample_time : msr_.intf.timestamp - previous_timestamp_;
    krc_period_s_ = dt > 0.0 ? dt : 0.0;
    if (dt > 0.0) {
      const double a = velocity_filter_;
      velocity_ = a * velocity_ + (1.0 - a) * (msr_.msr_jnt_pos - previous_pos_) / dt;
    }
  } else {
    velocity_.setZero();
    krc_period_s_ = sample_time > 0.0 ? sample_time : 0.0;  // the first measurement: one KRC cycle
  }
  has_previous_ = true;
  previous_seq_ = msr_.send_seq_count;
  previous_timestamp_ = msr_.intf.timestamp;
  previous_pos_ = msr_.msr_jnt_pos;
}

void FRIComponent::publish() noexcept {
  update_velocity();
  msr_jnt_pos_.write(msr_.msr_jnt_pos);
  msr_jnt_vel_.write(velocity_);
  // Copied as sent (float32, so orthonormal to ~1e-7), not re-orthonormalised.
  cart_pos_.linear() = msr_.msr_cart_pos.leftCols<3>();
  cart_pos_.translation() = msr_.msr_cart_pos.col(3);
  msr_cart_pos_.write(cart_pos_);
  jacobian_.write(msr_.jacobian);
  mass_matrix_.write(msr_.mass_matrix);
  gravity_.write(msr_.gravity);
  msr_jnt_trq_.write(msr_.msr_jnt_trq);
  est_ext_jnt_trq_.write(msr_.est_ext_jnt_trq);
  est_ext_tcp_ft_.write(msr_.est_ext_tcp_ft);  // already x y z ax ay az (fri_codec)

  const InterfaceState& s = msr_.intf;
  status_.timestamp_s = s.timestamp;
  status_.state = s.state;
  status_.quality = s.quality;
  status_.control = msr_.robot.control;
  status_.power = msr_.robot.power;
  status_.robot_error = msr_.robot.error;
  status_.robot_warning = msr_.robot.warning;
  status_.link = s.link();
}

bool FRIComponent::fill_from_inputs(const FriCommand& mirror) noexcept {
  const PortBase* bad = nullptr;
  auto take = [&](InputPort<JointVector>& port, JointVector& field) {
    if (port.read(in_value_) == FlowStatus::NoData) return;  // the mirror's value stays
    if (in_value_.allFinite()) field = in_value_;
    else if (!bad) bad = &port;
  };
  take(cmd_jnt_pos_, cmd_.jnt_pos);
  if (msr_.robot.control == ControlScheme::JntImp) {
    take(cmd_jnt_trq_, cmd_.add_jnt_trq);
    take(cmd_jnt_stiff_, cmd_.jnt_stiffness);
    take(cmd_jnt_damp_, cmd_.jnt_damping);
  }
  if (!bad) return true;
  cmd_ = mirror;
  ++status_.nonfinite_inputs;
  char why[160];
  std::snprintf(why, sizeof why, "non-finite value on input port %s; answered with the monitor "
                "mirror", bad->name().c_str());
  error(why);
  return false;
}

void FRIComponent::answer(bool allow_command) noexcept {
  requester_.observe(msr_);
  const FriCommand mirror = monitor_mode_mirror(msr_);
  cmd_ = mirror;
  // Drives off: the KRC expects the mirror even in command mode (KUKA's friRemote: power != 0).
  // Flags never change here: the port values go out under the scheme's own mirror flags.
  const ControlScheme scheme = msr_.robot.control;
  bool commanding = allow_command && msr_.intf.state == FriState::Command &&
                    msr_.robot.power != 0 &&
                    (scheme == ControlScheme::JntImp || scheme == ControlScheme::Position);
  if (commanding) commanding = fill_from_inputs(mirror);

  requester_.fill(krl_out_);
  cmd_.krl = krl_out_;
  cmd_.send_seq_count = ++send_seq_;  // incremented before every send (wire header)
  cmd_.refl_seq_count = msr_.send_seq_count;
  encode_command(cmd_, tx_bytes_);
  if (link_->send_to(krc_, tx_bytes_)) ++status_.answered;
  else ++status_.send_failures;
  status_.commanding = commanding;
}

bool FRIComponent::check_timeout(const Cycle& cycle) noexcept {
  const double now = cycle.time_s;
  if (!has_reference_) {
    // First wake-up since start: if it is the activity's timeout, it has been waiting that long.
    const Activity* a = activity();
    has_reference_ = true;
    last_valid_s_ = now - (a && cycle.timed_out ? a->spec().timeout_s : 0.0);
  }
  const double silent = now - last_valid_s_;
  if (silent + kTimeTolerance_s < timeout_s_) return false;
  ++status_.timeouts;
  char why[160];
  std::snprintf(why, sizeof why, "no FRI measurement for %.3f s on %s", silent, endpoint_);
  error(why);
  return true;
}

void register_components() {
  ComponentFactory::instance().add<FRIComponent>(
      "FRIComponent", "remote side of the KUKA FRI 1.0 link over UDP (components/fri)");
}

}  // namespace safedoor::fri
