// Solves one small walking QP through the installed package and checks its KKT residuals.
#include <cstdio>

#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"

int main() {
  zmpc::Problem p;
  p.initial.h = 0.8 / zmpc::kGravity;
  p.preview.resize(20);
  for (auto& s : p.preview) {
    s.h = p.initial.h;
    s.zmp_ref = {0.05, 0.0};
    s.zmp_min = {-0.02, -0.05};
    s.zmp_max = {0.02, 0.05};
  }
  zmpc::ActiveSetSolver solver(p.size());
  const zmpc::SolveStatus status = solver.solve(p);
  const double kkt = zmpc::compute_kkt_residuals(p, solver.solution()).max_relative();
  std::printf("consumer: %s, %d active, KKT %.2g\n", zmpc::to_string(status),
              solver.info().active_set_size, kkt);
  return status == zmpc::SolveStatus::solved && kkt < 1e-9 ? 0 : 1;
}
