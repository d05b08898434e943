# The compiled library; each layer folder adds its own sources to the target.
add_library(zmpc)
add_library(zmpc::zmpc ALIAS zmpc)
target_include_directories(zmpc PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The library's internal headers (src/<layer>/*.hpp), as "layer/name.hpp".
target_include_directories(zmpc PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(zmpc PUBLIC Eigen3::Eigen PRIVATE zmpc_warnings
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:yaml-cpp>)
install(TARGETS zmpc_warnings EXPORT zmpcTargets)
if(ZMPC_NATIVE_ARCH AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # Public: Eigen's fixed-size members (in the public headers) take the instruction set's
  # alignment, so every translation unit that includes them must be compiled the same way.
  # No fused multiply-adds: the operations of the portable build, rounded alike (tests
  # compare the bits of results computed along two paths).
  target_compile_options(zmpc PUBLIC -march=native -ffp-contract=off)
endif()

add_subdirectory(model)
add_subdirectory(solvers)
add_subdirectory(io)
add_subdirectory(walking)
add_subdirectory(bench)
