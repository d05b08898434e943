# The zmpc command-line tool. The target is zmpc_cli (zmpc is the library); the executable
# is named zmpc. Each subcommand lives in its own file and registers itself (commands.hpp).
add_executable(zmpc_cli main.cpp solve_command.cpp walk_command.cpp bench_command.cpp)
set_target_properties(zmpc_cli PROPERTIES OUTPUT_NAME zmpc)
target_compile_definitions(zmpc_cli PRIVATE ZMPC_VERSION="${PROJECT_VERSION}")
target_link_libraries(zmpc_cli PRIVATE zmpc::zmpc CLI11::CLI11 zmpc_warnings)
install(TARGETS zmpc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
