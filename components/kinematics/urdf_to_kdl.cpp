#include "kinematics/urdf_to_kdl.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <fstream>
#include <stdexcept>

namespace safedoor::kinematics {
namespace {

KDL::Vector to_kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Rotation to_kdl(const urdf::Rotation& r) { return KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w); }

KDL::Frame to_kdl(const urdf::Pose& p) { return KDL::Frame(to_kdl(p.rotation), to_kdl(p.position)); }

KDL::Joint to_kdl(const urdf::Joint& joint, const std::string& source) {
  const KDL::Frame parent_to_joint = to_kdl(joint.parent_to_joint_origin_transform);
  // KDL wants the axis in the parent link's frame, URDF gives it in the joint frame.
  const KDL::Vector axis = parent_to_joint.M * to_kdl(joint.axis);
  switch (joint.type) {
    case urdf::Joint::FIXED:
      return KDL::Joint(joint.name, KDL::Joint::None);
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(joint.name, parent_to_joint.p, axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(joint.name, parent_to_joint.p, axis, KDL::Joint::TransAxis);
    default:
      throw std::runtime_error(source + ": joint '" + joint.name +
                               "' has a type KDL chains do not support (floating or planar)");
  }
}

KDL::RigidBodyInertia to_kdl(const urdf::Inertial* inertial) {
  if (inertial == nullptr) return KDL::RigidBodyInertia::Zero();
  const urdf::Rotation& r = inertial->origin.rotation;
  const Eigen::Matrix3d R = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  Eigen::Matrix3d I_com;
  I_com << inertial->ixx, inertial->ixy, inertial->ixz,
           inertial->ixy, inertial->iyy, inertial->iyz,
           inertial->ixz, inertial->iyz, inertial->izz;
  // URDF gives the inertia at the CoM in the inertial frame; KDL wants it at the CoM, link axes.
  const Eigen::Matrix3d I = R * I_com * R.transpose();
  return KDL::RigidBodyInertia(inertial->mass, to_kdl(inertial->origin.position),
                               KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

void add_children(KDL::Tree& tree, const urdf::Link& parent, const std::string& source) {
  for (const urdf::LinkSharedPtr& child : parent.child_links) {
    const urdf::Joint& joint = *child->parent_joint;
    const KDL::Segment segment(child->name, to_kdl(joint, source),
                               to_kdl(joint.parent_to_joint_origin_transform),
                               to_kdl(child->inertial.get()));
    if (!tree.addSegment(segment, parent.name)) {
      throw std::runtime_error(source + ": cannot add link '" + child->name + "' to the KDL tree");
    }
    add_children(tree, *child, source);
  }
}

}  // namespace

std::shared_ptr<urdf::ModelInterface> parse_urdf_file(const std::string& urdf_path) {
  if (!std::ifstream(urdf_path).good()) {
    throw std::runtime_error(urdf_path + ": cannot open the URDF file");
  }
  std::shared_ptr<urdf::ModelInterface> model = urdf::parseURDFFile(urdf_path);
  if (!model) throw std::runtime_error(urdf_path + ": not a valid URDF (urdfdom refused it)");
  return model;
}

KDL::Tree kdl_tree_from_urdf(const urdf::ModelInterface& model, const std::string& source) {
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) throw std::runtime_error(source + ": the URDF has no root link");
  KDL::Tree tree(root->name);
  add_children(tree, *root, source);
  return tree;
}

}  // namespace safedoor::kinematics
