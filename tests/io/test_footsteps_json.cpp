// Footstep variables in the JSON files (docs/io.md, "Footstep variables"): exact round trips,
// strict reading with the path and value in every message, and the solution's footsteps.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "random_problem.hpp"
#include "zmpc/io/problem_json.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/dense.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc {
namespace {

using json = nlohmann::json;

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same(const Vector2& a, const Vector2& b) { return same(a.x(), b.x()) && same(a.y(), b.y()); }

Problem footstep_problem(std::uint64_t seed, int n, int count) {
  test::RandomProblemOptions o;
  o.samples = n;
  o.push = 0.5;
  o.outside = 0.2;
  return test::with_random_footsteps(test::random_problem(seed, o), seed, count);
}

// The shares of a sample, compared as a set of (index, share): the writer lists the used
// entries first.
void expect_same_shares(const PreviewSample& a, const PreviewSample& b, std::size_t k) {
  int used_a = 0, used_b = 0;
  for (const FootstepShare& f : a.footsteps) used_a += f.index >= 0;
  for (const FootstepShare& f : b.footsteps) used_b += f.index >= 0;
  EXPECT_EQ(used_a, used_b) << "sample " << k;
  for (const FootstepShare& f : a.footsteps) {
    if (f.index < 0) continue;
    bool found = false;
    for (const FootstepShare& g : b.footsteps) found = found || (g.index == f.index &&
                                                                 same(g.share, f.share));
    EXPECT_TRUE(found) << "sample " << k << " footstep " << f.index;
  }
}

TEST(FootstepsJson, RoundTripIsExact) {
  int shares_seen = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const int count = 1 + static_cast<int>(seed % 3);
    Problem p = footstep_problem(seed, 1 + static_cast<int>(seed * 7 % 120), count);
    p.footsteps[0].shift_min.x() = -INFINITY;  // unbounded components are written as null
    p.footsteps[0].shift_max.y() = INFINITY;
    p.footsteps.back().theta = -0.0;
    for (const int indent : {2, -1}) {
      const std::string text = problem_to_json(p, indent);
      const Problem q = problem_from_json(text);
      ASSERT_EQ(q.footstep_count(), p.footstep_count());
      for (std::size_t i = 0; i < p.footsteps.size(); ++i) {
        EXPECT_TRUE(same(p.footsteps[i].weight, q.footsteps[i].weight)) << i;
        EXPECT_TRUE(same(p.footsteps[i].theta, q.footsteps[i].theta)) << i;
        EXPECT_TRUE(same(p.footsteps[i].shift_min, q.footsteps[i].shift_min)) << i;
        EXPECT_TRUE(same(p.footsteps[i].shift_max, q.footsteps[i].shift_max)) << i;
      }
      ASSERT_EQ(q.size(), p.size());
      for (std::size_t k = 0; k < p.preview.size(); ++k) {
        expect_same_shares(p.preview[k], q.preview[k], k);
        EXPECT_TRUE(same(p.preview[k].zmp_min, q.preview[k].zmp_min));
        shares_seen += p.preview[k].footsteps[0].index >= 0;
      }
      EXPECT_EQ(problem_to_json(q, indent), text);  // the text is stable
    }
  }
  EXPECT_GT(shares_seen, 100);
}

TEST(FootstepsJson, WithoutFootstepsNothingIsWritten) {
  const std::string text = problem_to_json(test::straight_walk(4));
  EXPECT_EQ(text.find("footsteps"), std::string::npos) << text;
  EXPECT_EQ(problem_from_json(text).footstep_count(), 0);
}

TEST(FootstepsJson, WriterLayoutAndKeys) {
  const Problem p = footstep_problem(3, 30, 2);
  const std::string text = problem_to_json(p);
  const json doc = json::parse(text);
  ASSERT_EQ(doc["footsteps"].size(), 2u);
  for (const char* key : {"weight", "theta", "shift_min", "shift_max"})
    EXPECT_TRUE(doc["footsteps"][0].contains(key)) << key;
  // A governed sample carries its shares; an ungoverned one none.
  int with = 0, without = 0;
  for (std::size_t k = 0; k < p.preview.size(); ++k) {
    const bool governed = p.preview[k].footsteps[0].index >= 0;
    EXPECT_EQ(doc["preview"][k].contains("footsteps"), governed) << k;
    (governed ? with : without) += 1;
    if (governed) {
      EXPECT_EQ(doc["preview"][k]["footsteps"][0]["index"].get<int>(),
                p.preview[k].footsteps[0].index);
      EXPECT_TRUE(doc["preview"][k]["footsteps"][0]["index"].is_number_integer());
    }
  }
  EXPECT_GT(with, 0);
  EXPECT_GT(without, 0);
  // One footstep variable a line, and one sample (with its shares) a line.
  EXPECT_NE(text.find("\n    {\"weight\": "), std::string::npos) << text;
  for (std::size_t k = 0; k < p.preview.size(); ++k)
    if (p.preview[k].footsteps[0].index >= 0) {
      const std::string line = "{\"index\": " + std::to_string(p.preview[k].footsteps[0].index);
      EXPECT_NE(text.find(line), std::string::npos);
      break;
    }
}

json good_document() { return json::parse(problem_to_json(footstep_problem(5, 20, 2))); }

std::string error_of(const std::string& text, const ProblemLimits& limits = {}) {
  try {
    problem_from_json(text, limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Index of a sample of good_document() that has a share, and one that has none.
std::size_t governed_sample(const json& doc) {
  for (std::size_t k = 0; k < doc["preview"].size(); ++k)
    if (doc["preview"][k].contains("footsteps")) return k;
  ADD_FAILURE() << "no governed sample";
  return 0;
}

TEST(FootstepsJson, StrictReading) {
  const json base = good_document();
  ASSERT_EQ(error_of(base.dump()), "");
  const std::size_t g = governed_sample(base);
  const std::string gs = "preview[" + std::to_string(g) + "]";
  struct Case {
    std::function<void(json&)> edit;
    std::string message;
  };
  const Case cases[] = {
      {[](json& d) { d["footsteps"][1]["wieght"] = 1; },
       "footsteps[1].wieght: unknown key (expected one of: weight, theta, shift_min, "
       "shift_max)"},
      {[](json& d) { d["footsteps"][0].erase("theta"); },
       "footsteps[0].theta: required key is missing"},
      {[](json& d) { d["footsteps"][0]["weight"] = "big"; },
       "footsteps[0].weight: expected a number, got \"big\""},
      {[](json& d) { d["footsteps"][0]["weight"] = -3.0; },
       "footsteps[0].weight = -3: must be positive (and at most max_weight)"},
      {[](json& d) { d["footsteps"][1]["shift_min"] = {0.1, -0.1}; },
       "footsteps[1].shift_min.x = 0.10000000000000001: must be <= 0 (the planned position "
       "must be allowed)"},
      {[](json& d) { d["footsteps"][1]["shift_max"] = {0.1}; },
       "footsteps[1].shift_max: expected an array of 2 numbers or nulls (null: unbounded), "
       "got an array of 1 element"},
      {[](json& d) { d["footsteps"][1]["shift_max"] = {0.1, 0.2, 0.3}; },
       "footsteps[1].shift_max: expected an array of 2 numbers or nulls (null: unbounded), "
       "got an array of more than 2 elements"},
      {[](json& d) { d["footsteps"] = json::object(); },
       "footsteps: expected an array of footstep variables, got an object"},
      {[](json& d) { d["footsteps"][0] = 3; },
       "footsteps[0]: expected an object (one footstep variable), got 3"},
      {[&](json& d) { d["preview"][g]["footsteps"][0]["index"] = 1.5; },
       gs + ".footsteps[0].index = 1.5: must be an integer (a footstep index)"},
      {[&](json& d) { d["preview"][g]["footsteps"][0]["index"] = -1; },
       gs + ".footsteps[0].index = -1: must index a footstep variable (>= 0)"},
      {[&](json& d) { d["preview"][g]["footsteps"][0]["index"] = 2; },
       gs + ".footsteps[0].index = 2: must be -1 (none) or index a footstep variable"},
      {[&](json& d) { d["preview"][g]["footsteps"][0]["index"] = "0"; },
       gs + ".footsteps[0].index: expected a number, got \"0\""},
      {[&](json& d) { d["preview"][g]["footsteps"][0]["share"] = 1.5; },
       gs + ".footsteps[0].share = 1.5: must lie in (0, 1]"},
      {[&](json& d) { d["preview"][g]["footsteps"][0]["share"] = nullptr; },
       gs + ".footsteps[0].share: expected a number, got null"},
      {[&](json& d) { d["preview"][g]["footsteps"][0]["shar"] = 1; },
       gs + ".footsteps[0].shar: unknown key (expected one of: index, share)"},
      {[&](json& d) { d["preview"][g]["footsteps"][0].erase("share"); },
       gs + ".footsteps[0].share: required key is missing"},
      {[&](json& d) {
         d["preview"][g]["footsteps"] = json::array(
             {{{"index", 0}, {"share", 0.5}}, {{"index", 0}, {"share", 0.5}}});
       },
       gs + ".footsteps[1].index = 0: names the same footstep twice"},
      {[&](json& d) {
         d["preview"][g]["footsteps"] = json::array({{{"index", 0}, {"share", 0.2}},
                                                      {{"index", 1}, {"share", 0.2}},
                                                      {{"index", 1}, {"share", 0.2}}});
       },
       gs + ".footsteps: expected an array of at most 2 footstep shares, got an array of more "
            "than 2 elements"},
      {[&](json& d) { d["preview"][g]["footsteps"] = {{"index", 0}}; },
       gs + ".footsteps: expected an array of at most 2 footstep shares, got an object"},
      {[&](json& d) { d["preview"][g]["footsteps"][0] = json::array({0, 1}); },
       gs + ".footsteps[0]: expected an object (one footstep share), got an array"},
      {[](json& d) { d.erase("footsteps"); },
       ".footsteps[0].index = "},  // shares without variables: checked below (prefix varies)
  };
  for (const Case& c : cases) {
    json doc = base;
    c.edit(doc);
    const std::string got = error_of(doc.dump());
    EXPECT_NE(got, "") << c.message;
    EXPECT_NE(got.find(c.message), std::string::npos) << "got:      " << got
                                                       << "\nexpected: " << c.message;
  }
  // Duplicate keys (by text: json objects cannot hold them).
  std::string text = base.dump();
  const std::string key = "\"weight\":";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"weight\":1,");
  EXPECT_EQ(error_of(text), "footsteps[0].weight: duplicate key");
  // The footstep count limit stops the parser.
  ProblemLimits small;
  small.max_footsteps = 1;
  EXPECT_EQ(error_of(base.dump(), small), "footsteps: more than 1 footsteps (max_footsteps)");
  // An empty share list is the same as none.
  json doc = base;
  doc["preview"][0]["footsteps"] = json::array();
  EXPECT_EQ(error_of(doc.dump()), "");
}

TEST(FootstepsJson, NullShiftBoundsAreUnbounded) {
  json doc = good_document();
  doc["footsteps"][0]["shift_min"] = {nullptr, -0.1};
  doc["footsteps"][0]["shift_max"] = {0.2, nullptr};
  const Problem p = problem_from_json(doc.dump());
  EXPECT_EQ(p.footsteps[0].shift_min.x(), -INFINITY);
  EXPECT_EQ(p.footsteps[0].shift_max.y(), INFINITY);
  EXPECT_EQ(p.footsteps[0].shift_min.y(), -0.1);
}

TEST(FootstepsJson, SolutionCarriesTheFootsteps) {
  const Problem p = footstep_problem(9, 50, 2);
  DenseSolver solver(50, {}, 2);
  ASSERT_EQ(solver.solve(p), SolveStatus::solved) << solver.info().message;
  const Solution& s = solver.solution();
  const json doc = json::parse(solution_to_json(p, s, solver.info(), "dense"));
  ASSERT_EQ(doc["footsteps"].size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const json& f = doc["footsteps"][static_cast<std::size_t>(i)];
    auto vec = [&](const char* key) {
      return Vector2(f[key][0].get<double>(), f[key][1].get<double>());
    };
    EXPECT_TRUE(same(vec("shift"), s.footstep_shift.col(i)));
    EXPECT_TRUE(same(vec("multiplier"), s.footstep_multiplier.col(i)));
    const double c = std::cos(p.footsteps[i].theta), sn = std::sin(p.footsteps[i].theta);
    const Vector2 sh = s.footstep_shift.col(i);
    const Vector2 world(c * sh.x() - sn * sh.y(), sn * sh.x() + c * sh.y());
    EXPECT_NEAR((vec("world_shift") - world).cwiseAbs().maxCoeff(), 0.0, 1e-15);
  }
  // The KKT figures written include the footstep terms: a wrong shift shows in them.
  const KktResiduals kkt = compute_kkt_residuals(p, s);
  EXPECT_TRUE(same(doc["kkt"]["stationarity"].get<double>(), kkt.stationarity));
  EXPECT_LE(kkt.max_relative(), 1e-9);
  Solution moved = s;
  moved.footstep_shift(0, 0) += 0.01;
  const json bad = json::parse(solution_to_json(p, moved, solver.info(), "dense"));
  EXPECT_GT(bad["kkt"]["stationarity"].get<double>(), 1e-3);
  // Without footstep variables the key is absent.
  const Problem fixed = test::straight_walk(6);
  DenseSolver d(6);
  ASSERT_EQ(d.solve(fixed), SolveStatus::solved);
  EXPECT_FALSE(json::parse(solution_to_json(fixed, d.solution(), d.info(), "dense"))
                   .contains("footsteps"));
}

TEST(FootstepsJson, RejectedProblemWritesStatusAndMessage) {
  // A solver that rejects the problem before solving (here: no footstep capacity) leaves
  // a solution of another size; the file then holds the status and the message.
  const Problem p = footstep_problem(4, 30, 1);
  DenseSolver dense(30, {}, 0);
  EXPECT_EQ(dense.solve(p), SolveStatus::invalid_problem);
  ASSERT_NE(dense.solution().footstep_count(), p.footstep_count());
  const json doc = json::parse(solution_to_json(p, dense.solution(), dense.info(), "dense"));
  EXPECT_EQ(doc["status"], "invalid_problem");
  EXPECT_NE(doc["message"].get<std::string>().find("footsteps.size = 1"), std::string::npos)
      << doc.dump();
  EXPECT_FALSE(doc.contains("samples"));
  EXPECT_FALSE(doc.contains("kkt"));
  // A mismatch with another status is still an error.
  SolveInfo info;
  info.status = SolveStatus::solved;
  Solution wrong;
  wrong.resize(30);  // no footstep columns
  EXPECT_THROW(solution_to_json(p, wrong, info, "as"), std::invalid_argument);
}

// The interior-point solver takes footstep variables too: its file agrees with the dense one.
TEST(FootstepsJson, InteriorPointSolutionCarriesTheFootsteps) {
  const Problem p = footstep_problem(4, 30, 1);
  InteriorPointSolver ip(30);
  ASSERT_EQ(ip.solve(p), SolveStatus::solved) << ip.info().message;
  DenseSolver dense(30);
  ASSERT_EQ(dense.solve(p), SolveStatus::solved);
  const json a = json::parse(solution_to_json(p, ip.solution(), ip.info(), "ip"));
  const json b = json::parse(solution_to_json(p, dense.solution(), dense.info(), "dense"));
  ASSERT_EQ(a["footsteps"].size(), 1u);
  for (int c = 0; c < 2; ++c)
    EXPECT_NEAR(a["footsteps"][0]["shift"][c].get<double>(),
                b["footsteps"][0]["shift"][c].get<double>(), 1e-6);
}

}  // namespace
}  // namespace zmpc
