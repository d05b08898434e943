// The runner on a short walk: every solver of the table agrees with the exact active set on
// the optimum of every QP (objective to 1e-9 relative, computed here from the problem data
// and compared with what the runner recorded), the approximate one never beats it, and the
// bookkeeping (QP subsets of the capped dense solver, passes) is as documented.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "zmpc/bench/runner.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"

namespace zmpc::bench {
namespace {

std::vector<const SolverSpec*> all_solvers() {
  std::vector<const SolverSpec*> v;
  for (const SolverSpec& s : solver_table()) v.push_back(&s);
  return v;
}

TEST(BenchSolvers, TableHasThePapersSolvers) {
  for (const char* name :
       {"as-cold", "as-cold-one-by-one", "as-hot", "as-hot-unchecked", "as-paper", "ip",
        "ip-paper", "dense"})
    EXPECT_EQ(find_solver(name).name, name);
  EXPECT_FALSE(find_solver("ip-paper").by_default);
  EXPECT_FALSE(find_solver("as-hot-unchecked").by_default);
  EXPECT_FALSE(find_solver("as-cold-one-by-one").by_default);
  EXPECT_TRUE(find_solver("ip").by_default);
  EXPECT_EQ(find_solver("as-paper").accuracy, Accuracy::approximate);
  EXPECT_TRUE(find_solver("dense").cubic);
  EXPECT_FALSE(find_solver("as-hot").cubic);
  EXPECT_THROW(find_solver("qpoases"), std::invalid_argument);
}

void check_sequence(const WalkSetup& setup) {
  const WalkSequence seq = make_walk_sequence(setup);
  RunOptions options;
  options.repeats = 2;
  const SequenceResult r = run_sequence(seq, all_solvers(), options);
  ASSERT_EQ(r.qps, static_cast<int>(seq.qps.size()));
  ASSERT_EQ(r.solvers.size(), solver_table().size());

  // The reference, independently: the exact active set and the objective from the data.
  ActiveSetSolver exact(setup.samples);
  std::vector<double> f_ref;
  std::vector<Solution> x_ref;
  for (const QpCase& qp : seq.qps) {
    ASSERT_EQ(exact.solve(qp.problem), SolveStatus::solved);
    ASSERT_LE(compute_kkt_residuals(qp.problem, exact.solution()).max_relative(), 1e-9);
    f_ref.push_back(objective(qp.problem, exact.solution()));
    x_ref.push_back(exact.solution());
  }
  for (std::size_t i = 0; i < f_ref.size(); ++i)
    EXPECT_NEAR(r.reference_objective[i], f_ref[i], 1e-12 * std::max(1.0, std::fabs(f_ref[i])));

  for (const SolverResult& s : r.solvers) {
    SCOPED_TRACE(s.solver + " on " + setup.scenario + ", N = " + std::to_string(setup.samples));
    EXPECT_EQ(s.failures, 0) << s.first_failure;
    EXPECT_EQ(s.repeats, 2);
    ASSERT_EQ(s.qp_index.size(), seq.qps.size());  // N <= 150: the dense solver gets all
    ASSERT_EQ(s.time_us.size(), seq.qps.size());
    // Each solver's own solutions, solved again here, and their objective from the data.
    std::unique_ptr<BenchSolver> solver = find_solver(s.solver).make(setup.samples);
    solver->reset();
    for (std::size_t i = 0; i < seq.qps.size(); ++i) {
      const QpCase& qp = seq.qps[i];
      solver->prepare(qp);
      ASSERT_EQ(solver->solve(qp.problem), SolveStatus::solved) << "QP " << i;
      solver->finish(qp);
      const double f = objective(qp.problem, solver->solution());
      const double err = (f - f_ref[i]) / std::max(std::fabs(f_ref[i]), 1.0);
      EXPECT_NEAR(s.objective_error[i], err, 1e-12) << "QP " << i;
      const KktResiduals kkt = compute_kkt_residuals(qp.problem, solver->solution());
      EXPECT_LE(kkt.bound_violation, 1e-9) << "QP " << i;
      if (s.accuracy == Accuracy::exact) {
        EXPECT_LE(std::fabs(err), kObjectiveTolerance) << "QP " << i;
        EXPECT_LE(kkt.max_relative(), 1e-8) << "QP " << i;
      } else {
        EXPECT_GE(err, -kObjectiveTolerance) << "QP " << i;  // feasible: not below f*
      }
      EXPECT_EQ(s.iterations[i], solver->info().iterations);
      EXPECT_EQ(s.active_set[i], solver->info().active_set_size);
    }
    EXPECT_TRUE(s.agrees);
    // Order statistics of what was recorded.
    EXPECT_LE(s.time.min, s.time.median);
    EXPECT_LE(s.time.median, s.time.p90);
    EXPECT_LE(s.time.p90, s.time.max);
    EXPECT_LE(s.best.median, s.time.median);
    EXPECT_LE(s.pass_median_min, s.pass_median_max);
    EXPECT_GT(s.time.min, 0.0);
    EXPECT_GT(s.cpu.median, 0.0);
    EXPECT_EQ(s.has_phases, s.solver == "dense");
    // The solver's own phase timings lie inside the runner's interval; with two passes the
    // per-QP median is the mean, which keeps the sum: form + qp <= total on every QP.
    if (s.has_phases) {
      ASSERT_EQ(s.form_us.size(), s.time_us.size());
      for (std::size_t i = 0; i < s.time_us.size(); ++i)
        EXPECT_LE(s.form_us[i] + s.qp_us[i], s.time_us[i] + 1e-9) << "QP " << i;
    }
  }
}

TEST(BenchRunner, EverySolverAgreesOnThePapersWalk) { check_sequence(paper_walk(1)); }

TEST(BenchRunner, EverySolverAgreesOnTheVariants) {
  for (const WalkSetup& s : discretisation_scenarios(1)) check_sequence(s);
  WalkSetup small = paper_walk(1);
  small.samples = 10;
  check_sequence(small);
}

// Above cubic_full_samples the dense solver gets round(qps (full / N)^3), at least
// cubic_min_qps, evenly spaced QPs, and at most cubic_capped_repeats passes.
TEST(BenchRunner, CapsTheCubicSolver) {
  RunOptions o;
  o.repeats = 5;
  o.cubic_full_samples = 150;
  o.cubic_min_qps = 3;
  o.cubic_capped_repeats = 2;
  EXPECT_EQ(cubic_qps(o, 150, 395), 395);
  EXPECT_EQ(cubic_qps(o, 300, 395), 49);  // 395 / 8 = 49.4
  EXPECT_EQ(cubic_qps(o, 750, 395), 3);   // 395 / 125 = 3.16
  EXPECT_EQ(cubic_qps(o, 3000, 395), 3);
  EXPECT_EQ(cubic_repeats(o, 150), 5);
  EXPECT_EQ(cubic_repeats(o, 300), 2);

  WalkSetup setup = paper_walk(1);
  setup.samples = 150;
  const WalkSequence seq = make_walk_sequence(setup);
  o.cubic_full_samples = 75;  // 35 QPs / 8 = 4.4: 4 QPs
  o.repeats = 1;
  const SequenceResult r = run_sequence(seq, {&find_solver("as-hot"), &find_solver("dense")}, o);
  const SolverResult* dense = r.find("dense");
  ASSERT_NE(dense, nullptr);
  ASSERT_EQ(dense->qp_index.size(), 4u);
  EXPECT_EQ(dense->repeats, 1);
  for (std::size_t j = 0; j < 4; ++j)  // (j + 0.5) qps / m
    EXPECT_EQ(dense->qp_index[j], static_cast<int>((static_cast<double>(j) + 0.5) * 35 / 4));
  EXPECT_TRUE(dense->agrees);
  EXPECT_EQ(r.find("as-hot")->qp_index.size(), 35u);
}

TEST(BenchRunner, RejectsBadOptions) {
  RunOptions o;
  o.repeats = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  BenchOptions b;
  b.sizes = {25, 10};
  EXPECT_THROW(b.validate(), std::invalid_argument);
  b.sizes = {1};
  EXPECT_THROW(b.validate(), std::invalid_argument);
  b.sizes = {10};
  b.solvers = {"nope"};
  EXPECT_THROW(b.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace zmpc::bench
