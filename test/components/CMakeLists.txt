# Sample components used by the runtime tests, the Python tests and the sample deployment.
add_library(safedoor_test_components STATIC test_components.cpp)
target_include_directories(safedoor_test_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safedoor_test_components PUBLIC safedoor_runtime)

# Counts heap allocations in the test binaries that link it (it interposes malloc: never in the module).
add_library(safedoor_heap_counter OBJECT heap_counter.cpp)
target_include_directories(safedoor_heap_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
