// FRI 1.0 data as the rest of the project sees it (docs/fri-1.0-wire.md).
//
// Conventions, converted from the wire by fri_codec.cpp and nowhere else:
// - SI units, double precision (the wire carries IEEE-754 single floats).
// - Wrenches, twists, Cartesian stiffness and damping, and jacobian rows are ordered
//   x, y, z, ax, ay, az (the wire orders the rotational part z, y, x).
// - A frame is a Frame (3x4: rotation | translation in metres), element (r, c) being the wire's
//   row-major float r*4+c. A plain matrix rather than Isometry3d: it carries what the KRC sent,
//   even when that is not a proper rotation (a zero frame, for instance).
// - Exception: KRL values (realData, intData, boolData) keep their wire types, because they are
//   KRL variables ($FRI_TO_REA etc.) passed through untouched, not physical quantities.
// Every struct is fixed-size and value-initialises to zeros, so a default-constructed one
// encodes to a datagram of zeros apart from packetSize and datagramId.
#pragma once

#include <Eigen/Core>
#include "fri/link_stats.hpp"
#include "types.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>

namespace safedoor::fri {

inline constexpr std::size_t kMeasurementSize = 916;
inline constexpr std::size_t kCommandSize = 376;
inline constexpr std::uint16_t kMeasurementDatagramId = 0x2006;
inline constexpr std::uint16_t kCommandDatagramId = 0x1005;
inline constexpr std::uint16_t kDefaultPort = 49938;  // remote side; a second arm 49948 or 49939
inline constexpr int kNumJoints = 7;
inline constexpr int kNumKrlValues = 16;
// The FRI cycle a KRC runs by default (its desiredMsrSampleTime): the controller's sample time T.
inline constexpr double kSampleTimeS = 0.001;

// cmdFlags bits: which fields of a FriCommand the KRC is to use. Change them in monitor mode only.
inline constexpr std::uint32_t kFlagJntPos = 0x0001;
inline constexpr std::uint32_t kFlagJntVel = 0x0002;  // defined by FRI, not supported by the KRC
inline constexpr std::uint32_t kFlagJntTrq = 0x0004;
inline constexpr std::uint32_t kFlagJntStiff = 0x0010;
inline constexpr std::uint32_t kFlagJntDamp = 0x0020;
inline constexpr std::uint32_t kFlagCartPos = 0x0100;
inline constexpr std::uint32_t kFlagCartVel = 0x0200;  // defined by FRI, not supported by the KRC
inline constexpr std::uint32_t kFlagTcpFT = 0x0400;
inline constexpr std::uint32_t kFlagCartStiff = 0x1000;
inline constexpr std::uint32_t kFlagCartDamp = 0x2000;

// The decoder maps a value outside these enumerators (the wire's "-1 invalid", i.e. 0xFFFF) to
// the first, fail-safe one: an invalid quality must never read as permission to command.
enum class FriState : std::uint16_t { Off = 0, Monitor = 1, Command = 2 };
enum class FriQuality : std::uint16_t { Unacceptable = 0, Bad = 1, Ok = 2, Perfect = 3 };
enum class ControlScheme : std::uint16_t { Other = 0, Position = 1, CartImp = 2, JntImp = 3 };
// Their names, value 0 first: the one list the logs, the diagnostics and Python (EnumLabels) use.
inline constexpr const char* kFriStateNames[] = {"OFF", "MONITOR", "COMMAND"};
inline constexpr const char* kFriQualityNames[] = {"UNACCEPTABLE", "BAD", "OK", "PERFECT"};
inline constexpr const char* kControlSchemeNames[] = {"OTHER", "POSITION", "CART_IMP", "JNT_IMP"};
inline const char* to_string(FriQuality q) noexcept {
  const auto i = static_cast<std::size_t>(q);
  return i < std::size(kFriQualityNames) ? kFriQualityNames[i] : "?";
}

// KRL user variables, exchanged both ways in the same 132-byte block.
struct KrlData {
  std::array<float, kNumKrlValues> real_data{};
  std::array<std::int32_t, kNumKrlValues> int_data{};
  std::uint16_t bool_data = 0;  // 16 flags, bit i = KRL bool i+1
};

// What the KRC computes about the link: its state, quality and statistics (a LinkStats, whose fields
// answer_rate, latency, jitter, miss_rate and miss_counter are the interface state's own).
struct InterfaceState : LinkStats {
  double timestamp = 0.0;  // s
  FriState state = FriState::Off;
  FriQuality quality = FriQuality::Unacceptable;
  double desired_msr_sample_time = 0.0;  // s
  double desired_cmd_sample_time = 0.0;  // s
  double safety_limits = 0.0;

  LinkStats& link() noexcept { return *this; }
  const LinkStats& link() const noexcept { return *this; }
};

struct RobotState {
  std::uint16_t power = 0;  // bit i set: drive of joint i+1 powered
  ControlScheme control = ControlScheme::Other;
  std::uint16_t error = 0;
  std::uint16_t warning = 0;
  JointVector temperature = JointVector::Zero();  // per drive, as the KRC reports it (not converted)
};

// The 916-byte measurement datagram, KRC -> remote. packetSize and datagramId are not stored:
// the decoder checks them and the encoder writes them.
struct FriMeasurement {
  std::uint16_t send_seq_count = 0;
  std::uint16_t refl_seq_count = 0;
  KrlData krl;
  InterfaceState intf;
  RobotState robot;
  JointVector msr_jnt_pos = JointVector::Zero();             // rad
  Frame msr_cart_pos = Frame::Zero();
  JointVector cmd_jnt_pos = JointVector::Zero();             // rad, before FRI
  JointVector cmd_jnt_pos_fri_offset = JointVector::Zero();  // rad, due to FRI
  Frame cmd_cart_pos = Frame::Zero();                        // before FRI
  Frame cmd_cart_pos_fri_offset = Frame::Zero();             // due to FRI
  JointVector msr_jnt_trq = JointVector::Zero();             // Nm
  JointVector est_ext_jnt_trq = JointVector::Zero();         // Nm
  Vector6 est_ext_tcp_ft = Vector6::Zero();   // N, Nm; external wrench in the task frame
  Jacobian jacobian = Jacobian::Zero();       // geometric, in the task frame
  MassMatrix mass_matrix = MassMatrix::Zero();
  JointVector gravity = JointVector::Zero();  // Nm (the KUKA header's "m/s^2" is wrong in practice)
};

// The 376-byte command datagram, remote -> KRC.
struct FriCommand {
  std::uint16_t send_seq_count = 0;
  std::uint16_t refl_seq_count = 0;  // the answered measurement's send_seq_count
  KrlData krl;
  std::uint32_t cmd_flags = 0;                        // kFlag* bits
  JointVector jnt_pos = JointVector::Zero();          // rad
  Frame cart_pos = Frame::Zero();
  JointVector add_jnt_trq = JointVector::Zero();      // Nm
  Vector6 add_tcp_ft = Vector6::Zero();               // N, Nm
  JointVector jnt_stiffness = JointVector::Zero();    // Nm/rad
  JointVector jnt_damping = JointVector::Zero();      // normalized, 0.7 ~ critical
  Vector6 cart_stiffness = Vector6::Zero();           // N/m, Nm/rad
  Vector6 cart_damping = Vector6::Zero();             // normalized
};

}  // namespace safedoor::fri
