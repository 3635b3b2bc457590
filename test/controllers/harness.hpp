// Driving a controller component by hand: feed its inputs from test output ports, tap its outputs
// with test input ports, and step it with a 1 ms periodic activity (simulated time).
#pragma once
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "controllers/trajectory_generator.hpp"
#include "runtime/activity.hpp"
#include "runtime/component.hpp"

namespace safedoor::control::test {

// What every controller test reads: `using namespace safedoor::control::test;` brings these too.
using namespace safedoor;
using namespace safedoor::control;
using Eigen::Isometry3d;
using Eigen::Vector3d;

// Owner of the test's own ports (ports need an owner for their names).
struct Probe : Component {
  Probe() : Component("test") {}
  using Component::add_port;
};

// Writes into `component`.`port`.
template <typename T>
struct Feed {
  OutputPort<T> out;
  Feed(Probe& probe, Component& component, const std::string& port) : out("to_" + port) {
    probe.add_port(out);
    PortBase* in = component.port(port);
    EXPECT_TRUE(in) << port;
    if (in) {
      EXPECT_EQ(out.connect_to(*in, ConnPolicy::data()).message, "") << port;
    }
  }
  void write(const T& v) { out.write(v); }
};

// Reads `component`.`port`.
template <typename T>
struct Tap {
  InputPort<T> in;
  T last{};
  Tap(Probe& probe, Component& component, const std::string& port) : in("from_" + port) {
    probe.add_port(in);
    PortBase* out = component.port(port);
    EXPECT_TRUE(out) << port;
    if (out) {
      EXPECT_EQ(out->connect_to(in, ConnPolicy::data()).message, "") << port;
    }
  }
  // True when a sample was ever written; `last` holds the latest.
  bool read() { return in.read(last) != FlowStatus::NoData; }
  const T& get() {
    EXPECT_TRUE(read());
    return last;
  }
};

// A component stepped every 1 ms of simulated time.
struct Clock {
  Activity activity;
  int64_t now_ns = 0;
  explicit Clock(Component& c) : activity(c, ActivitySpec::periodic(0.001)) {}
  void step() {
    activity.step(now_ns);
    now_ns += 1000000;
  }
  double now_s() const { return static_cast<double>(now_ns) * 1e-9; }
};

inline void configure_and_start(Component& c) {
  auto r = c.configure();
  ASSERT_TRUE(r.ok) << r.message;
  r = c.start();
  ASSERT_TRUE(r.ok) << r.message;
}

// The URDF's tcp in the flange frame: 0.10 m along the flange z, turned by pi about x.
inline Eigen::Isometry3d urdf_tool() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(0.0, 0.0, 0.10));
  t.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  return t;
}

inline std::string urdf_path() { return std::string(SAFEDOOR_SOURCE_DIR) + "/models/lwr4plus.urdf"; }

// A 6-vector with `value` at index i, zero elsewhere.
inline Vector6 axis6(int i, double value) {
  Vector6 v = Vector6::Zero();
  v[i] = value;
  return v;
}

// A command along E's z only: velocity v_z, stiffness k and damping b there (the paper's command of (15)).
inline CartesianCommand along_z(double v_z, double k, double b, const Eigen::Isometry3d& tool = urdf_tool()) {
  CartesianCommand c;
  c.velocity = axis6(2, v_z);
  c.stiffness = axis6(2, k);
  c.damping = axis6(2, b);
  c.tool = tool;
  return c;
}

// A trajectory generator with its measured flange fed and its setpoint tapped, stepped every 1 ms.
struct GeneratorRig {
  Probe probe;
  TrajectoryGenerator tg{"TG"};
  Feed<Eigen::Isometry3d> flange{probe, tg, "msrCartPos"};
  Tap<ImpedanceSetpoint> setpoint{probe, tg, "setpoint"};
  Clock clock{tg};

  void send(const CartesianCommand& c) {
    ASSERT_EQ(tg.port("command")->host_write(HostCodec<CartesianCommand>::to_host(c)).message, "");
  }
};

}  // namespace safedoor::control::test
