# Counts heap allocations in the test and bench binaries that link it (it interposes malloc: never in the module).
add_library(safedoor_heap_counter OBJECT heap_counter.cpp)
target_include_directories(safedoor_heap_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
