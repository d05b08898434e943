# Robustness (issue 7, docs/robustness.md): bad input at every boundary, extreme but valid
# data, the fuzz corpus replayed, and the soak test in its fast form.
zmpc_add_test(test_robustness_bad_input test_bad_input.cpp)
zmpc_add_test(test_robustness_bad_files test_bad_files.cpp)
target_compile_definitions(test_robustness_bad_files PRIVATE
                           ZMPC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
zmpc_add_test(test_robustness_extreme test_extreme.cpp)

# The libFuzzer targets without libFuzzer: their corpus (seeds and minimised crashes).
set(fuzz ${PROJECT_SOURCE_DIR}/fuzz)
zmpc_add_test(test_robustness_fuzz_corpus test_fuzz_corpus.cpp ${fuzz}/fuzz_support.cpp
              ${fuzz}/problem_json_fuzz.cpp ${fuzz}/scenario_fuzz.cpp ${fuzz}/solvers_fuzz.cpp)
target_include_directories(test_robustness_fuzz_corpus PRIVATE ${fuzz})
target_compile_definitions(test_robustness_fuzz_corpus PRIVATE ZMPC_FUZZ_NO_ENTRY
                           ZMPC_FUZZ_CORPUS="${fuzz}/corpus")

# A separate executable: it replaces the global operator new to count allocations.
zmpc_add_test(test_robustness_soak test_soak.cpp)
target_link_libraries(test_robustness_soak PRIVATE zmpc_counting_new)

# The command line: exit codes, one-line errors, no output left behind after a failure.
if(TARGET zmpc_cli)
  set(check sh ${PROJECT_SOURCE_DIR}/tests/cli/check_cli.sh)
  set(zmpc $<TARGET_FILE:zmpc_cli>)
  set(good ${PROJECT_SOURCE_DIR}/tests/cli/data/good.json)
  set(out ${CMAKE_CURRENT_BINARY_DIR})
  file(MAKE_DIRECTORY ${out}/a_directory)
  add_test(NAME robustness.cli.solve_dev_zero
           COMMAND ${check} --exit 2 --output ${out}/dev_zero.json
                   --stderr [[^zmpc: /dev/zero: larger than the limit of 67108864 bytes$]]
                   -- ${zmpc} solve /dev/zero -o ${out}/dev_zero.json)
  add_test(NAME robustness.cli.solve_output_in_missing_dir
           COMMAND ${check} --exit 2 --output ${out}/no_such_dir/x.json
                   --stderr [[^zmpc: .*/no_such_dir/x\.json: cannot write: ]]
                   -- ${zmpc} solve ${good} -o ${out}/no_such_dir/x.json)
  add_test(NAME robustness.cli.solve_output_is_a_directory
           COMMAND ${check} --exit 2 --stderr [[^zmpc: .*a_directory: cannot write: ]]
                   -- ${zmpc} solve ${good} -o ${out}/a_directory)
  add_test(NAME robustness.cli.max_iterations_zero
           COMMAND ${check} --exit 2 --stderr [[^zmpc: --max-iterations: ]]
                   -- ${zmpc} solve --max-iterations 0 ${good})
  add_test(NAME robustness.cli.max_iterations_not_a_number
           COMMAND ${check} --exit 2 --stderr [[^zmpc: --max-iterations: ]]
                   -- ${zmpc} solve --max-iterations many ${good})
  add_test(NAME robustness.cli.walk_dev_zero
           COMMAND ${check} --exit 2 --stderr [[^zmpc: /dev/zero: ]]
                   -- ${zmpc} walk /dev/zero --out ${out}/walk_dev_zero --no-plots)
  add_test(NAME robustness.cli.walk_json_as_scenario
           COMMAND ${check} --exit 2 --stderr [[^zmpc: .*good\.json:[0-9]+: ]]
                   -- ${zmpc} walk ${good} --out ${out}/walk_json --no-plots)
  file(WRITE ${out}/a_file "not a directory\n")
  add_test(NAME robustness.cli.walk_out_is_a_file
           COMMAND ${check} --exit 2 --stderr [[^zmpc: .*a_file]]
                   -- ${zmpc} walk ${PROJECT_SOURCE_DIR}/examples/straight.yaml
                      --out ${out}/a_file --no-plots)
endif()
