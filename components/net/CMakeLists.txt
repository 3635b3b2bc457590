# safedoor_net: datagram links, a UDP socket (the kernel) or an in-process queue (lockstep runs with every
# end in one process), chosen by name.
add_library(safedoor_net STATIC
  udp_socket.cpp
  datagram_link.cpp
  in_process_link.cpp)
target_include_directories(safedoor_net PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_net PUBLIC safedoor_runtime)
