// zmpc: the command-line tool. The subcommands register themselves (commands.hpp).

#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "zmpc/io/text.hpp"

namespace zmpc::cli {

std::string printable_message(const std::string& message) {
  std::string line = message;  // line breaks and tabs as spaces, then every byte escaped
  for (char& c : line)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return printable_text(line);
}

}  // namespace zmpc::cli

namespace {

/// One line on stderr, whatever the message holds.
void report(const std::string& message) {
  std::fprintf(stderr, "zmpc: %s\n", zmpc::cli::printable_message(message).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = zmpc::cli;
  CLI::App app{"Sparse MPC walking motion generation (Dimitrov, Sherikov, Wieber 2011).",
               "zmpc"};
  app.set_version_flag("--version", std::string("zmpc ") + ZMPC_VERSION);
  app.require_subcommand(1);
  cli::add_solve_command(app);
  cli::add_walk_command(app);
  cli::add_bench_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end here with exit code 0; usage errors get one line.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    report(std::string(e.what()) + " (see zmpc --help)");
    return cli::kExitBadInput;
  } catch (const cli::CommandFailure& e) {
    report(e.what());
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    report("out of memory");
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    report(e.what());
    return cli::kExitBadInput;
  }
  return cli::kExitSuccess;
}
