# The FRI 1.0 wire layer: datagram codec, link statistics and FRI state logic.
# Pure C++ and Eigen, shared by the FRI component (remote side) and the emulator (KRC side).
add_library(safedoor_fri_codec STATIC
  fri_codec.cpp
  link_quality.cpp
  krc_state_machine.cpp
)
target_include_directories(safedoor_fri_codec PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_fri_codec PUBLIC Eigen3::Eigen)

# The remote side: FRIComponent (one datagram answered per measurement) over a datagram link (net/), and
# the peer lock both ends of the link apply (the emulator reuses it for the KRC side).
add_library(safedoor_fri STATIC
  peer_lock.cpp
  fri_component.cpp
)
target_link_libraries(safedoor_fri PUBLIC safedoor_fri_codec safedoor_net safedoor_runtime)
