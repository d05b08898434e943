// The JSON problem reader and the problem / solution writers (docs/io.md).

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "random_problem.hpp"
#include "zmpc/io/problem_json.hpp"
#include "zmpc/io/solve.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"

namespace zmpc {
namespace {

using json = nlohmann::json;

// Bitwise equality of doubles (so that -0.0 != 0.0 and a changed last bit fails).
bool same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same(const Vector2& a, const Vector2& b) { return same(a.x(), b.x()) && same(a.y(), b.y()); }

void expect_same_problem(const Problem& a, const Problem& b) {
  EXPECT_TRUE(same(a.weights.zmp, b.weights.zmp));
  EXPECT_TRUE(same(a.weights.velocity, b.weights.velocity));
  EXPECT_TRUE(same(a.weights.acceleration, b.weights.acceleration));
  EXPECT_TRUE(same(a.weights.jerk, b.weights.jerk));
  EXPECT_TRUE(same(a.initial.h, b.initial.h));
  EXPECT_TRUE(same(a.initial.zmp, b.initial.zmp));
  EXPECT_TRUE(same(a.initial.velocity, b.initial.velocity));
  EXPECT_TRUE(same(a.initial.acceleration, b.initial.acceleration));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.preview.size(); ++i) {
    const PreviewSample &p = a.preview[i], &q = b.preview[i];
    EXPECT_TRUE(same(p.T, q.T) && same(p.h, q.h) && same(p.theta, q.theta)) << "sample " << i;
    EXPECT_TRUE(same(p.zmp_ref, q.zmp_ref)) << "sample " << i;
    EXPECT_TRUE(same(p.zmp_min, q.zmp_min)) << "sample " << i;
    EXPECT_TRUE(same(p.zmp_max, q.zmp_max)) << "sample " << i;
  }
}

TEST(ProblemJson, RoundTripIsExact) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    test::RandomProblemOptions options;
    options.samples = 1 + static_cast<int>(seed * 7 % 120);
    options.push = 0.3;
    options.outside = 0.2;
    Problem p = test::random_problem(seed, options);
    // Values that stress the number format: tiny, huge-but-valid, negative zero, and
    // unbounded components (written as null).
    p.initial.velocity.x() = -0.0;
    p.initial.acceleration.y() = 1e-300;
    p.preview[0].theta = 123456.789e-3;
    p.preview.back().zmp_min.x() = -INFINITY;
    p.preview.back().zmp_max.y() = INFINITY;
    for (const int indent : {2, -1}) {
      const std::string text = problem_to_json(p, indent);
      const Problem q = problem_from_json(text);
      expect_same_problem(p, q);
      EXPECT_EQ(problem_to_json(q, indent), text);  // and the text is stable
    }
  }
}

TEST(ProblemJson, WriterLayout) {
  const Problem p = test::straight_walk(3);
  const std::string text = problem_to_json(p);
  // One sample a line, one line for the whole document with indent < 0.
  EXPECT_NE(text.find("\n    {\"T\": 0.1, "), std::string::npos) << text;
  const std::string flat = problem_to_json(p, -1);
  EXPECT_EQ(flat.find('\n'), flat.size() - 1);
  // The format of issue 2: every key present.
  const json doc = json::parse(text);
  for (const char* key : {"zmp", "velocity", "acceleration", "jerk"})
    EXPECT_TRUE(doc["weights"].contains(key)) << key;
  for (const char* key : {"h", "zmp", "velocity", "acceleration"})
    EXPECT_TRUE(doc["initial_state"].contains(key)) << key;
  ASSERT_EQ(doc["preview"].size(), 3u);
  for (const char* key : {"T", "h", "theta", "zmp_ref", "zmp_min", "zmp_max"})
    EXPECT_TRUE(doc["preview"][1].contains(key)) << key;
}

// A valid document for the error tests to break.
json good_document() { return json::parse(problem_to_json(test::straight_walk(8))); }

TEST(ProblemJson, ComInsteadOfZmp) {
  json doc = good_document();
  doc["initial_state"].erase("zmp");
  doc["initial_state"]["com"] = {0.01, -0.02};
  doc["initial_state"]["acceleration"] = {0.3, -0.7};
  const double h = doc["initial_state"]["h"].get<double>();
  const Problem p = problem_from_json(doc.dump());
  // z = c - h * cddot, eq. (1.1).
  EXPECT_DOUBLE_EQ(p.initial.zmp.x(), 0.01 - h * 0.3);
  EXPECT_DOUBLE_EQ(p.initial.zmp.y(), -0.02 - h * -0.7);
  EXPECT_TRUE(same(p.initial.zmp, InitialState::from_com(h, {0.01, -0.02}, {0.0, 0.0},
                                                         {0.3, -0.7}).zmp));
}

TEST(ProblemJson, NullBoundsAreUnbounded) {
  json doc = good_document();
  doc["preview"][2]["zmp_min"] = {nullptr, -0.1};
  doc["preview"][2]["zmp_max"] = {0.2, nullptr};
  const Problem p = problem_from_json(doc.dump());
  EXPECT_EQ(p.preview[2].zmp_min.x(), -INFINITY);
  EXPECT_EQ(p.preview[2].zmp_max.y(), INFINITY);
  EXPECT_EQ(p.preview[2].zmp_min.y(), -0.1);
}

TEST(ProblemJson, IntegersAreNumbers) {
  json doc = good_document();
  doc["weights"]["zmp"] = 2000;  // an integer literal
  doc["preview"][0]["theta"] = -1;
  const Problem p = problem_from_json(doc.dump());
  EXPECT_EQ(p.weights.zmp, 2000.0);
  EXPECT_EQ(p.preview[0].theta, -1.0);
}

// The message of the invalid_argument thrown for `text`, or "" if none was thrown.
std::string error_of(const std::string& text, const ProblemLimits& limits = {}) {
  try {
    problem_from_json(text, limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

struct BadCase {
  const char* name;
  std::function<void(json&)> edit;
  const char* message;  // must appear in the error, which must start with it when exact
};

TEST(ProblemJson, BadDocumentsNameTheField) {
  const BadCase cases[] = {
      // N = 0 (check_problem's message).
      {"empty preview", [](json& d) { d["preview"] = json::array(); }, "preview.size = 0: "},
      // Semantic checks come from check_problem().
      {"T negative", [](json& d) { d["preview"][3]["T"] = -0.01; }, "preview[3].T = -0.01"},
      {"T zero", [](json& d) { d["preview"][3]["T"] = 0; }, "preview[3].T = 0: "},
      {"h zero", [](json& d) { d["preview"][5]["h"] = 0.0; }, "preview[5].h = 0: "},
      {"h0 negative", [](json& d) { d["initial_state"]["h"] = -0.08; },
       "initial_state.h = -0.08"},
      // T^3/6 = h T: h = T^2/6 makes b1 vanish. (Values exact in binary, so that any
      // printf precision shows them the same.)
      {"b1 zero",
       [](json& d) {
         d["preview"][2]["T"] = 0.0625;
         d["preview"][2]["h"] = 0.0625 * 0.0625 / 6.0;
       },
       "preview[2].T = 0.0625: T^3/6 - h*T is (nearly) zero"},
      {"min above max",
       [](json& d) {
         d["preview"][4]["zmp_min"] = {-0.125, 0.25};
         d["preview"][4]["zmp_max"] = {0.125, 0.125};
       },
       "preview[4].zmp_min.y = 0.25: "},
      {"min equals max",
       [](json& d) {
         d["preview"][4]["zmp_min"] = {0.125, 0.0};
         d["preview"][4]["zmp_max"] = {0.125, 0.25};
       },
       "preview[4].zmp_min.x = 0.125: "},
      {"negative weight", [](json& d) { d["weights"]["jerk"] = -1.0; }, "weights.jerk = -1"},
      // Sizes.
      {"short vector", [](json& d) { d["preview"][2]["zmp_ref"] = {0.1}; },
       "preview[2].zmp_ref: expected an array of 2 numbers, got an array of 1 element"},
      {"long vector", [](json& d) { d["preview"][2]["zmp_min"] = {0.1, 0.2, 0.3}; },
       "preview[2].zmp_min: expected an array of 2 numbers or nulls (null: unbounded), got an "
       "array of more than 2 elements"},
      {"empty vector", [](json& d) { d["initial_state"]["velocity"] = json::array(); },
       "initial_state.velocity: expected an array of 2 numbers, got an array of 0 elements"},
      // Missing keys.
      {"missing weight", [](json& d) { d["weights"].erase("jerk"); },
       "weights.jerk: required key is missing"},
      {"missing T", [](json& d) { d["preview"][6].erase("T"); },
       "preview[6].T: required key is missing"},
      {"missing theta", [](json& d) { d["preview"][0].erase("theta"); },
       "preview[0].theta: required key is missing"},
      {"missing zmp and com", [](json& d) { d["initial_state"].erase("zmp"); },
       "initial_state.zmp: required key is missing (or com)"},
      {"missing preview", [](json& d) { d.erase("preview"); },
       "preview: required key is missing"},
      {"missing weights", [](json& d) { d.erase("weights"); },
       "weights: required key is missing"},
      {"zmp and com",
       [](json& d) { d["initial_state"]["com"] = {0.0, 0.0}; },
       "initial_state: give either zmp or com, not both"},
      // Unknown keys.
      {"typo in a weight", [](json& d) { d["weights"]["jrek"] = 1.0; },
       "weights.jrek: unknown key (expected one of: zmp, velocity, acceleration, jerk)"},
      {"unknown top-level key", [](json& d) { d["comment"] = "hi"; },
       "comment: unknown key (expected one of: weights, initial_state, preview, footsteps)"},
      {"unknown sample key", [](json& d) { d["preview"][7]["Theta"] = 0.0; },
       "preview[7].Theta: unknown key"},
      {"odd key", [](json& d) { d["weights"]["a b\n"] = 0.0; },
       "weights.\"a b\\n\": unknown key"},
      // Wrong types.
      {"string number", [](json& d) { d["preview"][1]["T"] = "0.02"; },
       "preview[1].T: expected a number, got \"0.02\""},
      {"string vector", [](json& d) { d["preview"][3]["zmp_min"] = "abc"; },
       "preview[3].zmp_min: expected an array of 2 numbers or nulls (null: unbounded), "
       "got \"abc\""},
      {"null number", [](json& d) { d["preview"][1]["h"] = nullptr; },
       "preview[1].h: expected a number, got null"},
      {"bool number", [](json& d) { d["weights"]["zmp"] = true; },
       "weights.zmp: expected a number, got true"},
      {"null in a reference", [](json& d) { d["preview"][0]["zmp_ref"] = {0.0, nullptr}; },
       "preview[0].zmp_ref.y: expected a number, got null"},
      {"string in bounds", [](json& d) { d["preview"][0]["zmp_max"] = {"x", 0.1}; },
       "preview[0].zmp_max.x: expected a number or null (unbounded), got \"x\""},
      {"array for number", [](json& d) { d["preview"][0]["T"] = {{{0.02}}}; },
       "preview[0].T: expected a number, got an array"},
      {"object for vector", [](json& d) { d["initial_state"]["velocity"] = {{"x", 0.0}}; },
       "initial_state.velocity: expected an array of 2 numbers, got an object"},
      {"array for weights", [](json& d) { d["weights"] = {1, 2, 3, 4}; },
       "weights: expected an object, got an array"},
      {"object for preview", [](json& d) { d["preview"] = json::object(); },
       "preview: expected an array of samples, got an object"},
      {"number for sample", [](json& d) { d["preview"][2] = 5; },
       "preview[2]: expected an object (one preview sample), got 5"},
      {"top-level array", [](json& d) { d = json::array({1}); },
       "top level: expected an object, got an array"},
      {"top-level number", [](json& d) { d = 3.5; }, "top level: expected an object, got 3.5"},
      {"long string", [](json& d) { d["preview"][0]["h"] = std::string(1000, 'a'); },
       "preview[0].h: expected a number, got \"aaaa"},
  };
  for (const BadCase& c : cases) {
    json doc = good_document();
    c.edit(doc);
    const std::string message = error_of(doc.dump());
    EXPECT_EQ(message.rfind(c.message, 0), 0u)
        << c.name << ": got \"" << message << "\", wanted it to start with \"" << c.message
        << "\"";
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.name;
    EXPECT_LT(message.size(), 200u) << c.name << ": " << message;
  }
}

TEST(ProblemJson, BadTextNamesTheField) {
  const std::string good = good_document().dump();
  struct TextCase {
    std::string text, message;
  };
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  const TextCase cases[] = {
      // JSON has no NaN or inf; a literal that overflows a double reads as inf.
      {replace("\"T\":0.1", "\"T\":1e999"), "preview[0].T = 1e999: must be finite"},
      {replace("\"zmp_min\":[-0.045", "\"zmp_min\":[-1e999"),
       "preview[0].zmp_min.x = -1e999: must be finite"},
      {replace("\"jerk\":1.0", "\"jerk\":1e400"), "weights.jerk = 1e400: must be finite"},
      {replace("\"T\":0.1", "\"T\":NaN"), "invalid JSON at line 1, column "},
      {replace("\"T\":0.1", "\"T\":0.1,\"T\":0.2"), "preview[0].T: duplicate key"},
      {"", "invalid JSON: the input is empty"},
      {" \n\t ", "invalid JSON: the input is empty"},
      {"{\"weights\": {\"zmp\": 1,\n  \"jerk\" 2}}",
       "invalid JSON at line 2, column 10 (near weights.jerk): syntax error"},
      {"[[[[[[[[[[[[[[[[[[[[", "top level: expected an object, got an array"},
      {"{\"preview\": [{\"zmp_ref\": [[[[[[[[[[[[",
       "preview[0].zmp_ref.x: expected a number, got an array"},
  };
  for (const TextCase& c : cases) {
    const std::string message = error_of(c.text);
    EXPECT_EQ(message.rfind(c.message, 0), 0u)
        << "got \"" << message << "\", wanted it to start with \"" << c.message << "\"";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(ProblemJson, TruncatedTextIsInvalidJson) {
  const std::string text = problem_to_json(test::straight_walk(5));
  const std::size_t end = text.rfind('}');
  EXPECT_EQ(error_of(text.substr(0, 0)), "invalid JSON: the input is empty");
  for (std::size_t cut = 1; cut < end; cut += 7) {
    const std::string message = error_of(text.substr(0, cut));
    EXPECT_EQ(message.rfind("invalid JSON at line ", 0), 0u) << cut << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_LE(message.size(), 320u) << message;
  }
}

TEST(ProblemJson, RandomByteFlipsNeverCrash) {
  // Every corrupted document either reads as a valid problem or throws invalid_argument.
  const std::string text = problem_to_json(test::straight_walk(4), -1);
  std::mt19937 rng(7);
  const char alphabet[] = "{}[],:\"0123456789.-+eE nul tr fas\\x";
  int rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string t = text;
    for (int flips = 1 + static_cast<int>(rng() % 3); flips > 0; --flips)
      t[rng() % t.size()] = alphabet[rng() % (sizeof alphabet - 1)];
    try {
      const Problem p = problem_from_json(t);
      EXPECT_TRUE(check_problem(p).ok);
    } catch (const std::invalid_argument& e) {
      ++rejected;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(rejected, 1000);
}

TEST(ProblemJson, SampleLimitIsCheckedWhileParsing) {
  ProblemLimits limits;
  limits.max_samples = 5;
  EXPECT_EQ(error_of(good_document().dump(), limits), "preview: more than 5 samples (max_samples)");
  limits.max_samples = 8;
  EXPECT_EQ(error_of(good_document().dump(), limits), "");
}

TEST(ProblemJson, OversizedInputIsRefused) {
  const std::string huge(kMaxJsonBytes + 1, ' ');
  EXPECT_EQ(error_of(huge).find("input of "), 0u);
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("zmpc_io_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static void write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  }
  std::filesystem::path dir_;
};

using ProblemFile = TempDir;

TEST_F(ProblemFile, ReadsAndPrefixesTheFileName) {
  const Problem p = test::straight_walk(6);
  write(path("good.json"), problem_to_json(p));
  expect_same_problem(read_problem_file(path("good.json")), p);

  json doc = good_document();
  doc["preview"][3]["T"] = -0.01;
  write(path("bad.json"), doc.dump());
  try {
    read_problem_file(path("bad.json"));
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path("bad.json") + ": preview[3].T = -0.01", 0), 0u)
        << e.what();
  }
}

TEST_F(ProblemFile, UnreadableFiles) {
  auto message = [](const std::string& file) {
    try {
      read_problem_file(file);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(path("missing.json")),
            path("missing.json") + ": cannot open: No such file or directory");
  EXPECT_EQ(message(dir_.string()), dir_.string() + ": cannot read: Is a directory");
  write(path("big.json"), std::string(1000, ' '));
  try {
    read_text_file(path("big.json"), 999);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path("big.json") + ": larger than the limit of 999 bytes");
  }
  EXPECT_EQ(read_text_file(path("big.json"), 1000).size(), 1000u);
}

TEST_F(ProblemFile, WriteIsAtomic) {
  const std::string out = path("out.json");
  write(out, "old");
  write_text_file(out, "new content\n");
  EXPECT_EQ(read_text_file(out), "new content\n");
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
  // A write that cannot happen leaves nothing behind.
  const std::string bad = path("no_such_dir/out.json");
  EXPECT_THROW(write_text_file(bad, "x"), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(bad));
  EXPECT_FALSE(std::filesystem::exists(bad + ".tmp"));
  // A directory in the way: the tmp file is written, the rename fails, the tmp is removed.
  std::filesystem::create_directories(path("taken.json"));
  EXPECT_THROW(write_text_file(path("taken.json"), "x"), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path("taken.json.tmp")));
}

// PATH.tmp that is not a regular file is not ours: a FIFO would block the write, a symlink
// would be renamed to PATH (and its target written).
TEST_F(ProblemFile, WriteRefusesATmpThatIsNotARegularFile) {
  namespace fs = std::filesystem;
  write(path("target"), "keep");
  fs::create_symlink("target", path("link.json.tmp"));
  ASSERT_EQ(::mkfifo(path("fifo.json.tmp").c_str(), 0600), 0);
  for (const char* name : {"link.json", "fifo.json"}) {
    try {
      write_text_file(path(name), "x");
      ADD_FAILURE() << name << ": no error";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()),
                path(name) + ".tmp: exists and is not a regular file: not replaced");
    }
    EXPECT_FALSE(fs::exists(fs::symlink_status(path(name))));
  }
  EXPECT_EQ(read_text_file(path("target")), "keep");
  EXPECT_TRUE(fs::is_symlink(path("link.json.tmp")));
  EXPECT_TRUE(fs::is_fifo(path("fifo.json.tmp")));
}

// A solution that is not a solver's: random jerks integrated through the dynamics (so the
// dynamics residual is rounding only), random multipliers.
Solution simulated_solution(const Problem& p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Solution s;
  s.resize(p.size());
  Vector6 x = p.initial.stacked();
  for (int k = 0; k < p.size(); ++k) {
    s.jerk.col(k) = Vector2(normal(rng), normal(rng));
    x = p.dynamics(k).A6() * x + p.dynamics(k).B6() * s.jerk.col(k);
    s.state.col(k) = x;
    for (int i = 0; i < 6; ++i) s.dynamics_multiplier(i, k) = normal(rng);
    s.bound_multiplier.col(k) = Vector2(normal(rng), normal(rng));
  }
  return s;
}

TEST(SolutionJson, SamplesHoldJerkAndTheStateReached) {
  test::RandomProblemOptions options;
  options.samples = 40;
  const Problem p = test::random_problem(3, options);
  const Solution s = simulated_solution(p, 11);
  SolveInfo info;
  info.status = SolveStatus::iteration_limit;
  info.iterations = 17;
  info.added = 12;
  info.removed = 3;
  info.active_set_size = 9;
  info.objective = -1.0;  // not what is written: the objective is recomputed
  info.solve_time_us = 12.5;
  info.message = "test message";
  const json doc = json::parse(solution_to_json(p, s, info, "as"));

  EXPECT_EQ(doc["status"], "iteration_limit");
  EXPECT_EQ(doc["solver"], "as");
  EXPECT_EQ(doc["iterations"], 17);
  EXPECT_EQ(doc["added"], 12);
  EXPECT_EQ(doc["removed"], 3);
  EXPECT_EQ(doc["active_set_size"], 9);
  EXPECT_EQ(doc["time_us"].get<double>(), 12.5);
  EXPECT_EQ(doc["message"], "test message");
  // Recomputed from the problem, written exactly.
  EXPECT_TRUE(same(doc["objective"].get<double>(), objective(p, s)));
  const KktResiduals kkt = compute_kkt_residuals(p, s);
  EXPECT_TRUE(same(doc["kkt"]["stationarity"].get<double>(), kkt.stationarity));
  EXPECT_TRUE(same(doc["kkt"]["dynamics"].get<double>(), kkt.dynamics));
  EXPECT_TRUE(same(doc["kkt"]["bound_violation"].get<double>(), kkt.bound_violation));
  EXPECT_TRUE(same(doc["kkt"]["complementarity"].get<double>(), kkt.complementarity));
  EXPECT_TRUE(same(doc["kkt"]["stationarity_relative"].get<double>(),
                   kkt.stationarity_relative));
  EXPECT_TRUE(same(doc["kkt"]["dynamics_relative"].get<double>(), kkt.dynamics_relative));
  EXPECT_LT(kkt.dynamics_relative, 1e-12);  // the simulated states obey the dynamics

  ASSERT_EQ(doc["samples"].size(), 40u);
  Vector6 x = p.initial.stacked();
  for (int k = 0; k < 40; ++k) {
    const json& e = doc["samples"][static_cast<std::size_t>(k)];
    auto vec = [&](const char* key) {
      return Vector2(e[key][0].get<double>(), e[key][1].get<double>());
    };
    const Vector2 jerk = vec("jerk");
    EXPECT_TRUE(same(jerk, s.jerk.col(k)));
    // Entry k: the state reached at sample k+1 from the state at k with jerk u_k.
    x = p.dynamics(k).A6() * x + p.dynamics(k).B6() * jerk;
    EXPECT_TRUE(same(vec("zmp"), Vector2(x(0), x(3)))) << k;
    EXPECT_TRUE(same(vec("velocity"), Vector2(x(1), x(4)))) << k;
    EXPECT_TRUE(same(vec("acceleration"), Vector2(x(2), x(5)))) << k;
    // c = z + h_{k+1} cddot, eq. (1.2).
    const double h = p.preview[static_cast<std::size_t>(k)].h;
    EXPECT_TRUE(same(vec("com"), Vector2(x(0) + h * x(2), x(3) + h * x(5)))) << k;
  }
}

TEST(SolutionJson, NonFiniteNumbersAreNull) {
  const Problem p = test::straight_walk(3);
  Solution s = simulated_solution(p, 1);
  s.state(0, 1) = NAN;
  SolveInfo info;
  info.status = SolveStatus::numerical_failure;
  const json doc = json::parse(solution_to_json(p, s, info, "as", -1));
  EXPECT_TRUE(doc["samples"][1]["zmp"][0].is_null());
  EXPECT_TRUE(doc["samples"][1]["com"][0].is_null());
  EXPECT_FALSE(doc.contains("message"));
}

TEST(SolutionJson, SizeMismatchIsAnError) {
  const Problem p = test::straight_walk(5);
  Solution s;
  s.resize(4);
  EXPECT_THROW(solution_to_json(p, s, SolveInfo{}, "as"), std::invalid_argument);
}

// `zmpc solve --no-guess`: the request reaches ActiveSetSettings::guess_violation_peaks. The
// table's "as" gives what an ActiveSetSolver with the same setting gives, the same bits and
// iterations, and the two settings the same optimum; the problems bind heavily, so without
// the guess some take more iterations (otherwise the comparison would prove nothing).
TEST(SolverTable, NoGuessRequestReachesTheActiveSetSettings) {
  const SolverEntry* as = find_solver_entry("as");
  ASSERT_NE(as, nullptr);
  ASSERT_TRUE(as->takes_guess);
  EXPECT_FALSE(find_solver_entry("ip")->takes_guess);
  EXPECT_FALSE(find_solver_entry("dense")->takes_guess);
  test::RandomProblemOptions options;
  options.outside = 0.5;
  int more = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Problem p = test::random_problem(seed, options);
    double objective[2] = {};
    int iterations[2] = {};
    for (const bool guess : {true, false}) {
      SolveRequest request;
      request.guess_violation_peaks = guess;
      SolverRun run;
      as->solve(p, request, run);
      ASSERT_EQ(run.info.status, SolveStatus::solved) << "seed " << seed;
      ActiveSetSettings settings;
      settings.guess_violation_peaks = guess;
      ActiveSetSolver direct(p.size(), settings);
      ASSERT_EQ(direct.solve(p), SolveStatus::solved);
      EXPECT_EQ(run.info.iterations, direct.info().iterations) << "seed " << seed;
      EXPECT_EQ(run.info.objective, direct.info().objective) << "seed " << seed;
      objective[guess ? 0 : 1] = run.info.objective;
      iterations[guess ? 0 : 1] = run.info.iterations;
    }
    EXPECT_NEAR(objective[1], objective[0], 1e-9 * std::max(1.0, std::abs(objective[0])))
        << "seed " << seed;
    more += iterations[1] > iterations[0];
  }
  EXPECT_GT(more, 0);
}

}  // namespace
}  // namespace zmpc
