# Tests of the zmpc command-line tool: each runs the executable through check_cli.sh, which
# checks the exit code, that stderr is one line naming the file and the field, and that no
# output file is left behind after a failure.
if(NOT TARGET zmpc_cli)
  return()
endif()

set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(problems ${PROJECT_SOURCE_DIR}/examples/problems)
set(out ${CMAKE_CURRENT_BINARY_DIR})
set(check sh ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh)
set(zmpc $<TARGET_FILE:zmpc_cli>)

# zmpc_cli_test(NAME EXIT STDERR_REGEX ARGS...): zmpc ARGS... -o NAME.out.json must exit with
# EXIT and print one line matching STDERR_REGEX ("" for none). OUTPUT_REGEX, if set, must match
# the output file.
function(zmpc_cli_test name exit_code stderr)
  set(output ${out}/${name}.out.json)
  set(expect --exit ${exit_code} --output ${output})
  if(DEFINED OUTPUT_REGEX)
    list(APPEND expect --output-regex ${OUTPUT_REGEX})
  endif()
  if(NOT stderr STREQUAL "")
    list(APPEND expect --stderr ${stderr})
  endif()
  add_test(NAME cli.${name} COMMAND ${check} ${expect} -- ${zmpc} ${ARGN} -o ${output})
endfunction()

# Bad input: exit 2, one line "zmpc: FILE: FIELD ...".
zmpc_cli_test(negative_T 2 [[^zmpc: .*/negative_T\.json: preview\[2\]\.T = -0\.01]]
              solve ${data}/negative_T.json)
zmpc_cli_test(overflow 2 [[^zmpc: .*/overflow\.json: preview\[1\]\.T = 1e999: must be finite]]
              solve ${data}/overflow.json)
zmpc_cli_test(zero_h 2 [[^zmpc: .*/zero_h\.json: preview\[0\]\.h = 0: ]]
              solve ${data}/zero_h.json)
zmpc_cli_test(zero_h0 2 [[^zmpc: .*/zero_h0\.json: initial_state\.h = 0: ]]
              solve ${data}/zero_h0.json)
zmpc_cli_test(b1_zero 2 [[^zmpc: .*/b1_zero\.json: preview\[3\]\.T = 0\.0625: T\^3/6 - h\*T]]
              solve ${data}/b1_zero.json)
zmpc_cli_test(min_above_max 2 [[^zmpc: .*/min_above_max\.json: preview\[1\]\.zmp_min\.y = 0\.25: ]]
              solve ${data}/min_above_max.json)
zmpc_cli_test(empty_preview 2 [[^zmpc: .*/empty_preview\.json: preview\.size = 0: ]]
              solve ${data}/empty_preview.json)
zmpc_cli_test(short_vector 2
              [[^zmpc: .*/short_vector\.json: preview\[4\]\.zmp_ref: expected an array of 2 numbers, got an array of 1 element$]]
              solve ${data}/short_vector.json)
zmpc_cli_test(missing_key 2 [[^zmpc: .*/missing_key\.json: weights\.jerk: required key is missing$]]
              solve ${data}/missing_key.json)
zmpc_cli_test(unknown_key 2 [[^zmpc: .*/unknown_key\.json: weights\.jrek: unknown key]]
              solve ${data}/unknown_key.json)
zmpc_cli_test(wrong_type 2
              [[^zmpc: .*/wrong_type\.json: preview\[3\]\.zmp_min: expected an array of 2 numbers.*, got "abc"$]]
              solve ${data}/wrong_type.json)
zmpc_cli_test(truncated 2 [[^zmpc: .*/truncated\.json: invalid JSON at line 6, column 123 \(near preview\[1\]\.zmp_max\.x\): syntax error]]
              solve ${data}/truncated.json)
zmpc_cli_test(not_json 2 [[^zmpc: .*/not_json\.json: invalid JSON at line 1, column 1: ]]
              solve ${data}/not_json.json)
zmpc_cli_test(empty_file 2 [[^zmpc: .*/empty\.json: invalid JSON: the input is empty$]]
              solve ${data}/empty.json)
zmpc_cli_test(missing_file 2 [[^zmpc: .*/no_such_file\.json: cannot open: No such file or directory$]]
              solve ${data}/no_such_file.json)
zmpc_cli_test(directory 2 [[^zmpc: .*/data: cannot read: Is a directory$]] solve ${data})
# Bad usage: exit 2, one line.
zmpc_cli_test(mode_unknown_ip 2 [[^zmpc: --mode exact: unknown mode of --solver ip \(available: primal-dual, barrier\)$]]
              solve --solver ip --mode exact ${data}/good.json)
zmpc_cli_test(solver_unknown 2 [[^zmpc: --solver qp: unknown solver \(available: as, [^)]*dense[^)]*\)$]]
              solve --solver qp ${data}/good.json)
zmpc_cli_test(mode_unknown 2 [[^zmpc: --mode fast: unknown mode of --solver as \(available: exact, approximate\)$]]
              solve --mode fast ${data}/good.json)
zmpc_cli_test(no_guess_ip 2 [[^zmpc: --no-guess: --solver ip has no cold-start guess$]]
              solve --solver ip --no-guess ${data}/good.json)
zmpc_cli_test(unknown_option 2 [[^zmpc: .*--frobnicate]] solve --frobnicate ${data}/good.json)
add_test(NAME cli.no_command COMMAND ${check} --exit 2 --stderr [[^zmpc: A subcommand is required]]
         -- ${zmpc})
# A solve that stops at its iteration limit: the solution is written, exit 1.
set(OUTPUT_REGEX [["status": "iteration_limit",]])
zmpc_cli_test(iteration_limit 1
              [[^zmpc: .*/straight_walk\.json: solver as ended with status iteration_limit]]
              solve --max-iterations 2 ${problems}/straight_walk.json)
unset(OUTPUT_REGEX)
# Good problems: exit 0, nothing on stderr, then the solution is checked against the problem.
zmpc_cli_test(good 0 "" solve ${data}/good.json)
zmpc_cli_test(com_form 0 "" solve ${data}/com_form.json)
zmpc_cli_test(straight_walk 0 "" solve ${problems}/straight_walk.json)
zmpc_cli_test(straight_walk_approximate 0 "" solve --mode approximate
              ${problems}/straight_walk.json)
zmpc_cli_test(turning_walk 0 "" solve --compact ${problems}/turning_walk.json)
zmpc_cli_test(turning_walk_no_guess 0 "" solve --no-guess ${problems}/turning_walk.json)
zmpc_cli_test(straight_walk_dense 0 "" solve --solver dense ${problems}/straight_walk.json)
zmpc_cli_test(straight_walk_ip 0 "" solve --solver ip ${problems}/straight_walk.json)
zmpc_cli_test(turning_walk_ip_barrier 0 "" solve --solver ip --mode barrier
              ${problems}/turning_walk.json)
# Footstep variables (Sec. IV-C): every solver takes them.
zmpc_cli_test(footsteps 0 "" solve ${problems}/footsteps.json)
zmpc_cli_test(footsteps_dense 0 "" solve --solver dense ${problems}/footsteps.json)
zmpc_cli_test(footsteps_ip 0 "" solve --solver ip ${problems}/footsteps.json)
add_test(NAME cli.version COMMAND ${check} --exit 0 --stdout "^zmpc ${PROJECT_VERSION}$"
         -- ${zmpc} --version)
add_test(NAME cli.stdin COMMAND ${check} --exit 0 --stdin ${data}/good.json
         --stdout [["status": "solved"]] -- ${zmpc} solve -)
add_test(NAME cli.stdin_bad COMMAND ${check} --exit 2 --stdin ${data}/negative_T.json
         --stderr [[^zmpc: <stdin>: preview\[2\]\.T = -0\.01]] -- ${zmpc} solve)

add_executable(check_solution check_solution.cpp)
target_link_libraries(check_solution PRIVATE zmpc::zmpc nlohmann_json::nlohmann_json
                      zmpc_warnings)
foreach(case good:${data}/good.json com_form:${data}/com_form.json
        straight_walk:${problems}/straight_walk.json turning_walk:${problems}/turning_walk.json
        turning_walk_no_guess:${problems}/turning_walk.json
        straight_walk_approximate:${problems}/straight_walk.json
        straight_walk_dense:${problems}/straight_walk.json
        straight_walk_ip:${problems}/straight_walk.json
        turning_walk_ip_barrier:${problems}/turning_walk.json
        footsteps:${problems}/footsteps.json footsteps_dense:${problems}/footsteps.json
        footsteps_ip:${problems}/footsteps.json)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 name)
  list(GET parts 1 problem)
  set(flags)
  if(name MATCHES "approximate")
    set(flags --approximate)
  endif()
  set_tests_properties(cli.${name} PROPERTIES FIXTURES_SETUP cli_${name})
  add_test(NAME cli.${name}.check
           COMMAND check_solution ${problem} ${out}/${name}.out.json ${flags})
  set_tests_properties(cli.${name}.check PROPERTIES FIXTURES_REQUIRED cli_${name})
endforeach()

# The edges of input and output (-o onto links and FIFOs, stdin, UTF-8, one stderr line).
zmpc_add_test(test_cli_edges test_cli_edges.cpp)
add_dependencies(test_cli_edges zmpc_cli)
target_compile_definitions(test_cli_edges PRIVATE
                           ZMPC_CLI="$<TARGET_FILE:zmpc_cli>"
                           ZMPC_CLI_DATA="${data}"
                           ZMPC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
