# safedoor_fault_proxy: UdpFaultProxy, a bad network between the KRC and the remote for fault-injection runs
# (deployment/door_sim_faults.xml). It forwards FRI datagrams over two datagram links and never decodes them.
add_library(safedoor_fault_proxy STATIC udp_fault_proxy.cpp)
target_include_directories(safedoor_fault_proxy PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_fault_proxy PUBLIC safedoor_net safedoor_fri_codec safedoor_runtime)
