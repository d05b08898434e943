include(GoogleTest)
# Each area owns its folder; a folder adds its tests with zmpc_add_test().
function(zmpc_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE zmpc::zmpc zmpc_test_support GTest::gtest_main zmpc_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(support)
foreach(area model solvers io walking cli bench robustness)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
