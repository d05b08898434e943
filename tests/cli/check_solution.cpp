// Checks a solution file written by `zmpc solve` against its problem file, from the written
// numbers alone (tests/cli/CMakeLists.txt):
//   check_solution PROBLEM.json SOLUTION.json [--approximate]
// - the document has every field of docs/io.md, status "solved", N samples (and one
//   "footsteps" entry per footstep variable, its shift within its limits);
// - the written trajectory obeys the dynamics from the initial state (eq. 1.3), keeps the ZMP
//   in its rectangles (moved by the written shifts, eq. 7.1), and com = zmp + h * acceleration
//   (eq. 1.2);
// - "objective" is f of eq. (2.1) (with 7.1) evaluated on the written trajectory;
// - the KKT figures are small (not with --approximate, the paper's mode that stops early).
// Exit code 0 when all holds, 1 with one line per failure otherwise.

#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "zmpc/io/problem_json.hpp"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  if (!ok) {
    std::printf("FAIL: %s\n", what.c_str());
    ++failures;
  }
}

zmpc::Vector2 vec(const nlohmann::json& v) {
  return {v.at(0).get<double>(), v.at(1).get<double>()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::printf("usage: check_solution PROBLEM.json SOLUTION.json [--approximate]\n");
    return 2;
  }
  const bool approximate = argc > 3 && std::string(argv[3]) == "--approximate";
  try {
    const zmpc::Problem p = zmpc::read_problem_file(argv[1]);
    const nlohmann::json doc = nlohmann::json::parse(zmpc::read_text_file(argv[2]));
    const int n = p.size();

    check(doc.at("status") == "solved", "status is " + doc.at("status").dump());
    check(doc.at("solver").is_string(), "solver is a string");
    for (const char* key : {"iterations", "added", "removed", "active_set_size"})
      check(doc.at(key).is_number_integer() && doc.at(key).get<int>() >= 0,
            std::string(key) + " is a non-negative integer");
    check(doc.at("time_us").get<double>() >= 0.0, "time_us >= 0");
    const nlohmann::json& kkt = doc.at("kkt");
    for (const char* key : {"stationarity", "dynamics", "bound_violation", "complementarity",
                            "stationarity_relative", "dynamics_relative"}) {
      const double v = kkt.at(key).get<double>();
      check(std::isfinite(v) && v >= 0.0, std::string("kkt.") + key + " is finite");
      std::printf("kkt.%s = %.3g\n", key, v);
    }
    if (!approximate) {
      // One tolerance for every figure: relative residuals for stationarity and dynamics,
      // absolute (in metres and multiplier units) for the bounds.
      check(kkt.at("stationarity_relative").get<double>() < 1e-9, "stationarity_relative");
      check(kkt.at("dynamics_relative").get<double>() < 1e-9, "dynamics_relative");
      check(kkt.at("bound_violation").get<double>() < 1e-9, "bound_violation");
      check(kkt.at("complementarity").get<double>() < 1e-9, "complementarity");
    }

    const nlohmann::json& samples = doc.at("samples");
    check(samples.is_array() && static_cast<int>(samples.size()) == n,
          "samples has N = " + std::to_string(n) + " entries");
    const int m = p.footstep_count();
    Eigen::Matrix2Xd shifts = Eigen::Matrix2Xd::Zero(2, m);
    if (m > 0) {
      const nlohmann::json& fs = doc.at("footsteps");
      check(fs.is_array() && static_cast<int>(fs.size()) == m,
            "footsteps has " + std::to_string(m) + " entries");
      for (int i = 0; i < m && failures == 0; ++i) {
        const zmpc::FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
        shifts.col(i) = vec(fs.at(static_cast<std::size_t>(i)).at("shift"));
        const zmpc::Vector2 world = vec(fs.at(static_cast<std::size_t>(i)).at("world_shift"));
        check((world - f.world_shift(shifts.col(i))).lpNorm<Eigen::Infinity>() < 1e-12,
              "world_shift = R(theta) shift");
        for (int a = 0; a < 2; ++a)
          check(shifts(a, i) >= f.shift_min(a) - 1e-12 && shifts(a, i) <= f.shift_max(a) + 1e-12,
                "footsteps[" + std::to_string(i) + "].shift within its limits");
      }
    } else {
      check(!doc.contains("footsteps"), "no footsteps entry without footstep variables");
    }
    if (failures == 0) {
      const zmpc::Weights& w = p.weights;
      zmpc::Vector6 x = p.initial.stacked();
      double f = 0.0, worst_dynamics = 0.0, worst_bound = 0.0, worst_com = 0.0;
      for (int k = 0; k < n; ++k) {
        const nlohmann::json& e = samples.at(static_cast<std::size_t>(k));
        const zmpc::Vector2 u = vec(e.at("jerk")), z = vec(e.at("zmp")),
                            c = vec(e.at("com")), v = vec(e.at("velocity")),
                            a = vec(e.at("acceleration"));
        // Entry k: u_k, and the state reached at sample k+1 from the previous one.
        const zmpc::Vector6 predicted = p.dynamics(k).A6() * x + p.dynamics(k).B6() * u;
        x << z.x(), v.x(), a.x(), z.y(), v.y(), a.y();
        worst_dynamics = std::max(worst_dynamics, (predicted - x).lpNorm<Eigen::Infinity>() /
                                                      std::max(1.0, x.lpNorm<Eigen::Infinity>()));
        const zmpc::PreviewSample& q = p.preview[static_cast<std::size_t>(k)];
        const zmpc::Vector2 shift = m > 0 ? p.support_shift(k + 1, shifts) : zmpc::Vector2::Zero();
        const zmpc::Vector2 local = Eigen::Rotation2Dd(q.theta).inverse() * (z - shift);
        for (int i = 0; i < 2; ++i)
          worst_bound = std::max({worst_bound, q.zmp_min(i) - local(i), local(i) - q.zmp_max(i)});
        worst_com = std::max(worst_com, (c - (z + q.h * a)).lpNorm<Eigen::Infinity>());
        f += 0.5 * w.jerk * u.squaredNorm() + 0.5 * w.zmp * (z - q.zmp_ref - shift).squaredNorm() +
             0.5 * w.velocity * v.squaredNorm() + 0.5 * w.acceleration * a.squaredNorm();
      }
      for (int i = 0; i < m; ++i)
        f += 0.5 * p.footsteps[static_cast<std::size_t>(i)].weight * shifts.col(i).squaredNorm();
      std::printf("dynamics %.3g, bounds %.3g, com %.3g, objective %.17g (written %.17g)\n",
                  worst_dynamics, worst_bound, worst_com, f, doc.at("objective").get<double>());
      check(worst_dynamics < 1e-9, "the trajectory obeys the dynamics");
      check(worst_bound < 1e-9, "the ZMP stays in its rectangles");
      check(worst_com < 1e-12, "com = zmp + h * acceleration");
      check(std::abs(f - doc.at("objective").get<double>()) <= 1e-12 * std::max(1.0, f),
            "objective is f of the written trajectory");
    }
  } catch (const std::exception& e) {
    std::printf("FAIL: %s\n", e.what());
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
