// The fuzz targets (fuzz/*_fuzz.cpp) without libFuzzer: every committed seed and every
// minimised crash (fuzz/corpus/<target>/) is replayed through the same checks on every
// CTest run, and the solver target also runs on seeded random bytes. A failed check
// aborts the test with a one-line reason (fuzz/fuzz_support.hpp).

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz_support.hpp"

namespace zmpc::fuzz {
namespace {

namespace fs = std::filesystem;
using Target = int (*)(const std::uint8_t*, std::size_t);

int replay_dir(const fs::path& dir, Target target) {
  EXPECT_TRUE(fs::is_directory(dir)) << dir;
  if (!fs::is_directory(dir)) return 0;
  int files = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in),
                                  std::istreambuf_iterator<char>()};
    SCOPED_TRACE(e.path().string());
    std::fprintf(stderr, "replaying %s\n", e.path().c_str());
    target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++files;
  }
  return files;
}

int replay(const char* name, Target target) {
  return replay_dir(fs::path(ZMPC_FUZZ_CORPUS) / name, target);
}

TEST(FuzzCorpus, ProblemJson) { EXPECT_GE(replay("problem_json", problem_json), 5); }
TEST(FuzzCorpus, Scenario) { EXPECT_GE(replay("scenario", scenario), 5); }
TEST(FuzzCorpus, Solvers) { EXPECT_GE(replay("solvers", solvers), 5); }

// The reproducers of the fixed findings of the solvers target (fuzz/regressions/solvers/:
// the dense solver's unchecked "solved", the interior point's iteration_limit points off the
// dynamics and, warm started from garbage, off the bounds), replayed strictly (no
// kKnownFindings allowance): aborts at the first one that fails again.
TEST(FuzzCorpus, KnownFindingsAreFixed) {
  setenv("ZMPC_FUZZ_STRICT", "1", 1);
  EXPECT_GE(replay_dir(fs::path(ZMPC_FUZZ_CORPUS) / ".." / "regressions" / "solvers", solvers),
            3);
  unsetenv("ZMPC_FUZZ_STRICT");
}

// Seeded random bytes through the solver target: every input decodes into a problem.
TEST(FuzzCorpus, SolversOnRandomBytes) {
  std::mt19937_64 rng(2011);
  std::vector<std::uint8_t> bytes;
  for (int trial = 0; trial < 300; ++trial) {
    bytes.resize(1 + rng() % 1500);
    for (std::uint8_t& b : bytes) b = static_cast<std::uint8_t>(rng());
    solvers(bytes.data(), bytes.size());
  }
}

}  // namespace
}  // namespace zmpc::fuzz
