#include <gtest/gtest.h>

#include <thread>

#include "runtime/component.hpp"

using namespace safedoor;

namespace {
// Ports need an owner for their full names.
struct Owner : Component {
  explicit Owner(const std::string& n) : Component(n) {}
  using Component::add_port;
};

template <typename T>
struct Pair {
  Owner w{"writer"}, r{"reader"};
  OutputPort<T> out{"out"};
  InputPort<T> in{"in"};
  explicit Pair(ConnPolicy p) {
    w.add_port(out);
    r.add_port(in);
    EXPECT_EQ(out.connect_to(in, p).message, "");
  }
};
}  // namespace

TEST(Ports, FlowStatusGoesNoDataNewDataOldData) {
  Pair<double> p(ConnPolicy::data());
  double v = -1;
  EXPECT_EQ(p.in.read(v), FlowStatus::NoData);
  p.out.write(3.5);
  EXPECT_EQ(p.in.read(v), FlowStatus::NewData);
  EXPECT_EQ(v, 3.5);
  v = 0;
  EXPECT_EQ(p.in.read(v), FlowStatus::OldData);
  EXPECT_EQ(v, 3.5);
}

TEST(Ports, DataKeepsOnlyTheLatestValue) {
  Pair<int> p(ConnPolicy::data());
  for (int i = 1; i <= 5; ++i) p.out.write(i);
  int v = 0;
  EXPECT_EQ(p.in.read(v), FlowStatus::NewData);
  EXPECT_EQ(v, 5);
  EXPECT_EQ(p.in.read(v), FlowStatus::OldData);
}

// `in` gives first, first + 1, ..., last as new samples, then last again as old data.
void expect_reads(InputPort<int>& in, int first, int last) {
  int v = 0;
  for (int expect = first; expect <= last; ++expect) {
    EXPECT_EQ(in.read(v), FlowStatus::NewData);
    EXPECT_EQ(v, expect);
  }
  EXPECT_EQ(in.read(v), FlowStatus::OldData);
  EXPECT_EQ(v, last);
}

TEST(Ports, BufferRefusesNewSamplesWhenFull) {
  Pair<int> p(ConnPolicy::buffer(3));
  EXPECT_TRUE(p.out.write(1));
  EXPECT_TRUE(p.out.write(2));
  EXPECT_TRUE(p.out.write(3));
  EXPECT_FALSE(p.out.write(4));
  EXPECT_EQ(p.in.channel().refused(), 1u);
  expect_reads(p.in, 1, 3);
}

TEST(Ports, CircularBufferDropsTheOldest) {
  Pair<int> p(ConnPolicy::circular(3));
  for (int i = 1; i <= 5; ++i) EXPECT_TRUE(p.out.write(i));
  EXPECT_EQ(p.in.channel().dropped(), 2u);
  expect_reads(p.in, 3, 5);
}

TEST(Ports, TypeMismatchIsRefusedWithBothNamesAndTypes) {
  Owner w("FRI"), r("Impedance");
  OutputPort<Eigen::Matrix<double, 7, 1>> out("msrJntPos");
  InputPort<Eigen::Matrix<double, 6, 1>> in("wrench");
  w.add_port(out);
  r.add_port(in);
  Result refused = out.connect_to(in, ConnPolicy::data());
  EXPECT_FALSE(refused);
  EXPECT_EQ(refused.message, "type mismatch: FRI.msrJntPos is Vector7 but Impedance.wrench is Vector6");
}

TEST(Ports, OneWriterPerConnection) {
  Owner a("A"), b("B"), c("C");
  OutputPort<double> o1("x"), o2("y");
  InputPort<double> in("in");
  a.add_port(o1);
  b.add_port(o2);
  c.add_port(in);
  ASSERT_EQ(o1.connect_to(in, ConnPolicy::data()).message, "");
  Result refused = o2.connect_to(in, ConnPolicy::data());
  EXPECT_FALSE(refused);
  const std::string err = refused.message;
  EXPECT_NE(err.find("already has a writer (A.x)"), std::string::npos) << err;
}

TEST(Ports, FanOutGivesEachReaderItsOwnCopy) {
  Owner w("w"), r("r");
  OutputPort<double> out("out");
  InputPort<double> in1("in1"), in2("in2");
  w.add_port(out);
  r.add_port(in1);
  r.add_port(in2);
  ASSERT_EQ(out.connect_to(in1, ConnPolicy::data()).message, "");
  ASSERT_EQ(out.connect_to(in2, ConnPolicy::buffer(4)).message, "");
  out.write(1.0);
  out.write(2.0);
  double v;
  EXPECT_EQ(in1.read(v), FlowStatus::NewData);
  EXPECT_EQ(v, 2.0);
  EXPECT_EQ(in2.read(v), FlowStatus::NewData);
  EXPECT_EQ(v, 1.0);
}

TEST(Ports, HostReadsOutputsThroughTheTapAndWritesOnlyUnconnectedInputs) {
  Pair<Eigen::Vector3d> p(ConnPolicy::data());
  Expected<HostSample> before = p.out.host_read();
  ASSERT_TRUE(before) << before.message;
  EXPECT_EQ(before.value.status, FlowStatus::NoData);
  p.out.write(Eigen::Vector3d(1, 2, 3));
  Expected<HostSample> after = p.out.host_read();
  ASSERT_TRUE(after) << after.message;
  EXPECT_EQ(after.value.status, FlowStatus::NewData);
  const HostMatrix& m = after.value.matrix;
  std::string err;
  EXPECT_EQ(m(2, 0), 3.0);
  err = p.in.host_write(m).message;
  EXPECT_NE(err.find("written by writer.out"), std::string::npos) << err;

  Owner o("task");
  InputPort<Eigen::Vector3d> free_in("cmd");
  o.add_port(free_in);
  err = free_in.host_write(HostMatrix::Zero(2, 1)).message;
  EXPECT_NE(err.find("expected shape (3,)"), std::string::npos) << err;
  ASSERT_EQ(free_in.host_write(HostMatrix::Constant(3, 1, 7.0)).message, "");
  Eigen::Vector3d v;
  EXPECT_EQ(free_in.read(v), FlowStatus::NewData);
  EXPECT_EQ(v.x(), 7.0);
}

TEST(Ports, SamplesCrossThreadsInOrderWithoutLoss) {
  Pair<int64_t> p(ConnPolicy::buffer(64));
  constexpr int64_t kN = 200000;
  std::thread writer([&] {
    for (int64_t i = 1; i <= kN;)
      if (p.out.write(i)) ++i;  // a full buffer refuses: try again
  });
  int64_t expect = 1, v = 0;
  while (expect <= kN)
    if (p.in.read(v) == FlowStatus::NewData) {
      ASSERT_EQ(v, expect);
      ++expect;
    }
  writer.join();
}

TEST(Ports, CircularBufferAcrossThreadsNeverReordersOrTears) {
  Pair<Eigen::Matrix<double, 7, 1>> p(ConnPolicy::circular(4));
  constexpr int kN = 100000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int i = 1; i <= kN; ++i) p.out.write(Eigen::Matrix<double, 7, 1>::Constant(i));
    done = true;
  });
  double last = 0;
  Eigen::Matrix<double, 7, 1> v;
  while (!done || p.in.pending() > 0) {
    if (p.in.read(v) == FlowStatus::NewData) {
      ASSERT_EQ(v.minCoeff(), v.maxCoeff()) << "torn sample";
      ASSERT_GT(v(0), last);
      last = v(0);
    }
  }
  writer.join();
  EXPECT_EQ(last, kN);
}
