#include "fri/fri_codec.hpp"

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

namespace safedoor::fri {
namespace {

// Byte offsets, straight from the tables of docs/fri-1.0-wire.md.
namespace off {
constexpr std::size_t kSendSeq = 0, kReflSeq = 2, kPacketSize = 4, kDatagramId = 6;
constexpr std::size_t kKrl = 8;  // realData +0, intData +64, boolData +128, fill +130
constexpr std::size_t kKrlReal = kKrl, kKrlInt = kKrl + 64, kKrlBool = kKrl + 128,
                      kKrlFill = kKrl + 130;
// Measurement: interface state, robot state, robot data.
constexpr std::size_t kTimestamp = 140, kState = 144, kQuality = 146, kMsrSampleTime = 148,
                      kCmdSampleTime = 152, kSafetyLimits = 156, kAnswerRate = 160,
                      kLatency = 164, kJitter = 168, kMissRate = 172, kMissCounter = 176;
constexpr std::size_t kPower = 180, kControl = 182, kError = 184, kWarning = 186,
                      kTemperature = 188;
constexpr std::size_t kMsrJntPos = 216, kMsrCartPos = 244, kCmdJntPos = 292,
                      kCmdJntPosFriOffset = 320, kCmdCartPos = 348, kCmdCartPosFriOffset = 396,
                      kMsrJntTrq = 444, kEstExtJntTrq = 472, kEstExtTcpFT = 500,
                      kJacobian = 524, kMassMatrix = 692, kGravity = 888;
// Command: robot command.
constexpr std::size_t kCmdFlags = 140, kJntPos = 144, kCartPos = 172, kAddJntTrq = 220,
                      kAddTcpFT = 248, kJntStiffness = 272, kJntDamping = 300,
                      kCartStiffness = 328, kCartDamping = 352;
}  // namespace off

static_assert(off::kKrl + 132 == off::kTimestamp, "KRL block is 132 bytes");
static_assert(off::kTemperature + 7 * 4 == off::kMsrJntPos, "robot state is 36 bytes");
static_assert(off::kGravity + 7 * 4 == kMeasurementSize, "measurement is 916 bytes");
static_assert(off::kCartDamping + 6 * 4 == kCommandSize, "command is 376 bytes");

// The wire orders a 6-vector's rotational part z, y, x (A, B, C); the project x, y, z.
// Entry i is the wire index of project index i; the map is its own inverse.
constexpr int kWireIndex6[6] = {0, 1, 2, 5, 4, 3};

// Float ranges of each datagram, [begin, end), for the finiteness check.
struct Range {
  std::size_t begin, end;
};
constexpr Range kMeasurementFloats[] = {
    {off::kKrlReal, off::kKrlInt},
    {off::kTimestamp, off::kState},
    {off::kMsrSampleTime, off::kMissCounter},
    {off::kTemperature, kMeasurementSize},
};
constexpr Range kCommandFloats[] = {
    {off::kKrlReal, off::kKrlInt},
    {off::kJntPos, kCommandSize},
};

// --- little-endian primitives -------------------------------------------------------------
// One load or store each on a little-endian host (the byte order of the wire), a byte swap on a big-endian one.

constexpr bool kHostIsBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  if (kHostIsBigEndian) v = __builtin_bswap16(v);
  std::memcpy(p, &v, sizeof v);
}

void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  if (kHostIsBigEndian) v = __builtin_bswap32(v);
  std::memcpy(p, &v, sizeof v);
}

std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  std::uint16_t v;
  std::memcpy(&v, p, sizeof v);
  return kHostIsBigEndian ? __builtin_bswap16(v) : v;
}

std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return kHostIsBigEndian ? __builtin_bswap32(v) : v;
}

// Converting an out-of-range double to float is undefined behaviour in C++; make it +-Inf.
float to_wire_float(double v) noexcept {
  if (std::isnan(v)) return std::numeric_limits<float>::quiet_NaN();
  if (v > FLT_MAX) return std::numeric_limits<float>::infinity();
  if (v < -FLT_MAX) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);
}

void put_f32(std::uint8_t* p, float f) noexcept {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  put_u32(p, bits);
}

float get_f32(const std::uint8_t* p) noexcept {
  const std::uint32_t bits = get_u32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

// SI doubles travel as float32: rounded (and saturated to +-inf) on the way out, widened on the way in.
void put_double_as_f32(std::uint8_t* p, double v) noexcept { put_f32(p, to_wire_float(v)); }
double get_f32_as_double(const std::uint8_t* p) noexcept { return static_cast<double>(get_f32(p)); }

// --- composite fields ---------------------------------------------------------------------

// Any fixed-size Eigen matrix, row-major on the wire (J[i][j] at i*cols+j).
template <typename M>
void put_matrix(std::uint8_t* p, const M& m) noexcept {
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) put_double_as_f32(p + 4 * (r * m.cols() + c), m(r, c));
}

template <typename M>
void get_matrix(const std::uint8_t* p, M& m) noexcept {
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) m(r, c) = get_f32_as_double(p + 4 * (r * m.cols() + c));
}

void put_vector6(std::uint8_t* p, const Vector6& v) noexcept {
  for (int i = 0; i < 6; ++i) put_double_as_f32(p + 4 * kWireIndex6[i], v(i));
}

void get_vector6(const std::uint8_t* p, Vector6& v) noexcept {
  for (int i = 0; i < 6; ++i) v(i) = get_f32_as_double(p + 4 * kWireIndex6[i]);
}

void put_jacobian(std::uint8_t* p, const Jacobian& j) noexcept {
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 7; ++c) put_double_as_f32(p + 4 * (kWireIndex6[r] * 7 + c), j(r, c));
}

void get_jacobian(const std::uint8_t* p, Jacobian& j) noexcept {
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 7; ++c) j(r, c) = get_f32_as_double(p + 4 * (kWireIndex6[r] * 7 + c));
}

void put_header(std::uint8_t* p, std::uint16_t send, std::uint16_t refl, std::size_t size,
                std::uint16_t id) noexcept {
  put_u16(p + off::kSendSeq, send);
  put_u16(p + off::kReflSeq, refl);
  put_u16(p + off::kPacketSize, static_cast<std::uint16_t>(size));
  put_u16(p + off::kDatagramId, id);
}

void put_krl(std::uint8_t* p, const KrlData& k) noexcept {
  for (int i = 0; i < kNumKrlValues; ++i) {
    put_f32(p + off::kKrlReal + 4 * i, k.real_data[i]);
    put_u32(p + off::kKrlInt + 4 * i, static_cast<std::uint32_t>(k.int_data[i]));
  }
  put_u16(p + off::kKrlBool, k.bool_data);
  put_u16(p + off::kKrlFill, 0);
}

void get_krl(const std::uint8_t* p, KrlData& k) noexcept {
  for (int i = 0; i < kNumKrlValues; ++i) {
    k.real_data[i] = get_f32(p + off::kKrlReal + 4 * i);
    k.int_data[i] = static_cast<std::int32_t>(get_u32(p + off::kKrlInt + 4 * i));
  }
  k.bool_data = get_u16(p + off::kKrlBool);
}

template <std::size_t N>
bool all_finite(const std::uint8_t* p, const Range (&ranges)[N]) noexcept {
  constexpr std::uint32_t kExponent = 0x7f800000u;  // all ones: Inf or NaN
  for (const Range& r : ranges)
    for (std::size_t o = r.begin; o < r.end; o += 4)
      if ((get_u32(p + o) & kExponent) == kExponent) return false;
  return true;
}

DecodeStatus check_frame(const std::uint8_t* p, std::size_t size, std::size_t expected,
                         std::uint16_t id) noexcept {
  if (p == nullptr || size != expected) return DecodeStatus::WrongSize;
  if (get_u16(p + off::kPacketSize) != expected) return DecodeStatus::WrongPacketSize;
  if (get_u16(p + off::kDatagramId) != id) return DecodeStatus::WrongDatagramId;
  return DecodeStatus::Ok;
}

template <typename E>
E enum_or(std::uint16_t raw, E highest, E fallback) noexcept {
  return raw <= static_cast<std::uint16_t>(highest) ? static_cast<E>(raw) : fallback;
}

}  // namespace

const char* to_string(DecodeStatus status) noexcept {
  switch (status) {
#define SAFEDOOR_CASE(name, text) \
  case DecodeStatus::name: return text;
    SAFEDOOR_DECODE_STATUSES(SAFEDOOR_CASE)
#undef SAFEDOOR_CASE
  }
  return "unknown decode status";
}

void encode_measurement(const FriMeasurement& m, MeasurementBytes& out) noexcept {
  std::uint8_t* p = out.data();
  put_header(p, m.send_seq_count, m.refl_seq_count, kMeasurementSize, kMeasurementDatagramId);
  put_krl(p, m.krl);

  const InterfaceState& s = m.intf;
  put_double_as_f32(p + off::kTimestamp, s.timestamp);
  put_u16(p + off::kState, static_cast<std::uint16_t>(s.state));
  put_u16(p + off::kQuality, static_cast<std::uint16_t>(s.quality));
  put_double_as_f32(p + off::kMsrSampleTime, s.desired_msr_sample_time);
  put_double_as_f32(p + off::kCmdSampleTime, s.desired_cmd_sample_time);
  put_double_as_f32(p + off::kSafetyLimits, s.safety_limits);
  put_double_as_f32(p + off::kAnswerRate, s.answer_rate);
  put_double_as_f32(p + off::kLatency, s.latency);
  put_double_as_f32(p + off::kJitter, s.jitter);
  put_double_as_f32(p + off::kMissRate, s.miss_rate);
  put_u32(p + off::kMissCounter, s.miss_counter);

  const RobotState& r = m.robot;
  put_u16(p + off::kPower, r.power);
  put_u16(p + off::kControl, static_cast<std::uint16_t>(r.control));
  put_u16(p + off::kError, r.error);
  put_u16(p + off::kWarning, r.warning);
  put_matrix(p + off::kTemperature, r.temperature);

  put_matrix(p + off::kMsrJntPos, m.msr_jnt_pos);
  put_matrix(p + off::kMsrCartPos, m.msr_cart_pos);
  put_matrix(p + off::kCmdJntPos, m.cmd_jnt_pos);
  put_matrix(p + off::kCmdJntPosFriOffset, m.cmd_jnt_pos_fri_offset);
  put_matrix(p + off::kCmdCartPos, m.cmd_cart_pos);
  put_matrix(p + off::kCmdCartPosFriOffset, m.cmd_cart_pos_fri_offset);
  put_matrix(p + off::kMsrJntTrq, m.msr_jnt_trq);
  put_matrix(p + off::kEstExtJntTrq, m.est_ext_jnt_trq);
  put_vector6(p + off::kEstExtTcpFT, m.est_ext_tcp_ft);
  put_jacobian(p + off::kJacobian, m.jacobian);
  put_matrix(p + off::kMassMatrix, m.mass_matrix);
  put_matrix(p + off::kGravity, m.gravity);
}

DecodeStatus decode_measurement(const std::uint8_t* p, std::size_t size,
                                FriMeasurement& m) noexcept {
  const DecodeStatus framing = check_frame(p, size, kMeasurementSize, kMeasurementDatagramId);
  if (framing != DecodeStatus::Ok) return framing;
  if (!all_finite(p, kMeasurementFloats)) return DecodeStatus::NonFiniteValue;

  m.send_seq_count = get_u16(p + off::kSendSeq);
  m.refl_seq_count = get_u16(p + off::kReflSeq);
  get_krl(p, m.krl);

  InterfaceState& s = m.intf;
  s.timestamp = get_f32_as_double(p + off::kTimestamp);
  s.state = enum_or(get_u16(p + off::kState), FriState::Command, FriState::Off);
  s.quality =
      enum_or(get_u16(p + off::kQuality), FriQuality::Perfect, FriQuality::Unacceptable);
  s.desired_msr_sample_time = get_f32_as_double(p + off::kMsrSampleTime);
  s.desired_cmd_sample_time = get_f32_as_double(p + off::kCmdSampleTime);
  s.safety_limits = get_f32_as_double(p + off::kSafetyLimits);
  s.answer_rate = get_f32_as_double(p + off::kAnswerRate);
  s.latency = get_f32_as_double(p + off::kLatency);
  s.jitter = get_f32_as_double(p + off::kJitter);
  s.miss_rate = get_f32_as_double(p + off::kMissRate);
  s.miss_counter = get_u32(p + off::kMissCounter);

  RobotState& r = m.robot;
  r.power = get_u16(p + off::kPower);
  r.control = enum_or(get_u16(p + off::kControl), ControlScheme::JntImp, ControlScheme::Other);
  r.error = get_u16(p + off::kError);
  r.warning = get_u16(p + off::kWarning);
  get_matrix(p + off::kTemperature, r.temperature);

  get_matrix(p + off::kMsrJntPos, m.msr_jnt_pos);
  get_matrix(p + off::kMsrCartPos, m.msr_cart_pos);
  get_matrix(p + off::kCmdJntPos, m.cmd_jnt_pos);
  get_matrix(p + off::kCmdJntPosFriOffset, m.cmd_jnt_pos_fri_offset);
  get_matrix(p + off::kCmdCartPos, m.cmd_cart_pos);
  get_matrix(p + off::kCmdCartPosFriOffset, m.cmd_cart_pos_fri_offset);
  get_matrix(p + off::kMsrJntTrq, m.msr_jnt_trq);
  get_matrix(p + off::kEstExtJntTrq, m.est_ext_jnt_trq);
  get_vector6(p + off::kEstExtTcpFT, m.est_ext_tcp_ft);
  get_jacobian(p + off::kJacobian, m.jacobian);
  get_matrix(p + off::kMassMatrix, m.mass_matrix);
  get_matrix(p + off::kGravity, m.gravity);
  return DecodeStatus::Ok;
}

void encode_command(const FriCommand& c, CommandBytes& out) noexcept {
  std::uint8_t* p = out.data();
  put_header(p, c.send_seq_count, c.refl_seq_count, kCommandSize, kCommandDatagramId);
  put_krl(p, c.krl);
  put_u32(p + off::kCmdFlags, c.cmd_flags);
  put_matrix(p + off::kJntPos, c.jnt_pos);
  put_matrix(p + off::kCartPos, c.cart_pos);
  put_matrix(p + off::kAddJntTrq, c.add_jnt_trq);
  put_vector6(p + off::kAddTcpFT, c.add_tcp_ft);
  put_matrix(p + off::kJntStiffness, c.jnt_stiffness);
  put_matrix(p + off::kJntDamping, c.jnt_damping);
  put_vector6(p + off::kCartStiffness, c.cart_stiffness);
  put_vector6(p + off::kCartDamping, c.cart_damping);
}

DecodeStatus decode_command(const std::uint8_t* p, std::size_t size, FriCommand& c) noexcept {
  const DecodeStatus framing = check_frame(p, size, kCommandSize, kCommandDatagramId);
  if (framing != DecodeStatus::Ok) return framing;
  if (!all_finite(p, kCommandFloats)) return DecodeStatus::NonFiniteValue;

  c.send_seq_count = get_u16(p + off::kSendSeq);
  c.refl_seq_count = get_u16(p + off::kReflSeq);
  get_krl(p, c.krl);
  c.cmd_flags = get_u32(p + off::kCmdFlags);
  get_matrix(p + off::kJntPos, c.jnt_pos);
  get_matrix(p + off::kCartPos, c.cart_pos);
  get_matrix(p + off::kAddJntTrq, c.add_jnt_trq);
  get_vector6(p + off::kAddTcpFT, c.add_tcp_ft);
  get_matrix(p + off::kJntStiffness, c.jnt_stiffness);
  get_matrix(p + off::kJntDamping, c.jnt_damping);
  get_vector6(p + off::kCartStiffness, c.cart_stiffness);
  get_vector6(p + off::kCartDamping, c.cart_damping);
  return DecodeStatus::Ok;
}

// --- SequenceTracker ----------------------------------------------------------------------

SeqResult SequenceTracker::on_received(std::uint16_t seq) noexcept {
  SeqResult result;
  if (!has_last_) {
    has_last_ = true;
    last_ = seq;
    ++in_order_;
    return result;
  }
  // Signed 16-bit difference: 0 -> 65535 reads as one step back, 65535 -> 0 as one forward.
  const auto diff = static_cast<std::int16_t>(static_cast<std::uint16_t>(seq - last_));
  if (diff == 0) {
    stale_run_ = 0;
    ++duplicates_;
    result.kind = SeqClass::Duplicate;
    return result;
  }
  if (diff < 0) {
    if (++stale_run_ < kStaleRunForResync) {
      ++stale_;
      result.kind = SeqClass::Stale;
      return result;
    }
    ++resyncs_;
    stale_run_ = 0;
    last_ = seq;
    ++in_order_;
    return result;
  }
  stale_run_ = 0;
  last_ = seq;
  if (diff == 1) {
    ++in_order_;
    return result;
  }
  ++gaps_;
  result.kind = SeqClass::Gap;
  result.missed = static_cast<std::uint16_t>(diff - 1);
  missed_ += result.missed;
  return result;
}

void SequenceTracker::reset() noexcept { *this = SequenceTracker(); }

}  // namespace safedoor::fri
