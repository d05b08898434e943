# Private helpers for the tests: random problems, dense references.
add_library(zmpc_test_support STATIC random_problem.cpp dense_reference.cpp)
target_include_directories(zmpc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zmpc_test_support PUBLIC zmpc::zmpc GTest::gtest PRIVATE zmpc_warnings)
