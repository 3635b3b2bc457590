// After configure, writing and reading fixed-size samples must not touch the heap.
#include <gtest/gtest.h>

#include "heap_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "runtime/deployment.hpp"
#include "samples/register.hpp"


using namespace safedoor;

namespace {
struct Owner : Component {
  explicit Owner(const std::string& n) : Component(n) {}
  using Component::add_port;
};
}  // namespace

TEST(NoAllocation, WriteAndReadOfFixedSizeSamples) {
  Owner w("w"), r("r");
  using Jac = Eigen::Matrix<double, 6, 7>;
  OutputPort<Jac> out("jacobian");
  InputPort<Jac> in_data("d"), in_buf("b"), in_circ("c");
  w.add_port(out);
  r.add_port(in_data);
  r.add_port(in_buf);
  r.add_port(in_circ);
  ASSERT_EQ(out.connect_to(in_data, ConnPolicy::data()).message, "");
  ASSERT_EQ(out.connect_to(in_buf, ConnPolicy::buffer(8)).message, "");
  ASSERT_EQ(out.connect_to(in_circ, ConnPolicy::circular(8)).message, "");
  Jac j = Jac::Random(), got;
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  heap::begin();
  for (int i = 0; i < 10000; ++i) {
    out.write(j);
    in_data.read(got);
    if (i % 3 == 0) in_buf.read(got);
    in_circ.read(got);
  }
  EXPECT_EQ(heap::end(), 0);
}

TEST(NoAllocation, LockstepCyclesOfTheSampleDeployment) {
  samples::register_components();
  auto d = Deployment::load(std::string(SAFEDOOR_SOURCE_DIR) + "/components/samples/sample_counter.xml", {},
                            RunMode::Lockstep);
  ASSERT_TRUE(d->apply_auto());
  ASSERT_TRUE(d->step(0.01));  // warm up
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  heap::begin();
  ASSERT_TRUE(d->step(1.0));
  EXPECT_EQ(heap::end(), 0);
}
