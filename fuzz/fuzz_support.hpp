#pragma once
// Shared by the libFuzzer targets (fuzz/*_fuzz.cpp) and their corpus replay test
// (tests/robustness/test_fuzz_corpus.cpp): a reader that turns fuzz bytes into numbers, and
// the property checks. A failed check prints one line and aborts, so that libFuzzer keeps
// the input as a crash and a replay under CTest fails. docs/robustness.md, Sec. 3.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "zmpc/model/kkt.hpp"
#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc::fuzz {

/// The fuzz targets, callable without libFuzzer (the replay test links all three).
int problem_json(const std::uint8_t* data, std::size_t size);
int scenario(const std::uint8_t* data, std::size_t size);
int solvers(const std::uint8_t* data, std::size_t size);
/// The problem that the solvers target decodes from an input (fuzz/solver_input_to_json).
Problem solver_problem(const std::uint8_t* data, std::size_t size);

[[noreturn]] inline void fail(const char* target, const char* what, double value = 0.0) {
  std::fprintf(stderr, "zmpc fuzz %s: %s (%.17g)\n", target, what, value);
  std::fflush(stderr);
  std::abort();
}

/// Findings reported to the owners of the code and not fixed yet (docs/robustness.md,
/// Sec. 3), each with its minimised reproducer in fuzz/regressions/<target>/: a failed
/// check that matches one (target prefix and check text) is printed once and does not
/// abort, so that fuzzing goes on looking for new ones. ZMPC_FUZZ_STRICT=1 (the
/// regression replay) makes them abort again. Delete an entry once its fix has landed.
struct KnownFinding {
  const char* target;  ///< prefix of the target name
  const char* what;    ///< the check's text
};
inline constexpr KnownFinding kKnownFindings[] = {
    // Fixed, their reproducers kept in fuzz/regressions/solvers/ and replayed strictly by
    // FuzzCorpus.KnownFindingsAreFixed: the dense solver's unchecked "solved" (3a34a33), the
    // interior point's iteration_limit point off the dynamics (77bfbf8) and, after a warm
    // start from a garbage guess, outside the bounds by 4.6e18 m (session 3). Also fixed:
    // the scenario reader's messages of more than one line (control characters are
    // escaped now, session 3).
    // None open: a placeholder that matches no target (an array cannot be empty).
    {"(none)", ""},
};

inline bool is_known(const char* target, const char* what) {
  if (std::getenv("ZMPC_FUZZ_STRICT") != nullptr) return false;
  for (const KnownFinding& k : kKnownFindings)
    if (std::strncmp(target, k.target, std::strlen(k.target)) == 0 &&
        std::strcmp(what, k.what) == 0)
      return true;
  return false;
}

/// Aborts unless the condition holds or the failure is a known finding (then false).
inline bool require(bool condition, const char* target, const char* what, double value = 0.0) {
  if (condition) return true;
  if (!is_known(target, what)) fail(target, what, value);
  static int printed = 0;
  if (printed < 20) {
    ++printed;
    std::fprintf(stderr, "zmpc fuzz %s: known finding (reported): %s (%.17g)\n", target, what,
                 value);
  }
  return false;
}

/// The relative KKT residual a solved status must meet, recomputed from the problem data.
inline constexpr double kKktTolerance = 1e-6;

/// How a solver's outcome is checked.
struct Expect {
  /// At the iteration limit the point meets the dynamics and the bounds (a primal method's
  /// best feasible point); false for a dual method (Goldfarb-Idnani).
  bool feasible_at_limit = true;
  /// The paper's Algorithm 1, whose multipliers may have either sign: only stationarity,
  /// the dynamics and the bounds are checked.
  bool approximate = false;
  /// With w_acceleration = 0 the active-set solver minimises f + (eps/2) sum |cddot|^2,
  /// eps = regularization * min(w_zmp, w_velocity, w_jerk) (ActiveSetSettings): its KKT
  /// conditions are checked for that problem. 0: the problem as given.
  double regularization = 0.0;
};

/// What every solve must give (docs/robustness.md, Sec. 2): invalid_problem exactly when
/// check_problem fails; otherwise solved, iteration_limit or numerical_failure, with a
/// finite solution and a KKT residual within kKktTolerance when solved.
void check_outcome(const char* target, const Problem& problem, SolveStatus status,
                   const Solution& solution, const Expect& expect = {});

/// Consumes the input front to back; past its end every read gives zeros, so any input
/// decodes to something.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return size_ == 0; }
  std::uint8_t u8() {
    if (size_ == 0) return 0;
    --size_;
    return *data_++;
  }
  std::uint16_t u16() {
    const auto lo = u8();
    return static_cast<std::uint16_t>(lo | (u8() << 8));
  }
  /// Any double, NaN and infinities included (8 raw bytes).
  double raw() {
    unsigned char b[8] = {};
    for (unsigned char& c : b) c = u8();
    double v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  double unit() { return u16() / 65535.0; }  ///< [0, 1]
  double range(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// Log-uniform in [lo, hi], lo > 0.
  double log_range(double lo, double hi) { return lo * std::pow(hi / lo, unit()); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

}  // namespace zmpc::fuzz
