// URDF (through urdfdom) to a KDL tree, instead of kdl_parser (whose Debian package is broken here).
#pragma once

#include <kdl/tree.hpp>
#include <urdf_model/model.h>

#include <memory>

#include <string>

namespace safedoor::kinematics {

// Parses a URDF file; throws std::runtime_error naming the file when it is missing or invalid.
std::shared_ptr<urdf::ModelInterface> parse_urdf_file(const std::string& urdf_path);

// One KDL segment per non-root link, named after the link, carrying the link's parent joint and
// the link's inertia (expressed in the link frame, as KDL wants it). The root link's inertia is
// dropped: KDL trees have no body at the root, and our root (the robot base) is fixed anyway.
// `source` names the file in error messages (unsupported joint types).
KDL::Tree kdl_tree_from_urdf(const urdf::ModelInterface& model, const std::string& source);

}  // namespace safedoor::kinematics
