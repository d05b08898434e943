zmpc_add_test(test_walking_scenario test_scenario.cpp)
zmpc_add_test(test_walking_plan test_plan.cpp)
zmpc_add_test(test_walking_preview test_preview.cpp)
zmpc_add_test(test_walking_closed_loop test_closed_loop.cpp csv.cpp)
# The closed-loop test walks every shipped example.
target_compile_definitions(test_walking_closed_loop PRIVATE
                           ZMPC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
