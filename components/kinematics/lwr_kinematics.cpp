#include "kinematics/lwr_kinematics.hpp"

#include "kinematics/urdf_to_kdl.hpp"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <stdexcept>

namespace safedoor::kinematics {
namespace {

KDL::Chain extract_chain(const KDL::Tree& tree, const std::string& base, const std::string& tip,
                         const std::string& source) {
  const auto& segments = tree.getSegments();
  if (base != tree.getRootSegment()->first && segments.find(base) == segments.end()) {
    throw std::runtime_error(source + ": no link '" + base + "'");
  }
  if (segments.find(tip) == segments.end()) {
    throw std::runtime_error(source + ": no link '" + tip + "'");
  }
  KDL::Chain chain;
  if (!tree.getChain(base, tip, chain)) {
    throw std::runtime_error(source + ": no chain from link '" + base + "' to link '" + tip + "'");
  }
  if (chain.getNrOfJoints() != static_cast<unsigned>(kLwrDof)) {
    throw std::runtime_error(source + ": chain '" + base + "' to '" + tip + "' has " +
                             std::to_string(chain.getNrOfJoints()) + " moving joints, expected 7");
  }
  return chain;
}

JointLimits read_limits(const urdf::ModelInterface& model, const KDL::Chain& chain,
                        const std::string& source) {
  JointLimits limits;
  int i = 0;
  for (const KDL::Segment& segment : chain.segments) {
    if (segment.getJoint().getType() == KDL::Joint::None) continue;
    const std::string& name = segment.getJoint().getName();
    const urdf::JointConstSharedPtr joint = model.getJoint(name);
    if (!joint || !joint->limits) {
      throw std::runtime_error(source + ": joint '" + name + "' has no <limit>");
    }
    limits.names[i] = name;
    limits.lower_rad[i] = joint->limits->lower;
    limits.upper_rad[i] = joint->limits->upper;
    limits.velocity_rad_per_s[i] = joint->limits->velocity;
    limits.effort_nm[i] = joint->limits->effort;
    ++i;
  }
  return limits;
}

Eigen::Isometry3d to_isometry(const KDL::Frame& f) noexcept {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    pose.translation()[r] = f.p(r);
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = f.M(r, c);
  }
  return pose;
}

}  // namespace

struct LwrKinematics::Impl {
  // The solvers keep references to the chain: Impl lives on the heap and never moves.
  Impl(KDL::Chain c, JointLimits l, std::string tip, const Eigen::Vector3d& g)
      : chain(std::move(c)), limits(std::move(l)), tip_link(std::move(tip)), fk(chain), jac(chain),
        dyn(chain, KDL::Vector(g.x(), g.y(), g.z())), q(kLwrDof), torque(kLwrDof),
        kdl_jacobian(kLwrDof), inertia(kLwrDof) {}

  void load(const JointVector& q_in) noexcept { q.data = q_in; }  // same size: no reallocation

  KDL::Chain chain;
  JointLimits limits;
  std::string tip_link;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac;
  KDL::ChainDynParam dyn;
  // Pre-sized scratch, so that the per-cycle calls do not allocate.
  KDL::JntArray q;
  KDL::JntArray torque;
  KDL::Jacobian kdl_jacobian;
  KDL::JntSpaceInertiaMatrix inertia;
  KDL::Frame frame;
};

LwrKinematics::LwrKinematics(const std::string& urdf_path, const std::string& tip_link,
                             const std::string& base_link, const Eigen::Vector3d& gravity_in_base) {
  const auto model = parse_urdf_file(urdf_path);
  const KDL::Tree tree = kdl_tree_from_urdf(*model, urdf_path);
  KDL::Chain chain = extract_chain(tree, base_link, tip_link, urdf_path);
  JointLimits limits = read_limits(*model, chain, urdf_path);
  impl_ = std::make_unique<Impl>(std::move(chain), std::move(limits), tip_link, gravity_in_base);
}

LwrKinematics::~LwrKinematics() = default;
LwrKinematics::LwrKinematics(LwrKinematics&&) noexcept = default;
LwrKinematics& LwrKinematics::operator=(LwrKinematics&&) noexcept = default;

Eigen::Isometry3d LwrKinematics::forward(const JointVector& q) noexcept {
  impl_->load(q);
  impl_->fk.JntToCart(impl_->q, impl_->frame);
  return to_isometry(impl_->frame);
}

void LwrKinematics::forward_and_jacobian(const JointVector& q, Eigen::Isometry3d& pose, Jacobian& jacobian) noexcept {
  // KDL's ChainJntToJacSolver::JntToJac step by step (base-frame twists, the reference point of the
  // columns so far moved to each new segment's tip; JntToJac moves the later ones too, which are then
  // overwritten), keeping the tip pose that ChainFkSolverPos_recursive computes the same way.
  KDL::Jacobian& jac = impl_->kdl_jacobian;
  KDL::Frame tip = KDL::Frame::Identity();
  int j = 0;
  for (const KDL::Segment& segment : impl_->chain.segments) {
    const bool moves = segment.getJoint().getType() != KDL::Joint::None;
    const double qj = moves ? q[j] : 0.0;
    const KDL::Frame next = tip * segment.pose(qj);
    const KDL::Vector shift = next.p - tip.p;
    for (int k = 0; k < j; ++k) jac.setColumn(k, jac.getColumn(k).RefPoint(shift));
    if (moves) jac.setColumn(j++, tip.M * segment.twist(qj, 1.0));
    tip = next;
  }
  pose = to_isometry(tip);
  jacobian = jac.data;
}

Jacobian LwrKinematics::jacobian(const JointVector& q) noexcept {
  impl_->load(q);
  impl_->jac.JntToJac(impl_->q, impl_->kdl_jacobian);
  return impl_->kdl_jacobian.data;
}

JointMatrix LwrKinematics::mass_matrix(const JointVector& q) noexcept {
  impl_->load(q);
  impl_->dyn.JntToMass(impl_->q, impl_->inertia);
  return impl_->inertia.data;
}

JointVector LwrKinematics::gravity_torque(const JointVector& q) noexcept {
  impl_->load(q);
  impl_->dyn.JntToGravity(impl_->q, impl_->torque);
  return impl_->torque.data;
}

const JointLimits& LwrKinematics::limits() const noexcept { return impl_->limits; }
const std::string& LwrKinematics::tip_link() const noexcept { return impl_->tip_link; }

}  // namespace safedoor::kinematics
