# The Python bindings (docs/python.md): the extension module zmpc._zmpc and the package zmpc,
# assembled in ${CMAKE_CURRENT_BINARY_DIR}/zmpc so that the build tree imports with
#   PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} /usr/bin/python3 -c "import zmpc"
# The top-level CMakeLists.txt adds this folder when Python and pybind11 are found.

set(ZMPC_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/zmpc)
set(ZMPC_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the zmpc package, relative to the prefix")

# Optional parts of the library, bound when the library builds them.
get_target_property(_zmpc_library_sources zmpc SOURCES)
set(ZMPC_PYTHON_HAVE_INTERIOR_POINT 0)
if(_zmpc_library_sources MATCHES "interior_point\\.cpp")
  set(ZMPC_PYTHON_HAVE_INTERIOR_POINT 1)
endif()
set(ZMPC_PYTHON_HAVE_BENCH 0)
if(_zmpc_library_sources MATCHES "bench/runner\\.cpp")
  set(ZMPC_PYTHON_HAVE_BENCH 1)
endif()

set(_zmpc_python_sources src/module.cpp src/model.cpp src/solvers.cpp src/io.cpp
    src/walking.cpp)
if(ZMPC_PYTHON_HAVE_INTERIOR_POINT)
  list(APPEND _zmpc_python_sources src/interior_point.cpp)
endif()
if(ZMPC_PYTHON_HAVE_BENCH)
  list(APPEND _zmpc_python_sources src/bench.cpp)
endif()
pybind11_add_module(zmpc_python MODULE ${_zmpc_python_sources})
set_target_properties(zmpc_python PROPERTIES OUTPUT_NAME _zmpc
                      LIBRARY_OUTPUT_DIRECTORY ${ZMPC_PYTHON_PACKAGE_DIR})
target_compile_definitions(zmpc_python PRIVATE ZMPC_VERSION="${PROJECT_VERSION}"
                           ZMPC_PYTHON_HAVE_INTERIOR_POINT=${ZMPC_PYTHON_HAVE_INTERIOR_POINT}
                           ZMPC_PYTHON_HAVE_BENCH=${ZMPC_PYTHON_HAVE_BENCH})
target_link_libraries(zmpc_python PRIVATE zmpc::zmpc zmpc_warnings)

# The pure-Python part of the package, copied next to the extension.
set(_zmpc_python_files __init__.py walking.py bench.py)
set(_zmpc_python_copies)
foreach(file IN LISTS _zmpc_python_files)
  add_custom_command(OUTPUT ${ZMPC_PYTHON_PACKAGE_DIR}/${file}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             ${CMAKE_CURRENT_SOURCE_DIR}/zmpc/${file}
                             ${ZMPC_PYTHON_PACKAGE_DIR}/${file}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/zmpc/${file}
                     COMMENT "zmpc python package: ${file}")
  list(APPEND _zmpc_python_copies ${ZMPC_PYTHON_PACKAGE_DIR}/${file})
endforeach()
add_custom_target(zmpc_python_package ALL DEPENDS ${_zmpc_python_copies})
add_dependencies(zmpc_python zmpc_python_package)

install(TARGETS zmpc_python LIBRARY DESTINATION ${ZMPC_PYTHON_INSTALL_DIR}/zmpc)
list(TRANSFORM _zmpc_python_files PREPEND zmpc/)
install(FILES ${_zmpc_python_files} DESTINATION ${ZMPC_PYTHON_INSTALL_DIR}/zmpc)

if(ZMPC_BUILD_TESTS)
  # No bytecode or pytest cache in the source tree; matplotlib without a display.
  set(_zmpc_python_env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} PYTHONDONTWRITEBYTECODE=1
      MPLBACKEND=Agg ZMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR})
  if(TARGET zmpc_cli)
    list(APPEND _zmpc_python_env ZMPC_CLI=$<TARGET_FILE:zmpc_cli>)
  endif()
  if(ZMPC_SANITIZE)
    # The module carries AddressSanitizer: its runtime must be loaded before Python starts,
    # with libstdc++ (else ASan's __cxa_throw interceptor finds no real __cxa_throw), and
    # what CPython itself keeps allocated at exit is not a leak of ours.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _zmpc_asan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                    OUTPUT_VARIABLE _zmpc_libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _zmpc_python_env LD_PRELOAD=${_zmpc_asan}:${_zmpc_libstdcxx}
         ASAN_OPTIONS=detect_leaks=0)
  endif()
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  add_test(NAME python.example.walk_and_plot
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/walk_and_plot.py
                   ${PROJECT_SOURCE_DIR}/examples/straight.yaml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/examples/straight.png)
  add_test(NAME python.example.compare_solvers
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/compare_solvers.py
                   --repeat 3)
  set_tests_properties(python.pytest python.example.walk_and_plot
                       python.example.compare_solvers
                       PROPERTIES ENVIRONMENT "${_zmpc_python_env}")
endif()
