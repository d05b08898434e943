zmpc_add_test(test_walking_scenario test_scenario.cpp)
zmpc_add_test(test_walking_plan test_plan.cpp)
zmpc_add_test(test_walking_preview test_preview.cpp)
zmpc_add_test(test_walking_closed_loop test_closed_loop.cpp)
# The closed-loop test walks every shipped example.
target_link_libraries(test_walking_closed_loop PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_walking_closed_loop PRIVATE
                           ZMPC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
# `zmpc walk` end to end, when the tool is built.
if(TARGET zmpc_cli)
  zmpc_add_test(test_walking_cli test_walk_cli.cpp)
  add_dependencies(test_walking_cli zmpc_cli)
  target_link_libraries(test_walking_cli PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(test_walking_cli PRIVATE
                             ZMPC_CLI="$<TARGET_FILE:zmpc_cli>"
                             ZMPC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                             ZMPC_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_walk.py")
endif()
zmpc_add_test(test_walking_no_allocation test_no_allocation.cpp)
target_link_libraries(test_walking_no_allocation PRIVATE zmpc_counting_new)
target_compile_definitions(test_walking_no_allocation PRIVATE
                           ZMPC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
# What the scenario reader accepts: one document, nesting, non-regular files, UTF-8.
zmpc_add_test(test_walking_scenario_input test_scenario_input.cpp)
