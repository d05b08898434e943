# The compiled library; each layer folder adds its own sources to the target.
add_library(zmpc)
add_library(zmpc::zmpc ALIAS zmpc)
target_include_directories(zmpc PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(zmpc PUBLIC Eigen3::Eigen PRIVATE zmpc_warnings
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:yaml-cpp>)
install(TARGETS zmpc_warnings EXPORT zmpcTargets)

add_subdirectory(model)
add_subdirectory(solvers)
add_subdirectory(io)
add_subdirectory(walking)
add_subdirectory(bench)
