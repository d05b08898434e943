# The walking pattern generator (docs/walking.md).
target_sources(zmpc PRIVATE plan.cpp height.cpp preview.cpp scenario.cpp simulation.cpp
                            report.cpp)
# Where `zmpc walk` looks for its plotting script (after $ZMPC_PLOT_SCRIPT and the
# executable's ../share/zmpc): the installed copy, then the source tree's.
set(zmpc_plot_script_source "${PROJECT_SOURCE_DIR}/tools/plot_walk.py")
set(zmpc_plot_script_install "${CMAKE_INSTALL_FULL_DATADIR}/zmpc/plot_walk.py")
set_source_files_properties(report.cpp TARGET_DIRECTORY zmpc PROPERTIES COMPILE_DEFINITIONS
  "ZMPC_PLOT_SCRIPT_SOURCE=\"${zmpc_plot_script_source}\";ZMPC_PLOT_SCRIPT_INSTALL=\"${zmpc_plot_script_install}\"")
install(PROGRAMS ${zmpc_plot_script_source} DESTINATION ${CMAKE_INSTALL_DATADIR}/zmpc)
