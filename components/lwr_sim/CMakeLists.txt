# The LWR4+ emulator's pieces. safedoor_door_scene: the MuJoCo scene of the door experiment.
add_library(safedoor_door_scene STATIC door_scene.cpp)
target_include_directories(safedoor_door_scene PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_door_scene
  PUBLIC safedoor_kinematics mujoco::mujoco Eigen3::Eigen
  PRIVATE tinyxml2::tinyxml2)
