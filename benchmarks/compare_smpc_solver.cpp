// zmpc against smpc_solver (A. Sherikov's implementation of the paper, its exact active set
// `smpc::solver_as`) on the same QPs: the paper's walk of zmpc/bench/sequence.hpp, as
// BM_AsCold / BM_AsHot and `zmpc bench` solve it. Built only when ZMPC_SMPC_SOLVER_DIR names
// a smpc_solver source tree (docs/bench.md, Sec. 7.1). Usage:
//   zmpc_compare_smpc [STEPS=3] [N=75] [PASSES=7] [TURN=0]
// TURN [rad per step]: 0 the straight walk, e.g. 0.16 bench::turning_walk's.
// First the optima are compared (CoM at every sample of every QP), then the three solvers
// are timed in turn, one pass over the walk each, PASSES times: per pass the median time per
// QP of each, and the ratios; at the end the median and range of the passes' figures.
#include <algorithm>  // std::max
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "smpc_solver.h"
#include "zmpc/bench/sequence.hpp"
#include "zmpc/bench/solvers.hpp"
#include "zmpc/bench/statistics.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double median(const std::vector<double>& v) { return zmpc::bench::quantile(v, 0.5); }

/// "median [min-max]" of v.
void print_spread(const char* name, const std::vector<double>& v, const char* unit) {
  const zmpc::bench::Statistics s = zmpc::bench::summarize(v);
  std::printf("  %-10s %7.2f%s [%.2f-%.2f]\n", name, s.median, unit, s.min, s.max);
}

/// One QP in smpc_solver's arguments (set_parameters, form_init_fp).
struct SmpcQp {
  std::vector<double> T, h, angle, zref_x, zref_y, lb, ub, point_x, point_y;
  double h0 = 0.0;
  smpc::state_orig initial;
};

SmpcQp to_smpc(const zmpc::Problem& p) {
  SmpcQp q;
  for (const zmpc::PreviewSample& s : p.preview) {
    q.T.push_back(s.T), q.h.push_back(s.h), q.angle.push_back(s.theta);
    q.zref_x.push_back(s.zmp_ref.x()), q.zref_y.push_back(s.zmp_ref.y());
    q.lb.push_back(s.zmp_min.x()), q.lb.push_back(s.zmp_min.y());
    q.ub.push_back(s.zmp_max.x()), q.ub.push_back(s.zmp_max.y());
    // A feasible ZMP: the rectangle's centre, R(theta) times its centre in the local frame.
    const double cx = 0.5 * (s.zmp_min.x() + s.zmp_max.x());
    const double cy = 0.5 * (s.zmp_min.y() + s.zmp_max.y());
    const double c = std::cos(s.theta), sn = std::sin(s.theta);
    q.point_x.push_back(c * cx - sn * cy), q.point_y.push_back(sn * cx + c * cy);
  }
  q.h0 = p.initial.h;
  const zmpc::Vector2 com = p.initial.com();
  q.initial.x() = com.x(), q.initial.vx() = p.initial.velocity.x();
  q.initial.ax() = p.initial.acceleration.x();
  q.initial.y() = com.y(), q.initial.vy() = p.initial.velocity.y();
  q.initial.ay() = p.initial.acceleration.y();
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 3;
  const int n = argc > 2 ? std::atoi(argv[2]) : 75;
  const int passes = argc > 3 ? std::atoi(argv[3]) : 7;
  const double turn = argc > 4 ? std::atof(argv[4]) : 0.0;
  if (steps < 1 || n < 2 || passes < 1) {
    std::fprintf(stderr,
                 "usage: zmpc_compare_smpc [STEPS >= 1] [N >= 2] [PASSES >= 1] [TURN rad]\n");
    return 2;
  }
  zmpc::bench::WalkSetup setup = zmpc::bench::paper_walk(steps);
  setup.samples = n;
  setup.turn = turn;
  zmpc::bench::WalkSequence seq;
  try {
    seq = zmpc::bench::make_walk_sequence(setup);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zmpc_compare_smpc: %s\n", e.what());
    return 2;
  }
  const zmpc::Weights& w = seq.qps.front().problem.weights;
  std::vector<SmpcQp> qps;
  for (const zmpc::bench::QpCase& c : seq.qps) qps.push_back(to_smpc(c.problem));

  // smpc_solver's defaults: tolerance 1e-7, no objective, at most 2N added constraints,
  // constraint removal on (its exact mode).
  smpc::solver_as smpc(n, w.zmp, w.velocity, w.acceleration, w.jerk, 1e-7, false, 0, true);
  std::vector<double> x(static_cast<std::size_t>(n) * SMPC_NUM_VAR);
  const auto load_smpc = [&](const SmpcQp& q) {
    smpc.set_parameters(q.T.data(), q.h.data(), q.h0, q.angle.data(), q.zref_x.data(),
                        q.zref_y.data(), q.lb.data(), q.ub.data());
    smpc.form_init_fp(q.point_x.data(), q.point_y.data(), q.initial, x.data());
  };
  auto cold = zmpc::bench::find_solver("as-cold").make(n);
  auto hot = zmpc::bench::find_solver("as-hot").make(n);

  // The optima: smpc_solver's CoM against zmpc's at every sample (c = z + h cddot).
  double com_difference = 0.0, added = 0.0, removed = 0.0, iterations_cold = 0.0,
         iterations_hot = 0.0;
  for (std::size_t i = 0; i < qps.size(); ++i) {
    const zmpc::bench::QpCase& c = seq.qps[i];
    load_smpc(qps[i]);
    smpc.solve();
    added += smpc.added_constraints_num, removed += smpc.removed_constraints_num;
    for (auto* s : {cold.get(), hot.get()}) {
      s->prepare(c);
      if (s->solve(c.problem) != zmpc::SolveStatus::solved) {
        std::fprintf(stderr, "zmpc did not solve QP %zu: %s\n", i, s->info().message);
        return 1;
      }
      s->finish(c);
    }
    iterations_cold += cold->info().iterations, iterations_hot += hot->info().iterations;
    const zmpc::Solution& s = cold->solution();
    for (int k = 0; k < n; ++k) {
      smpc::state_orig state;
      smpc.get_state(state, k);
      const double h = c.problem.preview[static_cast<std::size_t>(k)].h;
      com_difference = std::max({com_difference,
                                 std::fabs(s.state(0, k) + h * s.state(2, k) - state.x()),
                                 std::fabs(s.state(3, k) + h * s.state(5, k) - state.y())});
    }
  }
  const double count = static_cast<double>(qps.size());
  std::printf("paper walk, %d steps turning %g rad each, N = %d, %zu QPs: "
              "max |CoM zmpc - CoM smpc_solver| = %.2g m\n"
              "  per QP: smpc_solver adds %.2f and removes %.2f constraints; zmpc as-cold %.2f, "
              "as-hot %.2f iterations\n",
              steps, turn, n, qps.size(), com_difference, added / count, removed / count,
              iterations_cold / count, iterations_hot / count);

  // zmpc's solve() takes the problem data (it loads, checks and starts from them); smpc's
  // solve() starts from what set_parameters and form_init_fp prepared: "smpc" times the three,
  // "smpc-solve" the last alone.
  std::printf("%-5s %10s %10s %10s %10s %10s %10s   (median us per QP)\n", "pass", "smpc",
              "smpc-solve", "as-cold", "as-hot", "smpc/cold", "smpc/hot");
  std::vector<double> t_smpc, t_solve, t_cold, t_hot, r_cold, r_hot;
  const auto timed = [](auto&& f) {
    const auto start = Clock::now();
    f();
    return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  };
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<double> a, a_solve, b, c;
    for (const SmpcQp& q : qps) a.push_back(timed([&] { load_smpc(q), smpc.solve(); }));
    for (const SmpcQp& q : qps) {
      load_smpc(q);
      a_solve.push_back(timed([&] { smpc.solve(); }));
    }
    for (auto [s, out] : {std::pair{cold.get(), &b}, std::pair{hot.get(), &c}}) {
      s->reset();
      for (const zmpc::bench::QpCase& qp : seq.qps) {
        s->prepare(qp);
        out->push_back(timed([&] { s->solve(qp.problem); }));
        s->finish(qp);
      }
    }
    t_smpc.push_back(median(a)), t_solve.push_back(median(a_solve));
    t_cold.push_back(median(b)), t_hot.push_back(median(c));
    r_cold.push_back(t_smpc.back() / t_cold.back()), r_hot.push_back(t_smpc.back() / t_hot.back());
    std::printf("%-5d %10.2f %10.2f %10.2f %10.2f %10.2f %10.2f\n", pass, t_smpc.back(),
                t_solve.back(), t_cold.back(), t_hot.back(), r_cold.back(), r_hot.back());
  }
  std::printf("over the %d passes, median [min-max]:\n", passes);
  print_spread("smpc", t_smpc, " us");
  print_spread("smpc-solve", t_solve, " us");
  print_spread("as-cold", t_cold, " us");
  print_spread("as-hot", t_hot, " us");
  print_spread("smpc/cold", r_cold, "x");
  print_spread("smpc/hot", r_hot, "x");
  return 0;
}
