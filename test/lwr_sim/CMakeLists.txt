safedoor_add_gtest(test_door_reach
  SOURCES test_door_reach.cpp
  LIBS safedoor_door_scene safedoor_kinematics mujoco::mujoco)
safedoor_add_gtest(test_door_scene
  SOURCES test_door_scene.cpp
  LIBS safedoor_door_scene safedoor_kinematics mujoco::mujoco)
