// The codec against the tables of docs/fri-1.0-wire.md: every field at its documented offset, both
// ways, the Z, Y, X rotational order converted, and every refusal with its reason.
#include "fri/fri_codec.hpp"

#include "wire_bytes.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>

namespace safedoor::fri {
namespace {

using test::WireReader;
using test::WireWriter;

// Wire row/element k of a 6-vector holds project element kProjectOfWire[k]: x, y, z, then the
// rotational part in the wire's z, y, x order.
constexpr int kProjectOfWire[6] = {0, 1, 2, 5, 4, 3};

// A distinct value for each wire float, exact in single precision.
float code_at(std::size_t offset) { return static_cast<float>(offset) + 0.5f; }

// One documented float array: offset, element count, and the project value holding wire
// element k.
template <typename T>
struct FloatField {
  const char* name;
  std::size_t offset;
  int count;
  double& (*at)(T&, int k);
};

const FloatField<FriMeasurement> kMeasurementFloats[] = {
    {"timestamp", 140, 1, [](FriMeasurement& m, int) -> double& { return m.intf.timestamp; }},
    {"desiredMsrSampleTime", 148, 1,
     [](FriMeasurement& m, int) -> double& { return m.intf.desired_msr_sample_time; }},
    {"desiredCmdSampleTime", 152, 1,
     [](FriMeasurement& m, int) -> double& { return m.intf.desired_cmd_sample_time; }},
    {"safetyLimits", 156, 1, [](FriMeasurement& m, int) -> double& { return m.intf.safety_limits; }},
    {"answerRate", 160, 1, [](FriMeasurement& m, int) -> double& { return m.intf.answer_rate; }},
    {"latency", 164, 1, [](FriMeasurement& m, int) -> double& { return m.intf.latency; }},
    {"jitter", 168, 1, [](FriMeasurement& m, int) -> double& { return m.intf.jitter; }},
    {"missRate", 172, 1, [](FriMeasurement& m, int) -> double& { return m.intf.miss_rate; }},
    {"temperature", 188, 7,
     [](FriMeasurement& m, int k) -> double& { return m.robot.temperature(k); }},
    {"msrJntPos", 216, 7, [](FriMeasurement& m, int k) -> double& { return m.msr_jnt_pos(k); }},
    {"msrCartPos", 244, 12,
     [](FriMeasurement& m, int k) -> double& { return m.msr_cart_pos(k / 4, k % 4); }},
    {"cmdJntPos", 292, 7, [](FriMeasurement& m, int k) -> double& { return m.cmd_jnt_pos(k); }},
    {"cmdJntPosFriOffset", 320, 7,
     [](FriMeasurement& m, int k) -> double& { return m.cmd_jnt_pos_fri_offset(k); }},
    {"cmdCartPos", 348, 12,
     [](FriMeasurement& m, int k) -> double& { return m.cmd_cart_pos(k / 4, k % 4); }},
    {"cmdCartPosFriOffset", 396, 12,
     [](FriMeasurement& m, int k) -> double& { return m.cmd_cart_pos_fri_offset(k / 4, k % 4); }},
    {"msrJntTrq", 444, 7, [](FriMeasurement& m, int k) -> double& { return m.msr_jnt_trq(k); }},
    {"estExtJntTrq", 472, 7,
     [](FriMeasurement& m, int k) -> double& { return m.est_ext_jnt_trq(k); }},
    {"estExtTcpFT", 500, 6,
     [](FriMeasurement& m, int k) -> double& { return m.est_ext_tcp_ft(kProjectOfWire[k]); }},
    {"jacobian", 524, 42,
     [](FriMeasurement& m, int k) -> double& { return m.jacobian(kProjectOfWire[k / 7], k % 7); }},
    {"massMatrix", 692, 49,
     [](FriMeasurement& m, int k) -> double& { return m.mass_matrix(k / 7, k % 7); }},
    {"gravity", 888, 7, [](FriMeasurement& m, int k) -> double& { return m.gravity(k); }},
};

const FloatField<FriCommand> kCommandFloats[] = {
    {"jntPos", 144, 7, [](FriCommand& c, int k) -> double& { return c.jnt_pos(k); }},
    {"cartPos", 172, 12, [](FriCommand& c, int k) -> double& { return c.cart_pos(k / 4, k % 4); }},
    {"addJntTrq", 220, 7, [](FriCommand& c, int k) -> double& { return c.add_jnt_trq(k); }},
    {"addTcpFT", 248, 6,
     [](FriCommand& c, int k) -> double& { return c.add_tcp_ft(kProjectOfWire[k]); }},
    {"jntStiffness", 272, 7, [](FriCommand& c, int k) -> double& { return c.jnt_stiffness(k); }},
    {"jntDamping", 300, 7, [](FriCommand& c, int k) -> double& { return c.jnt_damping(k); }},
    {"cartStiffness", 328, 6,
     [](FriCommand& c, int k) -> double& { return c.cart_stiffness(kProjectOfWire[k]); }},
    {"cartDamping", 352, 6,
     [](FriCommand& c, int k) -> double& { return c.cart_damping(kProjectOfWire[k]); }},
};

// Every float of `table` in `msg` set to its code, written on the wire at its offset, checked in `msg`, or
// checked on the wire.
template <typename T, std::size_t N>
void set_floats(T& msg, const FloatField<T> (&table)[N]) {
  for (const auto& f : table)
    for (int k = 0; k < f.count; ++k) f.at(msg, k) = code_at(f.offset + 4 * k);
}
template <typename T, std::size_t N>
void write_floats(WireWriter& w, const FloatField<T> (&table)[N]) {
  for (const auto& f : table)
    for (int k = 0; k < f.count; ++k) w.f32(f.offset + 4 * k, code_at(f.offset + 4 * k));
}
template <typename T, std::size_t N>
void expect_floats(T& msg, const FloatField<T> (&table)[N]) {
  for (const auto& f : table)
    for (int k = 0; k < f.count; ++k) EXPECT_EQ(f.at(msg, k), code_at(f.offset + 4 * k)) << f.name << "[" << k << "]";
}
template <typename T, std::size_t N>
void expect_wire_floats(WireReader& r, const FloatField<T> (&table)[N]) {
  for (const auto& f : table)
    for (int k = 0; k < f.count; ++k)
      EXPECT_EQ(r.f32(f.offset + 4 * k), code_at(f.offset + 4 * k)) << f.name << "[" << k << "]";
}

// The opening both datagrams share (offsets 0-137): sendSeqCount, reflSeqCount, packetSize and
// datagramId, then the KRL block, where realData[i] holds its code, intData[i] = krl_ints(i) and boolData
// the bits given. Set in a struct, written on the wire, checked in a struct or on the wire.
using IntAt = int (*)(int i);
struct Opening {
  std::uint16_t send_seq;
  std::uint16_t refl_seq;
  IntAt krl_ints;
  std::uint16_t krl_bools;
};
// packetSize and datagramId of one datagram, as documented.
struct Datagram {
  std::uint16_t size;
  std::uint16_t id;
};
constexpr Datagram kMeasurementDatagram{916, 0x2006};
constexpr Datagram kCommandDatagram{376, 0x1005};

template <typename T>
void set_opening(T& msg, const Opening& o) {
  msg.send_seq_count = o.send_seq;
  msg.refl_seq_count = o.refl_seq;
  for (int i = 0; i < 16; ++i) {
    msg.krl.real_data[i] = code_at(8 + 4 * i);
    msg.krl.int_data[i] = o.krl_ints(i);
  }
  msg.krl.bool_data = o.krl_bools;
}
void write_opening(WireWriter& w, const Datagram& d, const Opening& o) {
  w.u16(0, o.send_seq);
  w.u16(2, o.refl_seq);
  w.u16(4, d.size);
  w.u16(6, d.id);
  for (int i = 0; i < 16; ++i) {
    w.f32(8 + 4 * i, code_at(8 + 4 * i));
    w.i32(72 + 4 * i, o.krl_ints(i));
  }
  w.u16(136, o.krl_bools);
}
template <typename T>
void expect_opening(const T& msg, const Opening& o) {
  EXPECT_EQ(msg.send_seq_count, o.send_seq);
  EXPECT_EQ(msg.refl_seq_count, o.refl_seq);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(msg.krl.real_data[i], code_at(8 + 4 * i)) << "realData " << i;
    EXPECT_EQ(msg.krl.int_data[i], o.krl_ints(i)) << "intData " << i;
  }
  EXPECT_EQ(msg.krl.bool_data, o.krl_bools);
}
void expect_wire_opening(WireReader& r, const Datagram& d, const Opening& o) {
  EXPECT_EQ(r.u16(0), o.send_seq) << "sendSeqCount";
  EXPECT_EQ(r.u16(2), o.refl_seq) << "reflSeqCount";
  EXPECT_EQ(r.u16(4), d.size) << "packetSize";
  EXPECT_EQ(r.u16(6), d.id) << "datagramId";
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(r.f32(8 + 4 * i), code_at(8 + 4 * i)) << "realData " << i;
    EXPECT_EQ(r.i32(72 + 4 * i), o.krl_ints(i)) << "intData " << i;
  }
  EXPECT_EQ(r.u16(136), o.krl_bools);
  EXPECT_EQ(r.u16(138), 0) << "fill";
}

int msr_out_ints(int i) { return -1000 - i; }
int msr_in_ints(int i) { return 7 * i - 50; }
int cmd_out_ints(int i) { return 1 << i; }
int cmd_in_ints(int i) { return -i; }

// --- measurement: struct -> bytes ---------------------------------------------------------

TEST(FriMeasurementLayout, EveryFieldIsEncodedAtItsDocumentedOffset) {
  const Opening opening{0x1234, 0xabcd, msr_out_ints, 0x8421};
  FriMeasurement m;
  set_opening(m, opening);
  m.intf.state = FriState::Command;
  m.intf.quality = FriQuality::Bad;
  m.intf.miss_counter = 0xdeadbeef;
  m.robot.power = 0x007f;
  m.robot.control = ControlScheme::JntImp;
  m.robot.error = 0x0102;
  m.robot.warning = 0x0304;
  set_floats(m, kMeasurementFloats);

  MeasurementBytes bytes;
  bytes.fill(0xee);
  encode_measurement(m, bytes);
  WireReader r(bytes.data(), bytes.size());

  EXPECT_EQ(bytes[0], 0x34);  // little endian, spelled out once
  EXPECT_EQ(bytes[1], 0x12);
  expect_wire_opening(r, kMeasurementDatagram, opening);
  EXPECT_EQ(r.u16(144), 2) << "state";
  EXPECT_EQ(r.u16(146), 1) << "quality";
  EXPECT_EQ(r.u32(176), 0xdeadbeefu) << "missCounter";
  EXPECT_EQ(r.u16(180), 0x007f) << "power";
  EXPECT_EQ(r.u16(182), 3) << "control";
  EXPECT_EQ(r.u16(184), 0x0102) << "error";
  EXPECT_EQ(r.u16(186), 0x0304) << "warning";
  expect_wire_floats(r, kMeasurementFloats);

  EXPECT_TRUE(r.unread().empty()) << "first byte the test did not check: " << r.unread().front();
}

TEST(FriMeasurementLayout, RotationalPartOfWrenchAndJacobianGoesOutAsZYX) {
  FriMeasurement m;
  m.est_ext_tcp_ft << 1, 2, 3, 4, 5, 6;  // fx fy fz tx ty tz
  m.jacobian.row(3).setConstant(30);     // ax
  m.jacobian.row(4).setConstant(40);     // ay
  m.jacobian.row(5).setConstant(50);     // az
  MeasurementBytes bytes;
  encode_measurement(m, bytes);
  WireReader r(bytes.data(), bytes.size());

  const float wrench[6] = {1, 2, 3, 6, 5, 4};  // Fx Fy Fz Tz Ty Tx
  for (int k = 0; k < 6; ++k) EXPECT_EQ(r.f32(500 + 4 * k), wrench[k]) << k;
  for (int c = 0; c < 7; ++c) {
    EXPECT_EQ(r.f32(524 + 4 * (3 * 7 + c)), 50.0f) << "wire row RZ";
    EXPECT_EQ(r.f32(524 + 4 * (4 * 7 + c)), 40.0f) << "wire row RY";
    EXPECT_EQ(r.f32(524 + 4 * (5 * 7 + c)), 30.0f) << "wire row RX";
  }
}

// --- measurement: bytes -> struct ---------------------------------------------------------

const Opening kHandBuiltMeasurementOpening{0x0102, 0xfffe, msr_in_ints, 0x0001};

MeasurementBytes hand_built_measurement() {
  MeasurementBytes bytes{};
  WireWriter w(bytes.data());
  write_opening(w, kMeasurementDatagram, kHandBuiltMeasurementOpening);
  w.u16(144, 1);
  w.u16(146, 3);
  w.u32(176, 123456);
  w.u16(180, 0x0055);
  w.u16(182, 1);
  w.u16(184, 9);
  w.u16(186, 10);
  write_floats(w, kMeasurementFloats);
  return bytes;
}

TEST(FriMeasurementLayout, EveryFieldIsDecodedFromItsDocumentedOffset) {
  const MeasurementBytes bytes = hand_built_measurement();
  FriMeasurement m;
  ASSERT_EQ(decode_measurement(bytes.data(), bytes.size(), m), DecodeStatus::Ok);

  expect_opening(m, kHandBuiltMeasurementOpening);
  EXPECT_EQ(m.intf.state, FriState::Monitor);
  EXPECT_EQ(m.intf.quality, FriQuality::Perfect);
  EXPECT_EQ(m.intf.miss_counter, 123456u);
  EXPECT_EQ(m.robot.power, 0x0055);
  EXPECT_EQ(m.robot.control, ControlScheme::Position);
  EXPECT_EQ(m.robot.error, 9);
  EXPECT_EQ(m.robot.warning, 10);
  expect_floats(m, kMeasurementFloats);
}

TEST(FriMeasurementLayout, WireZYXTorquesArriveAsXYZ) {
  MeasurementBytes bytes = hand_built_measurement();
  WireWriter w(bytes.data());
  const float wire[6] = {1, 2, 3, 6, 5, 4};  // Fx Fy Fz Tz Ty Tx
  for (int k = 0; k < 6; ++k) w.f32(500 + 4 * k, wire[k]);
  for (int c = 0; c < 7; ++c) w.f32(524 + 4 * (3 * 7 + c), 99.0f);  // RZ row
  FriMeasurement m;
  ASSERT_EQ(decode_measurement(bytes.data(), bytes.size(), m), DecodeStatus::Ok);
  EXPECT_EQ(m.est_ext_tcp_ft, (Vector6() << 1, 2, 3, 4, 5, 6).finished());
  EXPECT_TRUE((m.jacobian.row(5).array() == 99.0).all()) << "RZ is the project's az row";
}

TEST(FriMeasurementLayout, InvalidEnumValuesReadAsTheFailSafeOne) {
  MeasurementBytes bytes = hand_built_measurement();
  WireWriter w(bytes.data());
  w.u16(144, 0xffff);  // "-1 invalid"
  w.u16(146, 0xffff);
  w.u16(182, 7);
  FriMeasurement m;
  ASSERT_EQ(decode_measurement(bytes.data(), bytes.size(), m), DecodeStatus::Ok);
  EXPECT_EQ(m.intf.state, FriState::Off);
  EXPECT_EQ(m.intf.quality, FriQuality::Unacceptable);
  EXPECT_EQ(m.robot.control, ControlScheme::Other);
}

// --- command ------------------------------------------------------------------------------

TEST(FriCommandLayout, EveryFieldIsEncodedAtItsDocumentedOffset) {
  const Opening opening{0xfffe, 0x0001, cmd_out_ints, 0x1001};
  FriCommand c;
  set_opening(c, opening);
  c.cmd_flags = 0x00003535;
  set_floats(c, kCommandFloats);

  CommandBytes bytes;
  bytes.fill(0xee);
  encode_command(c, bytes);
  WireReader r(bytes.data(), bytes.size());

  expect_wire_opening(r, kCommandDatagram, opening);
  EXPECT_EQ(r.u32(140), 0x00003535u) << "cmdFlags";
  expect_wire_floats(r, kCommandFloats);
  EXPECT_TRUE(r.unread().empty()) << "first byte the test did not check: " << r.unread().front();
}

TEST(FriCommandLayout, AdditionalWrenchAndCartesianImpedanceGoOutAsZYX) {
  FriCommand c;
  c.add_tcp_ft << 1, 2, 3, 4, 5, 6;
  c.cart_stiffness << 10, 20, 30, 40, 50, 60;
  c.cart_damping << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  CommandBytes bytes;
  encode_command(c, bytes);
  WireReader r(bytes.data(), bytes.size());
  const float ft[6] = {1, 2, 3, 6, 5, 4};
  const float stiff[6] = {10, 20, 30, 60, 50, 40};  // Cx Cy Cz Ca(Rz) Cb(Ry) Cc(Rx)
  const float damp[6] = {0.1f, 0.2f, 0.3f, 0.6f, 0.5f, 0.4f};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(r.f32(248 + 4 * k), ft[k]);
    EXPECT_EQ(r.f32(328 + 4 * k), stiff[k]);
    EXPECT_EQ(r.f32(352 + 4 * k), damp[k]);
  }
}

const Opening kHandBuiltCommandOpening{77, 76, cmd_in_ints, 0x0003};

CommandBytes hand_built_command() {
  CommandBytes bytes{};
  WireWriter w(bytes.data());
  write_opening(w, kCommandDatagram, kHandBuiltCommandOpening);
  w.u32(140, 0x0035);
  write_floats(w, kCommandFloats);
  return bytes;
}

TEST(FriCommandLayout, EveryFieldIsDecodedFromItsDocumentedOffset) {
  const CommandBytes bytes = hand_built_command();
  FriCommand c;
  ASSERT_EQ(decode_command(bytes.data(), bytes.size(), c), DecodeStatus::Ok);
  expect_opening(c, kHandBuiltCommandOpening);
  EXPECT_EQ(c.cmd_flags, 0x0035u);
  expect_floats(c, kCommandFloats);
}

// --- round trips --------------------------------------------------------------------------

TEST(FriRoundTrip, MeasurementSurvivesEncodeAndDecode) {
  FriMeasurement m;
  m.send_seq_count = 65535;
  m.krl.real_data[3] = -2.5f;
  m.krl.int_data[15] = std::numeric_limits<std::int32_t>::min();
  m.intf.state = FriState::Command;
  m.intf.quality = FriQuality::Ok;
  m.intf.miss_counter = std::numeric_limits<std::uint32_t>::max();
  m.robot.control = ControlScheme::CartImp;
  for (const auto& f : kMeasurementFloats)
    for (int k = 0; k < f.count; ++k) f.at(m, k) = std::ldexp(1.0, (k % 20) - 10) * (k % 2 ? -1 : 1);

  MeasurementBytes bytes;
  encode_measurement(m, bytes);
  FriMeasurement back;
  ASSERT_EQ(decode_measurement(bytes.data(), bytes.size(), back), DecodeStatus::Ok);
  MeasurementBytes again;
  encode_measurement(back, again);
  EXPECT_EQ(bytes, again);
  EXPECT_EQ(back.krl.int_data[15], m.krl.int_data[15]);
  EXPECT_EQ(back.intf.miss_counter, m.intf.miss_counter);
  EXPECT_EQ(back.jacobian, m.jacobian);
  EXPECT_EQ(back.est_ext_tcp_ft, m.est_ext_tcp_ft);
  EXPECT_EQ(back.mass_matrix, m.mass_matrix);
}

TEST(FriRoundTrip, CommandSurvivesEncodeAndDecodeToSinglePrecision) {
  FriCommand c;
  c.cmd_flags = kFlagJntPos | kFlagJntTrq | kFlagJntStiff | kFlagJntDamp;
  c.jnt_pos << 0.1, -0.2, 0.3, -1.4, 0.5, 1.6, -2.7;
  c.add_tcp_ft << 1.1, 2.2, 3.3, 0.01, 0.02, 0.03;
  c.cart_stiffness << 4000, 4000, 4000, 200, 200, 200;
  CommandBytes bytes;
  encode_command(c, bytes);
  FriCommand back;
  ASSERT_EQ(decode_command(bytes.data(), bytes.size(), back), DecodeStatus::Ok);
  EXPECT_EQ(back.cmd_flags, c.cmd_flags);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(back.jnt_pos(i), static_cast<float>(c.jnt_pos(i)));
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(back.add_tcp_ft(i), static_cast<float>(c.add_tcp_ft(i)));
    EXPECT_EQ(back.cart_stiffness(i), static_cast<float>(c.cart_stiffness(i)));
  }
}

// Every byte of `bytes` is zero but packetSize and datagramId (offsets 4-7).
template <std::size_t N>
void expect_zeros_apart_from_size_and_id(const std::array<std::uint8_t, N>& bytes) {
  for (std::size_t i = 0; i < N; ++i)
    if (i < 4 || i >= 8) {
      ASSERT_EQ(bytes[i], 0) << i;
    }
}

TEST(FriRoundTrip, DefaultStructsEncodeToZerosApartFromSizeAndId) {
  MeasurementBytes mb;
  mb.fill(0xee);
  encode_measurement(FriMeasurement{}, mb);
  expect_zeros_apart_from_size_and_id(mb);
  CommandBytes cb;
  cb.fill(0xee);
  encode_command(FriCommand{}, cb);
  expect_zeros_apart_from_size_and_id(cb);
}

// --- refusals -----------------------------------------------------------------------------

TEST(FriRefusal, MeasurementOfWrongLengthIsRefused) {
  std::uint8_t buf[1024] = {};
  const MeasurementBytes good = hand_built_measurement();
  std::memcpy(buf, good.data(), good.size());
  FriMeasurement m;
  EXPECT_EQ(decode_measurement(buf, 915, m), DecodeStatus::WrongSize);
  EXPECT_EQ(decode_measurement(buf, 917, m), DecodeStatus::WrongSize);
  EXPECT_EQ(decode_measurement(buf, 376, m), DecodeStatus::WrongSize);
  EXPECT_EQ(decode_measurement(buf, 0, m), DecodeStatus::WrongSize);
  EXPECT_EQ(decode_measurement(nullptr, 916, m), DecodeStatus::WrongSize);
  EXPECT_EQ(decode_measurement(buf, 916, m), DecodeStatus::Ok);
}

TEST(FriRefusal, CommandOfWrongLengthIsRefused) {
  const CommandBytes good = hand_built_command();
  FriCommand c;
  EXPECT_EQ(decode_command(good.data(), 375, c), DecodeStatus::WrongSize);
  EXPECT_EQ(decode_command(nullptr, 376, c), DecodeStatus::WrongSize);
}

// How the hand-built datagram decodes with the u16 at `offset` set to `value`.
DecodeStatus measurement_status_with_u16(std::size_t offset, std::uint16_t value) {
  MeasurementBytes bytes = hand_built_measurement();
  WireWriter(bytes.data()).u16(offset, value);
  FriMeasurement m;
  return decode_measurement(bytes.data(), bytes.size(), m);
}
DecodeStatus command_status_with_u16(std::size_t offset, std::uint16_t value) {
  CommandBytes bytes = hand_built_command();
  WireWriter(bytes.data()).u16(offset, value);
  FriCommand c;
  return decode_command(bytes.data(), bytes.size(), c);
}

TEST(FriRefusal, PacketSizeFieldMustMatch) {
  EXPECT_EQ(measurement_status_with_u16(4, 915), DecodeStatus::WrongPacketSize);
  EXPECT_EQ(command_status_with_u16(4, 916), DecodeStatus::WrongPacketSize);
}

TEST(FriRefusal, DatagramIdMustMatch) {
  EXPECT_EQ(measurement_status_with_u16(6, 0x1005), DecodeStatus::WrongDatagramId);
  EXPECT_EQ(command_status_with_u16(6, 0x2006), DecodeStatus::WrongDatagramId);
}

// Offsets of every float of a datagram, from the tables above.
template <typename T, std::size_t N>
std::set<std::size_t> float_offsets(const FloatField<T> (&fields)[N]) {
  std::set<std::size_t> out;
  for (int i = 0; i < 16; ++i) out.insert(8 + 4 * i);  // KRL realData
  for (const auto& f : fields)
    for (int k = 0; k < f.count; ++k) out.insert(f.offset + 4 * k);
  return out;
}

TEST(FriRefusal, NaNOrInfInAnyMeasurementFloatIsRefusedAndNothingIsWritten) {
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  for (std::size_t off : float_offsets(kMeasurementFloats)) {
    for (float b : bad) {
      MeasurementBytes bytes = hand_built_measurement();
      WireWriter(bytes.data()).f32(off, b);
      FriMeasurement m;
      m.send_seq_count = 4242;
      ASSERT_EQ(decode_measurement(bytes.data(), bytes.size(), m), DecodeStatus::NonFiniteValue)
          << "offset " << off;
      ASSERT_EQ(m.send_seq_count, 4242) << "a refused datagram must not be half-read";
    }
  }
}

TEST(FriRefusal, NaNBitPatternInAnIntegerFieldIsJustAnInteger) {
  MeasurementBytes bytes = hand_built_measurement();
  WireWriter(bytes.data()).u32(176, 0x7fc00000);  // missCounter
  WireWriter(bytes.data()).u32(72, 0x7f800000);   // intData[0]
  FriMeasurement m;
  ASSERT_EQ(decode_measurement(bytes.data(), bytes.size(), m), DecodeStatus::Ok);
  EXPECT_EQ(m.intf.miss_counter, 0x7fc00000u);
}

TEST(FriRefusal, NaNOrInfInAnyCommandFloatIsRefused) {
  for (std::size_t off : float_offsets(kCommandFloats)) {
    CommandBytes bytes = hand_built_command();
    WireWriter(bytes.data()).f32(off, off % 8 ? std::numeric_limits<float>::infinity()
                                              : std::numeric_limits<float>::quiet_NaN());
    FriCommand c;
    ASSERT_EQ(decode_command(bytes.data(), bytes.size(), c), DecodeStatus::NonFiniteValue)
        << "offset " << off;
  }
  CommandBytes flags_only = hand_built_command();
  WireWriter(flags_only.data()).u32(140, 0x7f800000);
  FriCommand c;
  EXPECT_EQ(decode_command(flags_only.data(), flags_only.size(), c), DecodeStatus::Ok);
}

TEST(FriRefusal, ADoubleBeyondFloatRangeIsSentAsInfAndRefusedAtTheOtherEnd) {
  FriCommand c;
  c.add_jnt_trq(2) = 1e300;
  CommandBytes bytes;
  encode_command(c, bytes);
  EXPECT_TRUE(std::isinf(WireReader(bytes.data(), bytes.size()).f32(220 + 8)));
  FriCommand back;
  EXPECT_EQ(decode_command(bytes.data(), bytes.size(), back), DecodeStatus::NonFiniteValue);
}

// kDecodeStatuses comes from the same list as the enumerators, so a new status is covered here.
TEST(FriRefusal, EveryStatusHasItsOwnMessage) {
  std::set<std::string> texts;
  for (DecodeStatus s : kDecodeStatuses) {
    const std::string text = to_string(s);
    EXPECT_NE(text, "unknown decode status") << static_cast<int>(s);
    texts.insert(text);
  }
  EXPECT_EQ(texts.size(), std::size(kDecodeStatuses));
  EXPECT_EQ(std::size(kDecodeStatuses), static_cast<std::size_t>(DecodeStatus::NonFiniteValue) + 1);
}

// --- sequence counters --------------------------------------------------------------------

TEST(SequenceTracker, ClassifiesInOrderDuplicateStaleAndGap) {
  SequenceTracker t;
  EXPECT_EQ(t.on_received(10).kind, SeqClass::InOrder);  // first packet sets the reference
  EXPECT_EQ(t.on_received(11).kind, SeqClass::InOrder);
  EXPECT_EQ(t.on_received(11).kind, SeqClass::Duplicate);
  EXPECT_EQ(t.on_received(9).kind, SeqClass::Stale);
  const SeqResult gap = t.on_received(15);
  EXPECT_EQ(gap.kind, SeqClass::Gap);
  EXPECT_EQ(gap.missed, 3);
  EXPECT_EQ(t.last(), 15);
  EXPECT_EQ(t.on_received(14).kind, SeqClass::Stale);
  EXPECT_EQ(t.in_order(), 2u);
  EXPECT_EQ(t.duplicates(), 1u);
  EXPECT_EQ(t.stale(), 2u);
  EXPECT_EQ(t.gaps(), 1u);
  EXPECT_EQ(t.missed(), 3u);
}

TEST(SequenceTracker, CountersWrapFrom65535ToZero) {
  SequenceTracker t;
  t.on_received(65534);
  EXPECT_EQ(t.on_received(65535).kind, SeqClass::InOrder);
  EXPECT_EQ(t.on_received(0).kind, SeqClass::InOrder);
  EXPECT_EQ(t.on_received(65535).kind, SeqClass::Stale) << "65535 is older than 0 after a wrap";
  const SeqResult gap = t.on_received(3);
  EXPECT_EQ(gap.kind, SeqClass::Gap);
  EXPECT_EQ(gap.missed, 2);

  SequenceTracker u;
  u.on_received(65533);
  const SeqResult across = u.on_received(1);
  EXPECT_EQ(across.kind, SeqClass::Gap);
  EXPECT_EQ(across.missed, 3) << "65534, 65535, 0";
}

TEST(SequenceTracker, ARestartedSenderIsFollowedAfterARunOfStalePackets) {
  SequenceTracker t;
  t.on_received(30000);
  for (std::uint16_t s = 1; s < SequenceTracker::kStaleRunForResync; ++s)
    EXPECT_EQ(t.on_received(s).kind, SeqClass::Stale);
  EXPECT_EQ(t.on_received(SequenceTracker::kStaleRunForResync).kind, SeqClass::InOrder);
  EXPECT_EQ(t.resyncs(), 1u);
  EXPECT_EQ(t.on_received(SequenceTracker::kStaleRunForResync + 1).kind, SeqClass::InOrder);
  t.reset();
  EXPECT_FALSE(t.has_reference());
  EXPECT_EQ(t.stale(), 0u);
}

}  // namespace
}  // namespace safedoor::fri
