# One folder a layer: the runtime, kinematics, the datagram links, the FRI link, the fault proxy, the
# emulator, the controllers, the supervisor, the video. samples/ holds test equipment (Counter, Adder),
# offered like the fault proxy as a module that only a deployment's Import registers.
foreach(dir runtime kinematics net fri fault_proxy lwr_sim controllers diagnostics video samples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Everything registered in the factory: what the Python module and the deployer offer.
add_library(safedoor_all_components STATIC register_all.cpp)
target_include_directories(safedoor_all_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safedoor_all_components PUBLIC safedoor_runtime)
foreach(lib fri:FRI fault_proxy:FAULT_PROXY controllers:CONTROLLERS lwr_sim:LWR_SIM diagnostics:DIAGNOSTICS video:VIDEO
            samples:SAMPLES)
  string(REPLACE ":" ";" pair ${lib})
  list(GET pair 0 target)
  list(GET pair 1 flag)
  if(TARGET safedoor_${target} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${target}/register.hpp)
    target_link_libraries(safedoor_all_components PUBLIC safedoor_${target})
    target_compile_definitions(safedoor_all_components PRIVATE SAFEDOOR_HAS_${flag})
  endif()
endforeach()
