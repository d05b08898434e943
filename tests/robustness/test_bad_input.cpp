// Bad input at the C++ boundary (issue 7): every field of a Problem spoiled with NaN,
// infinities, absurd magnitudes and out-of-range values; T and h such that T^3/6 = h T;
// inverted and empty rectangles; N = 0 and N above the limit or the capacity; bad settings
// and capacities; hot-start guesses of the wrong size or full of garbage. check_problem
// names the field, the sample and the value in one line; both solvers return
// invalid_problem with that message (never throw) and stay usable. docs/robustness.md.

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/dense.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Problem good() {
  test::RandomProblemOptions o;
  o.samples = 20;
  o.outside = 0.3;
  return test::random_problem(42, o);
}

struct Field {
  std::string name;                   // as check_problem names it
  std::function<double&(Problem&)> at;
  std::vector<double> bad;            // values check_problem must reject
};

std::vector<Field> fields() {
  const std::vector<double> any = {kNaN, kInf, -kInf};
  auto with = [&](std::vector<double> extra) {
    std::vector<double> v = any;
    v.insert(v.end(), extra.begin(), extra.end());
    return v;
  };
  const std::vector<double> weight = with({0.0, -1.0, 1e13, -1e-300});
  const std::vector<double> period = with({0.0, -0.02, 1e-7, 10.5, 1e300});
  const std::vector<double> height = with({0.0, -0.08, 1e-6, 11.0, 1e300});
  const std::vector<double> coordinate = with({2e6, -1e300});
  std::vector<Field> f = {
      {"weights.zmp", [](Problem& p) -> double& { return p.weights.zmp; }, weight},
      {"weights.velocity", [](Problem& p) -> double& { return p.weights.velocity; }, weight},
      {"weights.jerk", [](Problem& p) -> double& { return p.weights.jerk; }, weight},
      {"weights.acceleration", [](Problem& p) -> double& { return p.weights.acceleration; },
       with({-1.0, 1e13, -1e-300})},
      {"initial_state.h", [](Problem& p) -> double& { return p.initial.h; }, height},
  };
  const char* axes[2] = {"x", "y"};
  for (int a = 0; a < 2; ++a) {
    const std::string ax = axes[a];
    f.push_back({"initial_state.zmp." + ax,
                 [a](Problem& p) -> double& { return p.initial.zmp(a); }, coordinate});
    f.push_back({"initial_state.velocity." + ax,
                 [a](Problem& p) -> double& { return p.initial.velocity(a); }, coordinate});
    f.push_back({"initial_state.acceleration." + ax,
                 [a](Problem& p) -> double& { return p.initial.acceleration(a); }, coordinate});
  }
  for (int k : {0, 7, 19}) {
    const std::string s = "preview[" + std::to_string(k) + "].";
    auto sample = [k](Problem& p) -> PreviewSample& {
      return p.preview[static_cast<std::size_t>(k)];
    };
    f.push_back({s + "T", [=](Problem& p) -> double& { return sample(p).T; }, period});
    f.push_back({s + "h", [=](Problem& p) -> double& { return sample(p).h; }, height});
    f.push_back({s + "theta", [=](Problem& p) -> double& { return sample(p).theta; },
                 coordinate});
    for (int a = 0; a < 2; ++a) {
      const std::string ax = axes[a];
      f.push_back({s + "zmp_ref." + ax,
                   [=](Problem& p) -> double& { return sample(p).zmp_ref(a); }, coordinate});
      // A bound may be infinite on its own side only.
      f.push_back({s + "zmp_min." + ax,
                   [=](Problem& p) -> double& { return sample(p).zmp_min(a); },
                   {kNaN, kInf, 2e6, -2e6, 1e300}});
      f.push_back({s + "zmp_max." + ax,
                   [=](Problem& p) -> double& { return sample(p).zmp_max(a); },
                   {kNaN, -kInf, 2e6, -2e6, -1e300}});
    }
  }
  return f;
}

// The value as check_problem prints it (%.17g).
std::string printed(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(BadProblem, EveryFieldNamedWithSampleAndValueBySolversToo) {
  ActiveSetSolver as(64);
  DenseSolver dense(64);
  const Problem reference = good();
  ASSERT_TRUE(check_problem(reference).ok);
  int cases = 0;
  for (const Field& f : fields()) {
    for (double v : f.bad) {
      Problem p = reference;
      double& slot = f.at(p);
      slot = v;
      const ProblemError e = check_problem(p);
      const std::string what = f.name + " = " + printed(v);
      ASSERT_FALSE(e.ok) << what;
      const std::string message = e.message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.rfind(what + ": ", 0), 0u) << "wanted \"" << what << "\", got \""
                                                   << message << "\"";
      EXPECT_TRUE(std::isnan(v) ? std::isnan(e.value) : e.value == v) << message;
      EXPECT_THROW(validate(p), std::invalid_argument) << what;
      // The solvers report it as a status with the same message, and never throw.
      EXPECT_EQ(as.solve(p), SolveStatus::invalid_problem) << what;
      EXPECT_EQ(std::string(as.info().message).rfind(message, 0), 0u) << as.info().message;
      EXPECT_EQ(dense.solve(p), SolveStatus::invalid_problem) << what;
      EXPECT_EQ(std::string(dense.info().message), message);
      ++cases;
    }
  }
  EXPECT_GT(cases, 200);
  // Still usable afterwards.
  ASSERT_EQ(as.solve(reference), SolveStatus::solved);
  EXPECT_LE(compute_kkt_residuals(reference, as.solution()).max_relative(), 1e-9);
  ASSERT_EQ(dense.solve(reference), SolveStatus::solved);
  EXPECT_LE(compute_kkt_residuals(reference, dense.solution()).max_relative(), 1e-6);
}

TEST(BadProblem, UncontrollableSamplesAndEmptyRectangles) {
  struct Case {
    const char* name;
    std::function<void(Problem&)> spoil;
    const char* message;  // the start of check_problem's message
  };
  const Case cases[] = {
      // T^3/6 = h T exactly (1^3/6 = (1/6) * 1 in floating point), and within the band.
      {"b1 = 0", [](Problem& p) { p.preview[3].T = 1.0, p.preview[3].h = 1.0 / 6.0; },
       "preview[3].T = 1: T^3/6 - h*T is (nearly) zero"},
      {"b1 tiny",
       [](Problem& p) { p.preview[4].T = 0.3, p.preview[4].h = 0.015 * (1.0 + 5e-7); },
       "preview[4].T = 0.29999999999999999: T^3/6 - h*T is (nearly) zero"},
      // The next sample's height enters b1 of the interval ending there, with its own T.
      {"b1 = 0 via h",
       [](Problem& p) { p.preview[0].T = 0.5, p.preview[0].h = 0.25 / 6.0; },
       "preview[0].T = 0.5: T^3/6 - h*T"},
      {"inverted x",
       [](Problem& p) { std::swap(p.preview[5].zmp_min.x(), p.preview[5].zmp_max.x()); },
       "preview[5].zmp_min.x = "},
      {"empty y", [](Problem& p) { p.preview[6].zmp_min.y() = p.preview[6].zmp_max.y(); },
       "preview[6].zmp_min.y = "},
      {"both infinite the wrong way",
       [](Problem& p) { p.preview[2].zmp_min.x() = kInf, p.preview[2].zmp_max.x() = -kInf; },
       "preview[2].zmp_min.x = inf: must be a number below +inf"},
  };
  ActiveSetSolver as(64);
  DenseSolver dense(64);
  for (const Case& c : cases) {
    Problem p = good();
    c.spoil(p);
    const ProblemError e = check_problem(p);
    ASSERT_FALSE(e.ok) << c.name;
    EXPECT_EQ(std::string(e.message).rfind(c.message, 0), 0u) << c.name << ": " << e.message;
    EXPECT_EQ(as.solve(p), SolveStatus::invalid_problem) << c.name;
    EXPECT_EQ(dense.solve(p), SolveStatus::invalid_problem) << c.name;
  }
  // Infinite bounds on their own side are valid: an unbounded axis.
  Problem p = good();
  for (PreviewSample& s : p.preview) s.zmp_min.x() = -kInf, s.zmp_max.y() = kInf;
  ASSERT_TRUE(check_problem(p).ok);
  ASSERT_EQ(as.solve(p), SolveStatus::solved);
  EXPECT_LE(compute_kkt_residuals(p, as.solution()).max_relative(), 1e-9);
  ASSERT_EQ(dense.solve(p), SolveStatus::solved);
  EXPECT_LE(compute_kkt_residuals(p, dense.solution()).max_relative(), 1e-6);
}

TEST(BadProblem, SizesZeroAboveTheLimitAndAboveTheCapacity) {
  Problem p = good();
  ActiveSetSolver as(20);
  DenseSolver dense(20);
  // N = 0.
  Problem empty = p;
  empty.preview.clear();
  EXPECT_EQ(std::string(check_problem(empty).message),
            "preview.size = 0: the preview needs at least one sample");
  EXPECT_EQ(as.solve(empty), SolveStatus::invalid_problem);
  EXPECT_EQ(dense.solve(empty), SolveStatus::invalid_problem);
  // N above ProblemLimits::max_samples (100000 by default).
  Problem huge = p;
  huge.preview.resize(100001, p.preview.back());
  EXPECT_EQ(std::string(check_problem(huge).message).rfind("preview.size = 100001: exceeds", 0),
            0u);
  ProblemLimits limits;
  limits.max_samples = 19;
  EXPECT_FALSE(check_problem(p, limits).ok);
  // N above the solver's capacity: a status naming the capacity, then usable again.
  Problem big = p;
  big.preview.resize(21, p.preview.back());
  ASSERT_TRUE(check_problem(big).ok);
  EXPECT_EQ(as.solve(big), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(as.info().message).find("capacity"), std::string::npos)
      << as.info().message;
  EXPECT_EQ(dense.solve(big), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(dense.info().message).find("capacity"), std::string::npos)
      << dense.info().message;
  EXPECT_EQ(as.solve(p), SolveStatus::solved);
  EXPECT_EQ(dense.solve(p), SolveStatus::solved);
}

TEST(BadSettings, EveryFieldThrowsNamingIt) {
  const auto as_error = [](const std::function<void(ActiveSetSettings&)>& spoil) {
    ActiveSetSettings s;
    spoil(s);
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      EXPECT_THROW(ActiveSetSolver(10, s), std::invalid_argument);
      return std::string(e.what());
    }
    return std::string();
  };
  struct Case {
    const char* field;
    std::function<void(ActiveSetSettings&)> spoil;
  };
  const Case as_cases[] = {
      {"max_iterations", [](ActiveSetSettings& s) { s.max_iterations = 0; }},
      {"max_iterations", [](ActiveSetSettings& s) { s.max_iterations = -5; }},
      {"multiplier_tolerance", [](ActiveSetSettings& s) { s.multiplier_tolerance = kNaN; }},
      {"multiplier_tolerance", [](ActiveSetSettings& s) { s.multiplier_tolerance = -1e-9; }},
      {"step_tolerance", [](ActiveSetSettings& s) { s.step_tolerance = kInf; }},
      {"refinement_steps", [](ActiveSetSettings& s) { s.refinement_steps = -1; }},
      {"refinement_tolerance", [](ActiveSetSettings& s) { s.refinement_tolerance = kNaN; }},
      {"accuracy_tolerance", [](ActiveSetSettings& s) { s.accuracy_tolerance = 0.0; }},
      {"accuracy_tolerance", [](ActiveSetSettings& s) { s.accuracy_tolerance = kNaN; }},
      {"kkt_tolerance", [](ActiveSetSettings& s) { s.kkt_tolerance = -1.0; }},
      {"regularization", [](ActiveSetSettings& s) { s.regularization = 0.0; }},
      {"regularization", [](ActiveSetSettings& s) { s.regularization = kInf; }},
  };
  for (const Case& c : as_cases) {
    const std::string m = as_error(c.spoil);
    EXPECT_EQ(m.rfind(std::string("ActiveSetSettings.") + c.field + " = ", 0), 0u)
        << c.field << ": \"" << m << "\"";
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_THROW(ActiveSetSolver(0), std::invalid_argument);
  EXPECT_THROW(ActiveSetSolver(-3), std::invalid_argument);

  struct DenseCase {
    const char* field;
    std::function<void(DenseSettings&)> spoil;
  };
  const DenseCase dense_cases[] = {
      {"max_iterations", [](DenseSettings& s) { s.max_iterations = 0; }},
      {"feasibility_tolerance", [](DenseSettings& s) { s.feasibility_tolerance = kNaN; }},
      {"feasibility_tolerance", [](DenseSettings& s) { s.feasibility_tolerance = -1.0; }},
      {"dependence_tolerance", [](DenseSettings& s) { s.dependence_tolerance = 1.0; }},
      {"dependence_tolerance", [](DenseSettings& s) { s.dependence_tolerance = kNaN; }},
      {"refinement_steps", [](DenseSettings& s) { s.refinement_steps = -1; }},
      {"refinement_steps", [](DenseSettings& s) { s.refinement_steps = 101; }},
  };
  for (const DenseCase& c : dense_cases) {
    DenseSettings s;
    c.spoil(s);
    std::string m;
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      m = e.what();
    }
    EXPECT_EQ(m.rfind(std::string("DenseSettings.") + c.field + " = ", 0), 0u)
        << c.field << ": \"" << m << "\"";
    EXPECT_THROW(DenseSolver(10, s), std::invalid_argument) << c.field;
  }
  EXPECT_THROW(DenseSolver(0), std::invalid_argument);
  // The sparse solvers: at most ProblemLimits::max_samples, refused before allocating.
  const int too_many = ProblemLimits{}.max_samples + 1;
  for (int solver = 0; solver < 2; ++solver) {
    try {
      if (solver == 0) {
        ActiveSetSolver s(too_many);
      } else {
        InteriorPointSolver s(too_many);
      }
      ADD_FAILURE() << "solver " << solver << " accepted max_samples = " << too_many;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("max_samples = 100001: must lie in [1, 100000]"),
                std::string::npos)
          << e.what();
    }
  }
  // Above the documented maximum (its matrices grow like N^2): refused before allocating.
  try {
    DenseSolver too_big(DenseSolver::kMaxSamples + 1);
    ADD_FAILURE() << "DenseSolver(2001) was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("DenseSolver max_samples = 2001: must be in [1, 2000]", 0),
              0u)
        << e.what();
  }
}

// Hot-start input of the wrong size or full of garbage: the guess is a hint, never trusted.
TEST(BadHotStart, WrongSizesAndGarbageGiveTheColdOptimum) {
  const Problem p = good();
  ActiveSetSolver solver(64);
  ASSERT_EQ(solver.solve(p), SolveStatus::solved);
  const Solution cold = solver.solution();
  const double cold_objective = objective(p, cold);

  Solution nan_guess = cold;
  nan_guess.state.setConstant(kNaN);
  Solution inf_guess = cold;
  inf_guess.state.setConstant(kInf);
  Solution short_guess;
  short_guess.resize(3);
  Solution long_guess;
  long_guess.resize(60);
  long_guess.state.setConstant(1e300);
  ActiveSet garbage;
  garbage.reset(p.size());
  for (std::size_t i = 0; i < garbage.state.size(); ++i)
    garbage.state[i] = static_cast<BoundState>(i % 5 == 4 ? 7 : i % 3);  // 7: no such state
  ActiveSet too_long;
  too_long.reset(200);
  for (BoundState& b : too_long.state) b = BoundState::upper;
  ActiveSet too_short;
  too_short.reset(2);
  too_short.at(1, 0) = BoundState::lower;

  const struct {
    const char* name;
    const ActiveSet* set;
    const Solution* guess;
  } cases[] = {
      {"NaN guess", &garbage, &nan_guess},   {"inf guess", &too_long, &inf_guess},
      {"short guess", &too_short, &short_guess}, {"long guess", &garbage, &long_guess},
      {"empty set", &too_short, nullptr},
  };
  for (const auto& c : cases) {
    ASSERT_EQ(solver.solve(p, *c.set, c.guess), SolveStatus::solved) << c.name;
    const Solution& s = solver.solution();
    EXPECT_TRUE(s.state.allFinite() && s.jerk.allFinite()) << c.name;
    EXPECT_LE(compute_kkt_residuals(p, s).max_relative(), 1e-9) << c.name;
    // A strictly convex QP has one optimum: the objective of the cold solve.
    EXPECT_NEAR(objective(p, s), cold_objective, 1e-9 * std::abs(cold_objective)) << c.name;
  }
}

}  // namespace
}  // namespace zmpc
