#include <gtest/gtest.h>

#include "runtime/component.hpp"
#include "samples/counter.hpp"

using namespace safedoor;

namespace {
struct Params : Component {
  bool flag = false;
  int64_t count = 3;
  double gain = 0.5;
  std::string mode = "jnt_imp";
  Eigen::Matrix<double, 6, 1> stiffness = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  explicit Params(const std::string& n) : Component(n) {
    add_property("flag", flag, "a flag");
    add_property("count", count, "a count").range(0, 10);
    add_property("gain", gain, "a gain", "N/m").range(0.0, 1.0);
    add_property("mode", mode, "control mode").validate([](const std::string& s) {
      return s == "jnt_imp" || s == "position" ? Result::success() : Result::failure("must be jnt_imp or position");
    });
    add_property("stiffness", stiffness, "Cartesian stiffness", "N/m, Nm/rad").range(0, 1e4);
    add_property("rot", rot, "a rotation");
  }
};
}  // namespace

TEST(Properties, TypedGetAndSet) {
  Params p("p");
  EXPECT_TRUE(p.set_property("gain", Value(0.25)));
  EXPECT_EQ(p.gain, 0.25);
  EXPECT_TRUE(p.set_property("count", Value(int64_t{7})));
  EXPECT_EQ(p.count, 7);
  EXPECT_TRUE(p.set_property("gain", Value(int64_t{1})));  // an int is a fine double
  EXPECT_EQ(p.gain, 1.0);
  EXPECT_EQ(p.property("gain")->unit(), "N/m");
  EXPECT_EQ(p.property("stiffness")->type_name(), "vector6");
  EXPECT_EQ(p.property("rot")->type_name(), "matrix3x3");
}

TEST(Properties, ValidationRefusesAndChangesNothing) {
  Params p("p");
  Result r = p.set_property("gain", Value(1.5));
  EXPECT_FALSE(r);
  EXPECT_EQ(r.message, "p.gain: value 1.5 is out of range [0, 1]");
  EXPECT_EQ(p.gain, 0.5);
  r = p.set_property("count", Value(std::string("many")));
  EXPECT_EQ(r.message, "p.count: expected a int, got a string");
  r = p.set_property("mode", Value(std::string("torque")));
  EXPECT_EQ(r.message, "p.mode: must be jnt_imp or position");
  EXPECT_EQ(p.mode, "jnt_imp");
  r = p.set_property("nope", Value(1.0));
  EXPECT_EQ(r.message, "p has no property 'nope'");
  r = p.set_property_text("gain", "nan");
  EXPECT_FALSE(r);
}

TEST(Properties, TextParsingForXmlAndCommandLine) {
  Params p("p");
  EXPECT_TRUE(p.set_property_text("flag", "1"));
  EXPECT_TRUE(p.flag);
  EXPECT_TRUE(p.set_property_text("stiffness", "0 0 4000 0 0 0"));
  EXPECT_EQ(p.stiffness(2), 4000);
  Result r = p.set_property_text("stiffness", "1 2 3");
  EXPECT_EQ(r.message, "p.stiffness: expected 6 values (6x1), got 3");
  EXPECT_TRUE(p.set_property_text("rot", "0 -1 0, 1 0 0, 0 0 1"));
  EXPECT_EQ(p.rot(0, 1), -1);  // row-major
  EXPECT_EQ(p.rot(1, 0), 1);
  r = p.set_property_text("count", "2.5");
  EXPECT_EQ(r.message, "p.count: '2.5' is not an integer");
  r = p.set_property_text("flag", "yes");
  EXPECT_FALSE(r);
}

TEST(Properties, RefusedWhileRunning) {
  samples::Counter c("c");
  ASSERT_TRUE(c.configure());
  ASSERT_TRUE(c.start());
  Result r = c.set_property_text("step", "2");
  EXPECT_NE(r.message.find("while c runs"), std::string::npos) << r.message;
}

TEST(Operations, CalledDirectlyWhenThereIsNoThread) {
  samples::Counter c("c");
  ASSERT_TRUE(c.configure());
  ASSERT_TRUE(c.start());
  c.update(Cycle{});
  c.update(Cycle{});
  EXPECT_EQ(std::get<double>(c.call("add", {Value(int64_t{10})}).value), 12.0);
  EXPECT_EQ(std::get<double>(c.call("reset", {}).value), 0.0);
  EXPECT_EQ(c.call("add", {}).message, "c.add: takes 1 argument(s), got 0");
  EXPECT_EQ(c.call("launch", {}).message, "c has no operation 'launch'");
  EXPECT_EQ(c.call("add", {Value(std::string("x"))}).message, "c.add: argument n: expected a double, got a string");
}
