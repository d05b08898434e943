#pragma once
// Running the zmpc executable from a test, and checking what it printed.

#include <filesystem>
#include <string>

namespace zmpc::test {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

/// The whole file (binary), "" if it cannot be read.
std::string slurp(const std::filesystem::path& path);

/// Runs `sh -c COMMAND` with its standard output and error captured into dir/stdout and
/// dir/stderr (created if missing); exit_code -1 when it did not exit normally.
CliRun run_shell(const std::string& command, const std::filesystem::path& dir);

/// A path for a test's files in the build tree's own scratch directory (test-tmp), so that
/// the tests of two build trees run at once never share a file (a shared /tmp name did).
std::filesystem::path temp_path(const std::string& name);

/// s is well-formed UTF-8 (RFC 3629), written independently of the library's escaping.
bool valid_utf8(const std::string& s);

}  // namespace zmpc::test
