cmake_minimum_required(VERSION 3.25)
project(zmpc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Sparse MPC walking motion generation (Dimitrov, Sherikov, Wieber 2011)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ZMPC_BUILD_TESTS "Build the unit and integration tests" ON)
option(ZMPC_BUILD_APPS "Build the zmpc command-line tool" ON)
option(ZMPC_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" OFF)
option(ZMPC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(ZMPC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ZMPC_BUILD_PYTHON "Build the Python bindings (python/) when Python and pybind11 are found" ON)
option(ZMPC_NATIVE_ARCH "Compile for the building machine's CPU (-march=native): faster, not portable" OFF)

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)

# Warnings for the project's own targets.
add_library(zmpc_warnings INTERFACE)
target_compile_options(zmpc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${ZMPC_WARNINGS_AS_ERRORS}>:-Werror>)
if(ZMPC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
if(ZMPC_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/zmpc)
endif()
if(ZMPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ZMPC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
if(ZMPC_BUILD_PYTHON)
  # Debian's interpreter by default (-DPython_EXECUTABLE=... to use another one).
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings")
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development)
  if(Python_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "zmpc: Python bindings skipped (Python 3 with its headers and pybind11 are "
                   "needed: python3-dev, pybind11-dev)")
  endif()
endif()

# Installable, exported package: find_package(zmpc) gives zmpc::zmpc.
include(CMakePackageConfigHelpers)
install(TARGETS zmpc EXPORT zmpcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/zmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT zmpcTargets NAMESPACE zmpc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/zmpc)
configure_package_config_file(cmake/zmpcConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/zmpcConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/zmpc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/zmpcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/zmpcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/zmpcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/zmpc)
