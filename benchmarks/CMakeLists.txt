# Opt-in (ZMPC_BUILD_BENCHMARKS=ON) Google Benchmark microbenchmarks, seeded.
add_executable(zmpc_benchmarks bench_active_set.cpp walk_sequence.cpp)
target_link_libraries(zmpc_benchmarks PRIVATE zmpc::zmpc benchmark::benchmark_main zmpc_warnings)
target_include_directories(zmpc_benchmarks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
