# Benchmarks (bench/README.md): they print their figures; no test asserts a timing.
# bench/run_all.sh runs them all and writes docs/benchmarks.md.
function(safedoor_add_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE SAFEDOOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

safedoor_add_bench(bench_scaling safedoor_runtime safedoor_samples)
if(TARGET safedoor_fri AND TARGET safedoor_controllers)
  safedoor_add_bench(bench_controller_cycle safedoor_all_components safedoor_heap_counter)
endif()
if(TARGET safedoor_lwr_sim)
  safedoor_add_bench(bench_bare_mujoco safedoor_lwr_sim safedoor_runtime)
endif()
safedoor_add_bench(bench_wakeup Threads::Threads)
