// Law (5) of the paper as the emulated KRC computes it, one substep, no physics.
#include "lwr_sim/krc_joint_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace safedoor::sim {
namespace {

ArmSample still_arm() {
  ArmSample a;
  a.q << 0.1, 0.2, 0.3, -1.0, 0.5, 0.6, 0.7;
  a.m_diag << 1.4, 2.1, 0.5, 0.5, 0.008, 0.009, 0.00023;
  a.bias << 0.0, -20.0, 1.0, 8.0, 0.1, 0.5, 0.0;
  return a;
}

JointLawLimits limits() {
  JointLawLimits l;
  l.torque_nm = lwr_torque_limits();
  return l;
}

TEST(KrcJointLaw, ZeroStiffnessAndDampingIsATorqueControllerWithGravityCompensation) {
  ArmSample a = still_arm();
  a.qd = JointVector::Constant(0.3);
  JointTarget t;
  t.q = a.q + JointVector::Constant(0.5);  // ignored with K = 0
  t.torque << 1, 2, 3, 4, 5, 6, 7;
  const JointLawOutput out = krc_joint_law(a, t, limits());
  EXPECT_EQ(out.torque, t.torque + a.bias);
  EXPECT_EQ(out.explicit_torque, out.torque);
  EXPECT_EQ(out.damping_nms, JointVector::Zero());
  EXPECT_EQ(out.saturated, 0);
}

TEST(KrcJointLaw, NormalizedDampingMapsTo2DSqrtKM) {
  ArmSample a = still_arm();
  a.qd = JointVector::Constant(0.2);
  JointTarget t;
  t.q = a.q;
  t.q[3] += 0.01;
  t.stiffness = JointVector::Constant(400.0);
  t.damping = JointVector::Constant(0.7);
  const JointLawOutput out = krc_joint_law(a, t, limits());
  for (int i = 0; i < 7; ++i) {
    const double d = 2.0 * 0.7 * std::sqrt(400.0 * a.m_diag[i]);
    EXPECT_NEAR(out.damping_nms[i], d, 1e-12) << i;
    // (5), damping opposing the velocity; the implicit part is handed over separately.
    const double spring = i == 3 ? 4.0 : 0.0;
    EXPECT_NEAR(out.torque[i], spring - d * 0.2 + a.bias[i], 1e-9) << i;
    EXPECT_NEAR(out.explicit_torque[i], spring + a.bias[i], 1e-9) << i;
  }
}

TEST(KrcJointLaw, TorqueSaturatesAtTheLwrLimitsWithoutExtraDamping) {
  ArmSample a = still_arm();
  a.qd = JointVector::Constant(1.0);
  JointTarget t;
  t.torque = JointVector::Constant(-300.0);
  t.stiffness = JointVector::Constant(100.0);
  t.damping = JointVector::Constant(0.7);
  t.q = a.q;
  const JointLawOutput out = krc_joint_law(a, t, limits());
  EXPECT_EQ(out.saturated, 0x7f);
  EXPECT_EQ(out.torque, -lwr_torque_limits());
  EXPECT_EQ(out.explicit_torque, out.torque);
  EXPECT_EQ(out.damping_nms, JointVector::Zero());
}

TEST(KrcJointLaw, StiffnessBeyondTheIntegrableLimitIsCappedOnTheLightWrist) {
  const ArmSample a = still_arm();
  JointTarget t;
  t.q = a.q;
  t.q[6] += 0.01;
  t.stiffness = JointVector::Constant(5000.0);
  const JointLawLimits l = limits();
  const JointLawOutput out = krc_joint_law(a, t, l);
  EXPECT_EQ(out.stiffness_capped, 1 << 6);  // only A7: 1.5^2 / h^2 * 2.3e-4 = 2070 Nm/rad
  EXPECT_NEAR(out.torque[6], std::pow(1.5 / l.timestep_s, 2) * a.m_diag[6] * 0.01, 1e-9);
}

}  // namespace
}  // namespace safedoor::sim
