# The LWR4+ emulator's pieces. safedoor_door_scene: the MuJoCo scene of the door experiment, its keys
# and its hinge's mechanics.
add_library(safedoor_door_scene STATIC door_keys.cpp door_scene.cpp hinge_mechanics.cpp
  scene_variants.cpp body_region.cpp)
target_include_directories(safedoor_door_scene PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_door_scene
  PUBLIC safedoor_kinematics mujoco::mujoco Eigen3::Eigen
  PRIVATE tinyxml2::tinyxml2)

# safedoor_lwr_sim: LWRSim, the KRC + LWR4+ emulator (law (5), physics, FRI 1.0 KRC side).
add_library(safedoor_lwr_sim STATIC
  krc_joint_law.cpp
  arm_physics.cpp
  person_contact.cpp
  external_wrench.cpp
  lwr_sim.cpp
  lwr_sim_cycle.cpp
  lwr_sim_variants.cpp
  lwr_sim_krc.cpp
 )
target_include_directories(safedoor_lwr_sim PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_lwr_sim
  PUBLIC safedoor_door_scene safedoor_fri safedoor_net safedoor_kinematics safedoor_runtime mujoco::mujoco)
