#pragma once
// The subcommands of `zmpc`. Each one lives in its own file and registers itself on the app
// with an add_*_command() function that main.cpp calls; its callback does the work.
//
// Exit codes (docs/io.md): a command that returns normally exits with kExitSuccess. To end
// otherwise it throws: CommandFailure for a chosen code, any other std::exception (e.g. the
// std::invalid_argument of a bad input file) for kExitBadInput. main() prints the message as
// one line on stderr, prefixed by "zmpc: ".

#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace zmpc::cli {

inline constexpr int kExitSuccess = 0;   ///< done (solve: status solved)
inline constexpr int kExitUnsolved = 1;  ///< the solver ran but did not reach status solved
inline constexpr int kExitBadInput = 2;  ///< bad input or usage, unreadable/unwritable file

class CommandFailure : public std::runtime_error {
 public:
  CommandFailure(int exit_code, const std::string& message)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// `message` as it goes to stderr: line breaks and tabs as spaces, other control characters
/// and every byte that is not part of a well-formed UTF-8 sequence as \xNN, so that the
/// line is one line of valid UTF-8 (file names come from the user, values from the input).
std::string printable_message(const std::string& message);

/// `zmpc solve [FILE|-] [--solver as|ip|dense] [--mode exact|approximate] [-o FILE]`
void add_solve_command(CLI::App& app);
/// `zmpc walk SCENARIO.yaml --out DIR [--no-plots]` (docs/walking.md); exit 3 if it fell
void add_walk_command(CLI::App& app);
/// `zmpc bench [--quick] [--out DIR] [--repeat R]` (docs/bench.md)
void add_bench_command(CLI::App& app);
// Further commands add one declaration here and one call in main.cpp.

}  // namespace zmpc::cli
