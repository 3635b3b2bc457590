# Kinematics and rigid-body dynamics of the LWR4+ from its URDF (urdfdom + KDL, no kdl_parser).
add_library(safedoor_kinematics STATIC
  urdf_to_kdl.cpp
  lwr_kinematics.cpp
  pose_ik.cpp)
target_include_directories(safedoor_kinematics PUBLIC ${PROJECT_SOURCE_DIR}/components)
# orocos_kdl 1.5 exports no imported target, only the library name in orocos_kdl_LIBRARIES.
target_include_directories(safedoor_kinematics SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(safedoor_kinematics
  PUBLIC ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model Eigen3::Eigen)
