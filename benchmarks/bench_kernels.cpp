// The O(N) kernel of the sparse solvers (include/zmpc/solvers/schur.hpp) over N: the block
// Cholesky factorisation of the Schur complement in full, from a middle block after one
// stage's weights change (the update / downdate of the active-set method, eq. 5.7 of
// docs/formulation.md), the solve with it, and one EQP through the active-set solver.
// One Newton step of the interior point likewise.
// "coupled" = rotated support rectangles and one bound fixed near the start (the 6x6 path);
// else the x/y-decoupled 3x3 path (both axes at once).
#include <benchmark/benchmark.h>

#include <cmath>

#include "zmpc/bench/sequence.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/interior_point.hpp"
#include "zmpc/solvers/schur.hpp"

namespace zmpc::bench {
namespace {

/// The first QP of the paper's walk at N samples (T = 1.5 s / N); when coupled, the support
/// rectangles turn by 0.5 rad over the preview.
Problem problem(int n, bool coupled) {
  WalkSetup s = paper_walk(1);
  s.samples = n;
  Problem p = make_walk_sequence(s).qps.front().problem;
  if (coupled)
    for (int k = 0; k < n; ++k) p.preview[static_cast<std::size_t>(k)].theta = 0.5 * k / n;
  return p;
}

/// The Schur complement of the problem with every bound free (as ActiveSetSolver loads it).
/// With both ZMP components free, W = D whatever the angle (eq. 5.4): x and y stay decoupled.
/// `coupled` fixes the x bound of sample 2 (stage 1): the rotation then couples x and y in
/// block rows 1 and 2, row 2 the junction (docs/formulation.md Sec. 5.7), later rows backward.
void load(BlockTridiagonalSchur& schur, const Problem& p, bool coupled) {
  const int n = p.size();
  const Weights& w = p.weights;
  schur.reserve(n);
  schur.set_size(n);
  for (int i = 0; i < n; ++i) {
    SchurStage& st = schur.stage(i);
    st.dynamics = p.dynamics(i);
    st.cos_theta = std::cos(p.preview[static_cast<std::size_t>(i)].theta);
    st.sin_theta = std::sin(p.preview[static_cast<std::size_t>(i)].theta);
    st.d_state << 1.0 / w.zmp, 1.0 / w.velocity, 1.0 / w.acceleration, 1.0 / w.zmp,
        1.0 / w.velocity, 1.0 / w.acceleration;
    st.d_jerk.setConstant(1.0 / w.jerk);
  }
  if (coupled && n > 1) schur.stage(1).d_state(0) = 0.0;
}

void BM_SchurFactorFull(benchmark::State& state) {
  BlockTridiagonalSchur schur;
  const bool coupled = state.range(1) != 0;
  load(schur, problem(static_cast<int>(state.range(0)), coupled), coupled);
  for (auto _ : state) {
    if (!schur.factor(0)) state.SkipWithError("not positive definite");
    benchmark::ClobberMemory();
  }
  state.counters["blocks"] = static_cast<double>(schur.size());
}

// A bound of the middle sample fixed, then freed again: each iteration changes that stage's
// weights and refactors from it (the update and downdate alternate).
void BM_SchurFactorFromMiddle(benchmark::State& state) {
  BlockTridiagonalSchur schur;
  const bool coupled = state.range(1) != 0;
  const Problem p = problem(static_cast<int>(state.range(0)), coupled);
  load(schur, p, coupled);
  schur.factor(0);
  const int mid = schur.size() / 2;
  bool fixed = false;
  for (auto _ : state) {
    fixed = !fixed;
    schur.stage(mid).d_state(0) = fixed ? 0.0 : 1.0 / p.weights.zmp;
    if (!schur.factor(mid)) state.SkipWithError("not positive definite");
    benchmark::ClobberMemory();
  }
}

void BM_SchurSolve(benchmark::State& state) {
  BlockTridiagonalSchur schur;
  const bool coupled = state.range(1) != 0;
  load(schur, problem(static_cast<int>(state.range(0)), coupled), coupled);
  schur.factor(0);
  Matrix6X b = Matrix6X::Ones(6, schur.size());
  Matrix6X x = b;
  for (auto _ : state) {
    x = b;
    schur.solve(x);
    benchmark::DoNotOptimize(x.data());
  }
}

// One EQP through the solver: the paper's Algorithm 1 stopped after its first iteration
// (load, feasible start of Sec. V-A, factor, solve, refinement, ratio test).
void BM_SolverOneEqp(benchmark::State& state) {
  const Problem p = problem(static_cast<int>(state.range(0)), state.range(1) != 0);
  ActiveSetSettings settings = ActiveSetSettings::paper_approximate();
  settings.max_iterations = 1;
  settings.check_kkt = false;
  ActiveSetSolver solver(p.size(), settings);
  for (auto _ : state) {
    const SolveStatus s = solver.solve(p);
    if (s != SolveStatus::solved && s != SolveStatus::iteration_limit)
      state.SkipWithError(solver.info().message);
  }
}

// One Newton step of the interior point, cold: the solver stopped after its first Schur
// factorisation (the start's multiplier estimate counts as one).
void BM_InteriorPointOneNewtonStep(benchmark::State& state) {
  const Problem p = problem(static_cast<int>(state.range(0)), state.range(1) != 0);
  InteriorPointSettings settings = InteriorPointSettings::tight();
  settings.max_iterations = 1;
  settings.check_kkt = false;
  InteriorPointSolver solver(p.size(), settings);
  for (auto _ : state) {
    const SolveStatus s = solver.solve(p);
    if (s != SolveStatus::solved && s != SolveStatus::iteration_limit)
      state.SkipWithError(solver.info().message);
  }
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int coupled : {0, 1})
    for (int n : {10, 25, 75, 150, 300, 750}) b->Args({n, coupled});
  b->ArgNames({"N", "coupled"})->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_SchurFactorFull)->Apply(sizes);
BENCHMARK(BM_SchurFactorFromMiddle)->Apply(sizes);
BENCHMARK(BM_SchurSolve)->Apply(sizes);
BENCHMARK(BM_SolverOneEqp)->Apply(sizes);
BENCHMARK(BM_InteriorPointOneNewtonStep)->Apply(sizes);

}  // namespace
}  // namespace zmpc::bench
