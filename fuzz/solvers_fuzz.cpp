// libFuzzer target: the solvers on arbitrary problem data. The bytes decode into a Problem
// of N = 1..64 samples, mostly "valid-ish" (log-uniform weights 1e-6..1e6, T 1 ms..0.5 s,
// heights of 0.2..1.5 m, rectangles of 0.1 mm..1 m at any angle, references anywhere), with
// fields replaced by raw doubles (NaN, inf, denormals, 1e300) on a quarter of the inputs.
// The active-set solver runs cold, then hot from a fuzzed working set and guess; the dense
// solver runs cold; the interior-point solver cold and warm. Every outcome is checked by check_outcome (fuzz_support.hpp), and the
// cold active-set solve is repeated to check that it is deterministic.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "fuzz_support.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/dense.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc::fuzz {
namespace {

constexpr int kMaxSamples = 64;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Decoder {
  Bytes& in;
  bool corrupt;
  /// A field: the valid-ish value, or (when corrupting, 1 in 16) a raw double.
  double field(double valid) {
    if (corrupt && in.u8() < 16) return in.raw();
    return valid;
  }
};

Problem decode(Bytes& in, std::uint8_t flags) {
  const int n = 1 + in.u8() % kMaxSamples;
  Decoder d{in, (flags & 3) == 3};
  Problem p;
  p.weights.zmp = d.field(in.log_range(1e-6, 1e6));
  p.weights.velocity = d.field(in.log_range(1e-6, 1e6));
  p.weights.acceleration = (flags & 4) ? 0.0 : d.field(in.log_range(1e-6, 1e6));
  p.weights.jerk = d.field(in.log_range(1e-6, 1e6));
  const double h0 = in.range(0.2, 1.5) / kGravity;
  const double T0 = in.log_range(1e-3, 0.5);
  p.initial.h = d.field(h0);
  for (int a = 0; a < 2; ++a) {
    p.initial.zmp(a) = d.field(in.range(-2.0, 2.0));
    p.initial.velocity(a) = d.field(in.range(-3.0, 3.0));
    p.initial.acceleration(a) = d.field(in.range(-10.0, 10.0));
  }
  p.preview.resize(static_cast<std::size_t>(n));
  for (PreviewSample& s : p.preview) {
    s.T = d.field((flags & 8) ? T0 : in.log_range(1e-3, 0.5));
    s.h = d.field((flags & 16) ? h0 : in.range(0.2, 1.5) / kGravity);
    // Angles of any size: mostly within a turn, sometimes hundreds of radians.
    s.theta = d.field(in.u8() < 32 ? in.range(-1e3, 1e3) : in.range(-4.0, 4.0));
    for (int a = 0; a < 2; ++a) {
      s.zmp_ref(a) = d.field(in.range(-2.0, 2.0));
      const double centre = in.range(-2.0, 2.0), half = in.log_range(1e-4, 0.5);
      const std::uint8_t open = in.u8();
      s.zmp_min(a) = d.field(open < 8 ? -kInf : centre - half);
      s.zmp_max(a) = d.field(open >= 248 ? kInf : centre + half);
    }
  }
  return p;
}

template <typename M>
bool same_bits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) ==
             0;
}

ActiveSetSettings settings_for(bool approximate, bool limited) {
  ActiveSetSettings s = approximate ? ActiveSetSettings::paper_approximate()
                                    : ActiveSetSettings::exact();
  if (limited) s.max_iterations = 3;
  return s;
}

}  // namespace

Problem solver_problem(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t flags = in.u8();
  return decode(in, flags);
}

int solvers(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t flags = in.u8();
  const Problem p = decode(in, flags);
  const int n = p.size();

  // The solvers live across inputs, as on a robot; a cold solve must not depend on what
  // they solved before (checked below: the same bits after a hot solve). Exact or the
  // paper's approximate mode, with the default iteration limit or a limit of 3.
  static ActiveSetSolver* const pool[4] = {
      new ActiveSetSolver(kMaxSamples, settings_for(false, false)),
      new ActiveSetSolver(kMaxSamples, settings_for(false, true)),
      new ActiveSetSolver(kMaxSamples, settings_for(true, false)),
      new ActiveSetSolver(kMaxSamples, settings_for(true, true))};
  static DenseSolver dense(kMaxSamples);
  const bool approximate = (flags & 64) != 0;
  ActiveSetSolver& as = *pool[(approximate ? 2 : 0) + ((flags & 32) ? 1 : 0)];
  const SolveStatus cold = as.solve(p);
  Expect expect;
  expect.approximate = approximate;
  expect.regularization = as.settings().regularization;
  check_outcome("as cold", p, cold, as.solution(), expect);
  const Solution first = as.solution();
  const int first_iterations = as.info().iterations;

  // Hot start from a fuzzed working set (any bounds, consistent or not) and, half of the
  // time, the cold solution as guess, some of its entries replaced by raw doubles.
  ActiveSet guess;
  guess.reset(n);
  for (BoundState& b : guess.state) b = static_cast<BoundState>(in.u8() % 3);
  Solution guess_solution = first;
  for (int spoiled = in.u8() % 4; spoiled > 0 && guess_solution.size() > 0; --spoiled)
    guess_solution.state(in.u8() % 6, in.u8() % guess_solution.size()) = in.raw();
  const bool use_guess = (flags & 128) && cold != SolveStatus::invalid_problem;
  const SolveStatus hot = as.solve(p, guess, use_guess ? &guess_solution : nullptr);
  check_outcome("as hot", p, hot, as.solution(), expect);
  const int hot_iterations = as.info().iterations;

  // Deterministic: the same cold solve on a used solver gives the same bits.
  require(as.solve(p) == cold, "as", "repeated cold solve changed status");
  if (cold != SolveStatus::invalid_problem) {
    require(same_bits(as.solution().jerk, first.jerk) &&
                same_bits(as.solution().state, first.state),
            "as", "repeated cold solve gave different bits");
  }

  const SolveStatus ds = dense.solve(p);
  if (std::getenv("ZMPC_FUZZ_VERBOSE") != nullptr)  // what an input does, for triage
    std::fprintf(stderr, "N = %d: as cold %s (%d it), hot %s (%d it); dense %s (%d it)\n", n,
                 to_string(cold), first_iterations, to_string(hot), hot_iterations,
                 to_string(ds), dense.info().iterations);
  // Goldfarb-Idnani is a dual method: at its iteration limit the point need not be feasible.
  Expect dual;
  dual.feasible_at_limit = false;
  check_outcome("dense", p, ds, dense.solution(), dual);

  // Interior point, primal-dual or the paper's barrier method, cold and warm (from the
  // possibly spoiled guess). Its iterates keep the bounds strictly and the dynamics.
  static InteriorPointSolver primal_dual(kMaxSamples),
      barrier(kMaxSamples, InteriorPointSettings::paper_barrier());
  InteriorPointSolver& ip = (in.u8() & 1) ? barrier : primal_dual;
  Expect interior;
  interior.regularization = ip.settings().regularization;
  const SolveStatus ic = ip.solve(p);
  check_outcome("ip cold", p, ic, ip.solution(), interior);
  const SolveStatus iw = ip.solve(p, use_guess ? guess_solution : first);
  check_outcome("ip warm", p, iw, ip.solution(), interior);
  if (std::getenv("ZMPC_FUZZ_VERBOSE") != nullptr)
    std::fprintf(stderr, "  ip cold %s, warm %s\n", to_string(ic), to_string(iw));
  return 0;
}

}  // namespace zmpc::fuzz

#ifndef ZMPC_FUZZ_NO_ENTRY
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return zmpc::fuzz::solvers(data, size);
}
#endif
