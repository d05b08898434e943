# Private helpers for the tests: random problems, dense references, running the CLI and
# reading its CSV outputs, a base scenario to edit.
add_library(zmpc_test_support STATIC random_problem.cpp dense_reference.cpp cli_run.cpp csv.cpp
            scenario_text.cpp)
target_include_directories(zmpc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zmpc_test_support PUBLIC zmpc::zmpc GTest::gtest PRIVATE zmpc_warnings)
target_compile_definitions(zmpc_test_support PRIVATE ZMPC_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
# The counting global operator new (counting_new.hpp): an object library, linked only into
# the allocation tests, since it replaces operator new for the whole executable.
add_library(zmpc_counting_new OBJECT counting_new.cpp)
target_include_directories(zmpc_counting_new PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zmpc_counting_new PRIVATE zmpc_warnings)
# The counting malloc (counting_malloc.hpp): likewise an object library, since it interposes
# malloc, calloc and realloc for the whole executable.
add_library(zmpc_counting_malloc OBJECT counting_malloc.cpp)
target_include_directories(zmpc_counting_malloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zmpc_counting_malloc PRIVATE zmpc_warnings)
