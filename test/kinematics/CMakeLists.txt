safedoor_add_gtest(test_kinematics
  SOURCES test_urdf_model.cpp test_kdl_vs_mujoco.cpp test_no_allocation.cpp
  LIBS safedoor_kinematics mujoco::mujoco safedoor_heap_counter)
