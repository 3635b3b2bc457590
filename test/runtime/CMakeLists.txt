safedoor_add_gtest(test_runtime
  SOURCES test_lifecycle.cpp test_ports.cpp test_properties_operations.cpp test_activities.cpp
  LIBS safedoor_samples)
safedoor_add_gtest(test_deployer SOURCES test_deployer.cpp LIBS safedoor_samples)
# Counts heap allocations (test/components/heap_counter.hpp).
safedoor_add_gtest(test_no_allocation SOURCES test_no_allocation.cpp LIBS safedoor_samples safedoor_heap_counter)
