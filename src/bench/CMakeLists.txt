# The benchmark runner of `zmpc bench` (docs/bench.md), callable from C++ and Python.
target_sources(zmpc PRIVATE statistics.cpp sequence.cpp solvers.cpp runner.cpp bench.cpp
                            report.cpp)
# Where `zmpc bench` looks for its plotting script (after $ZMPC_BENCH_PLOT_SCRIPT and the
# executable's ../share/zmpc): the installed copy, then the source tree's.
set(zmpc_bench_plot_source "${PROJECT_SOURCE_DIR}/tools/plot_bench.py")
set(zmpc_bench_plot_install "${CMAKE_INSTALL_FULL_DATADIR}/zmpc/plot_bench.py")
set_source_files_properties(report.cpp TARGET_DIRECTORY zmpc PROPERTIES COMPILE_DEFINITIONS
  "ZMPC_BENCH_PLOT_SCRIPT_SOURCE=\"${zmpc_bench_plot_source}\";ZMPC_BENCH_PLOT_SCRIPT_INSTALL=\"${zmpc_bench_plot_install}\";ZMPC_BENCH_VERSION=\"${PROJECT_VERSION}\"")
install(PROGRAMS ${zmpc_bench_plot_source} DESTINATION ${CMAKE_INSTALL_DATADIR}/zmpc)
