# One folder a layer: the runtime, kinematics, the FRI link, the emulator, the controllers.
foreach(dir runtime kinematics fri lwr_sim controllers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
