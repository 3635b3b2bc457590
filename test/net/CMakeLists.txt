# The datagram links: the UDP socket, and the in-process link (loopback UDP's behaviour without the kernel),
# carrying FRI datagrams.
safedoor_add_gtest(test_net
  SOURCES test_udp_socket.cpp test_in_process_link.cpp
  LIBS safedoor_net safedoor_fri_codec safedoor_heap_counter)
