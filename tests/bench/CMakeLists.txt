# The runner of `zmpc bench` (docs/bench.md): statistics, sequences, agreement, bench.json.
zmpc_add_test(test_bench_statistics test_statistics.cpp)
zmpc_add_test(test_bench_sequence test_sequence.cpp)
zmpc_add_test(test_bench_runner test_runner.cpp)
zmpc_add_test(test_bench_json test_bench_json.cpp)
target_link_libraries(test_bench_json PRIVATE nlohmann_json::nlohmann_json)
# `zmpc bench --quick` end to end, when the tool is built: no timing assertion, only a
# generous TIMEOUT (it takes well under a minute on an idle 2-core machine).
if(TARGET zmpc_cli)
  add_executable(test_bench_cli test_bench_cli.cpp)
  target_link_libraries(test_bench_cli PRIVATE zmpc_test_support GTest::gtest_main
                        nlohmann_json::nlohmann_json zmpc_warnings)
  add_dependencies(test_bench_cli zmpc_cli)
  target_compile_definitions(test_bench_cli PRIVATE ZMPC_CLI="$<TARGET_FILE:zmpc_cli>"
                             ZMPC_BENCH_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_bench.py")
  gtest_discover_tests(test_bench_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
