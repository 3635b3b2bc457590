# safedoor_samples: Counter and Adder, small components for the runtime's tests, the benches and the sample
# deployment (sample_counter.xml). register_all_components() offers them as the module safedoor_samples, whose
# types are registered only when a deployment Imports it.
add_library(safedoor_samples STATIC counter.cpp adder.cpp register.cpp)
target_include_directories(safedoor_samples PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_samples PUBLIC safedoor_runtime)
