# UdpFaultProxy (fault injection) between a fake KRC and a fake remote.
safedoor_add_gtest(test_udp_fault_proxy SOURCES test_udp_fault_proxy.cpp
  LIBS safedoor_fault_proxy safedoor_fri_codec safedoor_heap_counter)
