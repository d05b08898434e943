// The solvers of `zmpc bench` on the paper's walk over N (T = 1.5 s / N), one benchmark
// iteration = one QP of the sequence, in order (the hot start uses the previous QP): the
// same sequences and adapters as the bench runner (zmpc/bench), for regression tracking.
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <utility>

#include "zmpc/bench/sequence.hpp"
#include "zmpc/bench/solvers.hpp"
#include "zmpc/solvers/dense.hpp"

namespace zmpc::bench {
namespace {

/// The 3-step walk at N samples, straight or turning (turning_walk: rotated rectangles, the
/// coupled 6x6 rows of the Schur complement wherever a bound is active).
const WalkSequence& walk(int n, bool turning = false) {
  static std::map<std::pair<int, bool>, WalkSequence> cache;
  auto it = cache.find({n, turning});
  if (it == cache.end()) {
    WalkSetup s = turning ? turning_walk(3) : paper_walk(3);
    s.samples = n;
    it = cache.emplace(std::pair{n, turning}, make_walk_sequence(s)).first;
  }
  return it->second;
}

void run(benchmark::State& state, const char* name, bool turning = false) {
  const WalkSequence& seq = walk(static_cast<int>(state.range(0)), turning);
  std::unique_ptr<BenchSolver> solver = find_solver(name).make(seq.setup.samples);
  std::size_t i = 0;
  double iterations = 0.0, qps = 0.0;
  // Manual time around solve() alone: PauseTiming/ResumeTiming cost more than a hot QP's
  // fraction of a microsecond to be ignored.
  for (auto _ : state) {
    const QpCase& qp = seq.qps[i];
    solver->prepare(qp);
    const auto start = std::chrono::steady_clock::now();
    const SolveStatus s = solver->solve(qp.problem);
    const auto stop = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
    if (s != SolveStatus::solved) state.SkipWithError(solver->info().message);
    solver->finish(qp);
    iterations += solver->info().iterations, qps += 1.0;
    if (++i == seq.qps.size()) i = 0, solver->reset();
  }
  state.counters["iterations_per_qp"] = iterations / qps;
  state.counters["us_per_sample"] = benchmark::Counter(
      qps * static_cast<double>(seq.setup.samples),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}

void BM_AsCold(benchmark::State& s) { run(s, "as-cold"); }
void BM_AsHot(benchmark::State& s) { run(s, "as-hot"); }
void BM_AsColdTurning(benchmark::State& s) { run(s, "as-cold", true); }
void BM_AsHotTurning(benchmark::State& s) { run(s, "as-hot", true); }
void BM_AsPaper(benchmark::State& s) { run(s, "as-paper"); }
void BM_Ip(benchmark::State& s) { run(s, "ip"); }
void BM_Dense(benchmark::State& s) { run(s, "dense"); }

/// The dense baseline's forming alone (O(N^2), eq. D.4-D.9 of docs/dense.md).
void BM_DenseForm(benchmark::State& state) {
  const WalkSequence& seq = walk(static_cast<int>(state.range(0)));
  DenseSolver dense(seq.setup.samples);
  std::size_t i = 0;
  for (auto _ : state) {
    if (dense.form(seq.qps[i].problem) != SolveStatus::solved) state.SkipWithError("form");
    if (++i == seq.qps.size()) i = 0;
  }
}

#define ZMPC_SIZES ->Arg(10)->Arg(25)->Arg(75)->Arg(150)->Arg(300)->Arg(750)
BENCHMARK(BM_AsCold) ZMPC_SIZES->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AsHot) ZMPC_SIZES->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AsColdTurning)->Arg(75)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AsHotTurning)->Arg(75)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AsPaper) ZMPC_SIZES->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Ip) ZMPC_SIZES->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dense)
    ->UseManualTime()->Arg(10)->Arg(25)->Arg(75)->Arg(150)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DenseForm) ZMPC_SIZES->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace zmpc::bench
