# Opt-in (ZMPC_BUILD_BENCHMARKS=ON) Google Benchmark microbenchmarks, seeded (the QPs come from
# the deterministic walks of zmpc/bench/sequence.hpp). The side-by-side comparison of the
# paper is `zmpc bench` (docs/bench.md); these track regressions of single kernels.
add_executable(zmpc_benchmarks bench_kernels.cpp bench_solvers.cpp)
target_link_libraries(zmpc_benchmarks PRIVATE zmpc::zmpc benchmark::benchmark_main zmpc_warnings)
