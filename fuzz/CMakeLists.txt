# The libFuzzer targets: a project of their own, built with clang by tools/fuzz.sh, that
# compiles the zmpc library with coverage instrumentation and ASan/UBSan.
# docs/robustness.md, Sec. 3.
cmake_minimum_required(VERSION 3.25)
project(zmpc_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# Only the library.
set(ZMPC_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(ZMPC_BUILD_APPS OFF CACHE BOOL "" FORCE)
set(ZMPC_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
set(ZMPC_BUILD_PYTHON OFF CACHE BOOL "" FORCE)
set(ZMPC_SANITIZE OFF CACHE BOOL "" FORCE)  # the flags below instead

set(ZMPC_FUZZ_OPT -O2 CACHE STRING "Optimisation flags of the fuzz build")
# Everything compiled here is instrumented: the library (nlohmann-json is header-only, so
# the JSON parser is too); yaml-cpp is Debian's shared library, sanitized only at its
# interface. UBSan findings abort instead of printing and going on. Build type Debug (set by
# tools/fuzz.sh) with -O2: Eigen's assertions (index and size checks) stay on.
add_compile_options(${ZMPC_FUZZ_OPT} -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=address,undefined)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. zmpc EXCLUDE_FROM_ALL)

# The numerical kernels without comparison tracing (trace-cmp): it guides the fuzzer through
# parsers, but in the solvers it only costs (half the run time); edge coverage stays.
get_target_property(zmpc_sources zmpc SOURCES)
list(FILTER zmpc_sources INCLUDE REGEX "(solvers|model)/[a-z_]+\\.cpp$")
set_source_files_properties(${zmpc_sources} TARGET_DIRECTORY zmpc PROPERTIES
                            COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)

foreach(target problem_json scenario solvers)
  add_executable(fuzz_${target} ${target}_fuzz.cpp fuzz_support.cpp)
  target_link_libraries(fuzz_${target} PRIVATE zmpc::zmpc)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# Triage tool (no libFuzzer): the problem a solvers input decodes to, as JSON.
add_executable(solver_input_to_json solver_input_to_json.cpp solvers_fuzz.cpp fuzz_support.cpp)
target_compile_definitions(solver_input_to_json PRIVATE ZMPC_FUZZ_NO_ENTRY)
target_link_libraries(solver_input_to_json PRIVATE zmpc::zmpc)
