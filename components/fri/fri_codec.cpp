#include "fri/fri_codec.hpp"

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

namespace safedoor::fri {
namespace {

// Byte offsets, straight from the tables of docs/fri-1.0-wire.md.
namespace off {
constexpr std::size_t kSendSeq = 0, kReflSeq = 2, kPacketSize = 4, kDatagramId = 6;
constexpr std::size_t kKrl = 8;  // realData +0, intData +64, boolData +128, fill +130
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

// --- one wire codec per field type -------------------------------------------------------
// Wire<T>: a T's bytes on the wire (kSize), written and read at a field's offset, and whether those bytes
// hold a NaN or Inf float. The field lists below pick the codec by the member's type.

constexpr std::uint32_t kExponent = 0x7f800000u;  // all ones: Inf or NaN
bool finite_f32(const std::uint8_t* p) noexcept { return (get_u32(p) & kExponent) != kExponent; }

template <typename T>
struct Wire;

// Unsigned integers as themselves, little-endian: u16 and u32.
template <typename U>
struct UnsignedWire {
  static_assert(sizeof(U) == 2 || sizeof(U) == 4, "the wire has u16 and u32 fields");
  static constexpr std::size_t kSize = sizeof(U);
  static void put(std::uint8_t* p, U v) noexcept {
    if constexpr (sizeof(U) == 2) put_u16(p, v);
    else put_u32(p, v);
  }
  static void get(const std::uint8_t* p, U& v) noexcept {
    if constexpr (sizeof(U) == 2) v = get_u16(p);
    else v = get_u32(p);
  }
  static bool finite(const std::uint8_t*) noexcept { return true; }
};
template <>
struct Wire<std::uint16_t> : UnsignedWire<std::uint16_t> {};
template <>
struct Wire<std::uint32_t> : UnsignedWire<std::uint32_t> {};

// SI doubles travel as float32: rounded (and saturated to +-inf) on the way out, widened on the way in.
template <>
struct Wire<double> {
  static constexpr std::size_t kSize = 4;
  static void put(std::uint8_t* p, double v) noexcept { put_f32(p, to_wire_float(v)); }
  static void get(const std::uint8_t* p, double& v) noexcept { v = static_cast<double>(get_f32(p)); }
  static bool finite(const std::uint8_t* p) noexcept { return finite_f32(p); }
};

// An enum as u16; a value beyond its last enumerator (the wire's "-1 invalid") reads as the first.
template <typename E, E kHighest>
struct WireEnum {
  static constexpr std::size_t kSize = 2;
  static void put(std::uint8_t* p, E v) noexcept { put_u16(p, static_cast<std::uint16_t>(v)); }
  static void get(const std::uint8_t* p, E& v) noexcept {
    const std::uint16_t raw = get_u16(p);
    v = raw <= static_cast<std::uint16_t>(kHighest) ? static_cast<E>(raw) : static_cast<E>(0);
  }
  static bool finite(const std::uint8_t*) noexcept { return true; }
};
template <>
struct Wire<FriState> : WireEnum<FriState, FriState::Command> {};
template <>
struct Wire<FriQuality> : WireEnum<FriQuality, FriQuality::Perfect> {};
template <>
struct Wire<ControlScheme> : WireEnum<ControlScheme, ControlScheme::JntImp> {};

// The KRL block: realData (float32, passed through), intData, boolData and two fill bytes.
template <>
struct Wire<KrlData> {
  static constexpr std::size_t kSize = 132;
  static void put(std::uint8_t* p, const KrlData& k) noexcept {
    for (int i = 0; i < kNumKrlValues; ++i) {
      put_f32(p + 4 * i, k.real_data[i]);
      put_u32(p + 64 + 4 * i, static_cast<std::uint32_t>(k.int_data[i]));
    }
    put_u16(p + 128, k.bool_data);
    put_u16(p + 130, 0);
  }
  static void get(const std::uint8_t* p, KrlData& k) noexcept {
    for (int i = 0; i < kNumKrlValues; ++i) {
      k.real_data[i] = get_f32(p + 4 * i);
      k.int_data[i] = static_cast<std::int32_t>(get_u32(p + 64 + 4 * i));
    }
    k.bool_data = get_u16(p + 128);
  }
  static bool finite(const std::uint8_t* p) noexcept {
    for (int i = 0; i < kNumKrlValues; ++i)
      if (!finite_f32(p + 4 * i)) return false;
    return true;
  }
};

// A fixed-size matrix of float32, wire element (r, c) at row(r) * cols + c: row-major, except that a
// 6-row quantity (a wrench, its gains, the jacobian) has its rotational rows in the wire's z, y, x order.
template <int R, int C, int O, int MR, int MC>
struct Wire<Eigen::Matrix<double, R, C, O, MR, MC>> {
  using M = Eigen::Matrix<double, R, C, O, MR, MC>;
  static constexpr std::size_t kSize = 4 * R * C;
  static std::size_t at(int r, int c) noexcept { return 4 * static_cast<std::size_t>((R == 6 ? kWireIndex6[r] : r) * C + c); }
  static void put(std::uint8_t* p, const M& m) noexcept {
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) Wire<double>::put(p + at(r, c), m(r, c));
  }
  static void get(const std::uint8_t* p, M& m) noexcept {
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) Wire<double>::get(p + at(r, c), m(r, c));
  }
  static bool finite(const std::uint8_t* p) noexcept {
    for (std::size_t o = 0; o < kSize; o += 4)
      if (!finite_f32(p + o)) return false;
    return true;
  }
};

// --- the two datagrams, each field once: X(byte offset, member) -----------------------------
// packetSize (offset 4) and datagramId (6) are not members: the encoder writes them, the decoder checks them.

#define SAFEDOOR_FRI_MEASUREMENT_WIRE(X)                                                              \
  X(off::kSendSeq, send_seq_count) X(off::kReflSeq, refl_seq_count) X(off::kKrl, krl)                 \
  X(off::kTimestamp, intf.timestamp) X(off::kState, intf.state) X(off::kQuality, intf.quality)        \
  X(off::kMsrSampleTime, intf.desired_msr_sample_time)                                                \
  X(off::kCmdSampleTime, intf.desired_cmd_sample_time) X(off::kSafetyLimits, intf.safety_limits)      \
  X(off::kAnswerRate, intf.answer_rate) X(off::kLatency, intf.latency) X(off::kJitter, intf.jitter)   \
  X(off::kMissRate, intf.miss_rate) X(off::kMissCounter, intf.miss_counter)                           \
  X(off::kPower, robot.power) X(off::kControl, robot.control) X(off::kError, robot.error)             \
  X(off::kWarning, robot.warning) X(off::kTemperature, robot.temperature)                             \
  X(off::kMsrJntPos, msr_jnt_pos) X(off::kMsrCartPos, msr_cart_pos) X(off::kCmdJntPos, cmd_jnt_pos)   \
  X(off::kCmdJntPosFriOffset, cmd_jnt_pos_fri_offset) X(off::kCmdCartPos, cmd_cart_pos)               \
  X(off::kCmdCartPosFriOffset, cmd_cart_pos_fri_offset) X(off::kMsrJntTrq, msr_jnt_trq)               \
  X(off::kEstExtJntTrq, est_ext_jnt_trq) X(off::kEstExtTcpFT, est_ext_tcp_ft)                         \
  X(off::kJacobian, jacobian) X(off::kMassMatrix, mass_matrix) X(off::kGravity, gravity)

#define SAFEDOOR_FRI_COMMAND_WIRE(X)                                                                  \
  X(off::kSendSeq, send_seq_count) X(off::kReflSeq, refl_seq_count) X(off::kKrl, krl)                 \
  X(off::kCmdFlags, cmd_flags) X(off::kJntPos, jnt_pos) X(off::kCartPos, cart_pos)                    \
  X(off::kAddJntTrq, add_jnt_trq) X(off::kAddTcpFT, add_tcp_ft) X(off::kJntStiffness, jnt_stiffness)  \
  X(off::kJntDamping, jnt_damping) X(off::kCartStiffness, cart_stiffness)                             \
  X(off::kCartDamping, cart_damping)

template <typename Msg, typename Field>
using WireOf = Wire<std::remove_cv_t<std::remove_reference_t<Field>>>;

// The lists tile each datagram: every field starts where the previous one ends (the header's
// packetSize and datagramId between refl_seq_count and the KRL block), the last one at its end.
struct Span {
  std::size_t offset, size;
};
#define SAFEDOOR_SPAN(MSG, offset, member) Span{offset, WireOf<MSG, decltype(std::declval<MSG&>().member)>::kSize},
#define SAFEDOOR_MSR_SPAN(offset, member) SAFEDOOR_SPAN(FriMeasurement, offset, member)
#define SAFEDOOR_CMD_SPAN(offset, member) SAFEDOOR_SPAN(FriCommand, offset, member)
constexpr Span kMeasurementSpans[] = {SAFEDOOR_FRI_MEASUREMENT_WIRE(SAFEDOOR_MSR_SPAN)};
constexpr Span kCommandSpans[] = {SAFEDOOR_FRI_COMMAND_WIRE(SAFEDOOR_CMD_SPAN)};

template <std::size_t N>
constexpr bool tiles(const Span (&s)[N], std::size_t total) {
  if (s[0].offset != off::kSendSeq || s[1].offset != off::kReflSeq || s[2].offset != off::kKrl) return false;
  for (std::size_t i = 3; i < N; ++i)
    if (s[i].offset != s[i - 1].offset + s[i - 1].size) return false;
  return s[N - 1].offset + s[N - 1].size == total;
}
static_assert(tiles(kMeasurementSpans, kMeasurementSize), "measurement fields must tile its 916 bytes");
static_assert(tiles(kCommandSpans, kCommandSize), "command fields must tile its 376 bytes");


void put_header(std::uint8_t* p, std::size_t size, std::uint16_t id) noexcept {
  put_u16(p + off::kPacketSize, static_cast<std::uint16_t>(size));
  put_u16(p + off::kDatagramId, id);
}

DecodeStatus check_frame(const std::uint8_t* p, std::size_t size, std::size_t expected,
                         std::uint16_t id) noexcept {
  if (p == nullptr || size != expected) return DecodeStatus::WrongSize;
  if (get_u16(p + off::kPacketSize) != expected) return DecodeStatus::WrongPacketSize;
  if (get_u16(p + off::kDatagramId) != id) return DecodeStatus::WrongDatagramId;
  return DecodeStatus::Ok;
}

// A datagram's whole layout from its one field list: its size and id, and every field put, got and
// checked for finite values (the same list both ways, mjxmacro style).
template <typename Msg>
struct Datagram;

#define SAFEDOOR_WIRE_PUT(offset, member) WireOf<void, decltype(msg.member)>::put(p + (offset), msg.member);
#define SAFEDOOR_WIRE_GET(offset, member) WireOf<void, decltype(msg.member)>::get(p + (offset), msg.member);
#define SAFEDOOR_WIRE_FINITE(offset, member) \
  finite = finite && WireOf<void, decltype(std::declval<Msg>().member)>::finite(p + (offset));
#define SAFEDOOR_DATAGRAM(Message, FIELDS, size, id)                                               \
  template <>                                                                                      \
  struct Datagram<Message> {                                                                       \
    using Msg = Message;                                                                           \
    static constexpr std::size_t kSize = size;                                                     \
    static constexpr std::uint16_t kId = id;                                                       \
    static void put(const Msg& msg, std::uint8_t* p) noexcept { FIELDS(SAFEDOOR_WIRE_PUT) }        \
    static void get(const std::uint8_t* p, Msg& msg) noexcept { FIELDS(SAFEDOOR_WIRE_GET) }        \
    static bool finite(const std::uint8_t* p) noexcept {                                           \
      bool finite = true;                                                                          \
      FIELDS(SAFEDOOR_WIRE_FINITE)                                                                 \
      return finite;                                                                               \
    }                                                                                              \
  };
SAFEDOOR_DATAGRAM(FriMeasurement, SAFEDOOR_FRI_MEASUREMENT_WIRE, kMeasurementSize, kMeasurementDatagramId)
SAFEDOOR_DATAGRAM(FriCommand, SAFEDOOR_FRI_COMMAND_WIRE, kCommandSize, kCommandDatagramId)
#undef SAFEDOOR_DATAGRAM
#undef SAFEDOOR_WIRE_FINITE
#undef SAFEDOOR_WIRE_GET
#undef SAFEDOOR_WIRE_PUT

template <typename Msg>
void encode(const Msg& msg, std::uint8_t* p) noexcept {
  put_header(p, Datagram<Msg>::kSize, Datagram<Msg>::kId);
  Datagram<Msg>::put(msg, p);
}

// Every float is checked before any field is read: a refused datagram leaves msg as it was.
template <typename Msg>
DecodeStatus decode(const std::uint8_t* p, std::size_t size, Msg& msg) noexcept {
  const DecodeStatus framing = check_frame(p, size, Datagram<Msg>::kSize, Datagram<Msg>::kId);
  if (framing != DecodeStatus::Ok) return framing;
  if (!Datagram<Msg>::finite(p)) return DecodeStatus::NonFiniteValue;
  Datagram<Msg>::get(p, msg);
  return DecodeStatus::Ok;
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

void encode_measurement(const FriMeasurement& msg, MeasurementBytes& out) noexcept { encode(msg, out.data()); }

DecodeStatus decode_measurement(const std::uint8_t* p, std::size_t size, FriMeasurement& msg) noexcept {
  return decode(p, size, msg);
}

void encode_command(const FriCommand& msg, CommandBytes& out) noexcept { encode(msg, out.data()); }

DecodeStatus decode_command(const std::uint8_t* p, std::size_t size, FriCommand& msg) noexcept {
  return decode(p, size, msg);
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
