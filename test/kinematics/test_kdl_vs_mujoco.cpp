// The URDF (through urdfdom and KDL) and the MJCF (through MuJoCo) describe the same arm:
// same forward kinematics, Jacobian, mass matrix and gravity torque at random configurations.
#include "kinematics/lwr_kinematics.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <random>
#include <string>

namespace sk = safedoor::kinematics;

namespace {

const std::string kModels = std::string(SAFEDOOR_SOURCE_DIR) + "/models/";
constexpr int kConfigurations = 25;

class KdlVsMujoco : public ::testing::Test {
 protected:
  void SetUp() override {
    char error[1000] = "";
    model_ = mj_loadXML((kModels + "lwr4plus.xml").c_str(), nullptr, error, sizeof(error));
    ASSERT_NE(model_, nullptr) << error;
    ASSERT_EQ(model_->nv, safedoor::kLwrDof);
    data_ = mj_makeData(model_);
    tcp_site_ = mj_name2id(model_, mjOBJ_SITE, "tcp");
    flange_site_ = mj_name2id(model_, mjOBJ_SITE, "flange");
    ASSERT_GE(tcp_site_, 0);
    ASSERT_GE(flange_site_, 0);
  }
  void TearDown() override {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }

  // Uniform in the URDF limits, the same sequence on every run.
  std::vector<safedoor::JointVector> configurations(const sk::JointLimits& limits) {
    std::mt19937 rng(20130604);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<safedoor::JointVector> out;
    for (int n = 0; n < kConfigurations; ++n) {
      safedoor::JointVector q;
      for (int i = 0; i < safedoor::kLwrDof; ++i) {
        q[i] = limits.lower_rad[i] + unit(rng) * (limits.upper_rad[i] - limits.lower_rad[i]);
      }
      out.push_back(q);
    }
    return out;
  }

  void forward(const safedoor::JointVector& q) {
    for (int i = 0; i < safedoor::kLwrDof; ++i) {
      data_->qpos[model_->jnt_qposadr[i]] = q[i];
      data_->qvel[i] = 0.0;
    }
    mj_forward(model_, data_);
  }

  Eigen::Isometry3d site_pose(int site) const {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * site);
    pose.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat + 9 * site);
    return pose;
  }

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int tcp_site_ = -1;
  int flange_site_ = -1;
};

}  // namespace

TEST_F(KdlVsMujoco, JointNamesAndRangesAgree) {
  sk::LwrKinematics kdl(kModels + "lwr4plus.urdf", "tcp");
  ASSERT_EQ(model_->njnt, safedoor::kLwrDof);
  for (int i = 0; i < safedoor::kLwrDof; ++i) {
    EXPECT_EQ(mj_id2name(model_, mjOBJ_JOINT, i), kdl.limits().names[i]);
    EXPECT_TRUE(model_->jnt_limited[i]);
    EXPECT_DOUBLE_EQ(model_->jnt_range[2 * i], kdl.limits().lower_rad[i]);
    EXPECT_DOUBLE_EQ(model_->jnt_range[2 * i + 1], kdl.limits().upper_rad[i]);
    // Armature, damping or friction would make MuJoCo's M and bias differ from the rigid body's.
    EXPECT_EQ(model_->dof_armature[i], 0.0);
    EXPECT_EQ(model_->dof_damping[i], 0.0);
    EXPECT_EQ(model_->dof_frictionloss[i], 0.0);
  }
}

TEST_F(KdlVsMujoco, ForwardKinematicsOfTcpAndFlangeAgree) {
  sk::LwrKinematics tcp(kModels + "lwr4plus.urdf", "tcp");
  sk::LwrKinematics flange(kModels + "lwr4plus.urdf", "flange");
  for (const safedoor::JointVector& q : configurations(tcp.limits())) {
    forward(q);
    const Eigen::Isometry3d kdl_tcp = tcp.forward(q), mj_tcp = site_pose(tcp_site_);
    EXPECT_LT((kdl_tcp.translation() - mj_tcp.translation()).norm(), 1e-6);
    EXPECT_LT((kdl_tcp.linear() - mj_tcp.linear()).cwiseAbs().maxCoeff(), 1e-6);
    const Eigen::Isometry3d kdl_flange = flange.forward(q), mj_flange = site_pose(flange_site_);
    EXPECT_LT((kdl_flange.translation() - mj_flange.translation()).norm(), 1e-6);
    EXPECT_LT((kdl_flange.linear() - mj_flange.linear()).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST_F(KdlVsMujoco, GeometricJacobianOfTcpAgrees) {
  sk::LwrKinematics kdl(kModels + "lwr4plus.urdf", "tcp");
  for (const safedoor::JointVector& q : configurations(kdl.limits())) {
    forward(q);
    // mj_jacSite fills 3 x nv row-major blocks: linear, then angular, as the KDL rows.
    Eigen::Matrix<double, 3, safedoor::kLwrDof, Eigen::RowMajor> jacp, jacr;
    mj_jacSite(model_, data_, jacp.data(), jacr.data(), tcp_site_);
    safedoor::Jacobian mj;
    mj << jacp, jacr;
    EXPECT_LT((kdl.jacobian(q) - mj).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST_F(KdlVsMujoco, PoseAndJacobianInOnePassAreThoseOfTheTwoSolvers) {
  for (const char* tip : {"tcp", "flange"}) {
    sk::LwrKinematics kdl(kModels + "lwr4plus.urdf", tip);
    for (const safedoor::JointVector& q : configurations(kdl.limits())) {
      Eigen::Isometry3d pose;
      safedoor::Jacobian jacobian;
      kdl.forward_and_jacobian(q, pose, jacobian);
      // Bit for bit: CartesianImpedance's numbers do not change with the pass it uses.
      EXPECT_TRUE(pose.matrix() == kdl.forward(q).matrix()) << tip;
      EXPECT_TRUE(jacobian == kdl.jacobian(q)) << tip;
    }
  }
}

TEST_F(KdlVsMujoco, MassMatrixAgrees) {
  sk::LwrKinematics kdl(kModels + "lwr4plus.urdf", "tcp");
  for (const safedoor::JointVector& q : configurations(kdl.limits())) {
    forward(q);
    Eigen::Matrix<double, safedoor::kLwrDof, safedoor::kLwrDof, Eigen::RowMajor> mj;
    mj_fullM(model_, mj.data(), data_->qM);
    const safedoor::JointMatrix M = kdl.mass_matrix(q);
    EXPECT_LT((M - mj).cwiseAbs().maxCoeff() / mj.cwiseAbs().maxCoeff(), 1e-5) << "q = " << q.transpose();
  }
}

TEST_F(KdlVsMujoco, GravityTorqueAgrees) {
  sk::LwrKinematics kdl(kModels + "lwr4plus.urdf", "tcp");
  for (const safedoor::JointVector& q : configurations(kdl.limits())) {
    forward(q);  // zero velocity: the bias force is gravity alone
    const Eigen::Map<const safedoor::JointVector> bias(data_->qfrc_bias);
    const safedoor::JointVector g = kdl.gravity_torque(q);
    EXPECT_LT((g - bias).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + bias.cwiseAbs().maxCoeff()))
        << "kdl " << g.transpose() << "\nmujoco " << bias.transpose();
  }
}
