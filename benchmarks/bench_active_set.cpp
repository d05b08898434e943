// The exact active set on the paper's walk (N = 75, T = 20 ms), cold and hot, and the
// paper's approximate mode; one benchmark iteration = one QP of the sequence.
#include <benchmark/benchmark.h>

#include "walk_sequence.hpp"
#include "zmpc/solvers/active_set.hpp"

namespace zmpc::bench {
namespace {

void run(benchmark::State& state, ActiveSetSettings settings, bool hot) {
  WalkOptions o;
  o.samples = static_cast<int>(state.range(0));
  o.T = 1.5 / o.samples;
  o.step_samples = std::max(1, static_cast<int>(0.8 / o.T));
  const std::vector<Problem> problems = walk_sequence(o);
  ActiveSetSolver solver(o.samples, settings);
  ActiveSet guess;
  guess.reset(o.samples);
  std::size_t i = 0;
  long iterations = 0, qps = 0;
  for (auto _ : state) {
    const Problem& p = problems[i];
    const SolveStatus s = hot ? solver.solve(p, guess) : solver.solve(p);
    if (s != SolveStatus::solved) state.SkipWithError(solver.info().message);
    iterations += solver.info().iterations, ++qps;
    if (hot) {
      guess = solver.active_set();
      guess.shift(1, o.samples);
    }
    if (++i == problems.size()) i = 0, guess.reset(o.samples);
  }
  state.counters["iterations_per_qp"] = static_cast<double>(iterations) / qps;
  state.counters["us_per_sample"] = benchmark::Counter(
      static_cast<double>(qps) * o.samples, benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
}

void BM_ActiveSetCold(benchmark::State& s) { run(s, ActiveSetSettings::exact(), false); }
void BM_ActiveSetHot(benchmark::State& s) { run(s, ActiveSetSettings::exact(), true); }
void BM_ActiveSetPaperApproximateCold(benchmark::State& s) {
  run(s, ActiveSetSettings::paper_approximate(), false);
}
BENCHMARK(BM_ActiveSetCold)->Arg(10)->Arg(25)->Arg(75)->Arg(150)->Arg(300)->Arg(750)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ActiveSetHot)->Arg(10)->Arg(25)->Arg(75)->Arg(150)->Arg(300)->Arg(750)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ActiveSetPaperApproximateCold)->Arg(75)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace zmpc::bench
