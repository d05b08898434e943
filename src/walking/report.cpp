#include "zmpc/walking/report.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "zmpc/io/problem_json.hpp"  // require_replaceable
#include "zmpc/io/text.hpp"

#ifndef ZMPC_PLOT_SCRIPT_SOURCE
#define ZMPC_PLOT_SCRIPT_SOURCE ""
#endif
#ifndef ZMPC_PLOT_SCRIPT_INSTALL
#define ZMPC_PLOT_SCRIPT_INSTALL ""
#endif

namespace zmpc::walking {

const char* const kTrajectoryColumns =
    "t,com_x,com_y,com_z,com_vx,com_vy,com_ax,com_ay,zmp_x,zmp_y,support_x,support_y,"
    "support_theta,support_min_x,support_max_x,support_min_y,support_max_y,jerk_x,jerk_y,"
    "push_vx,push_vy,capture_x,capture_y,fall_distance,zmp_violation,phase,phase_kind";
const char* const kFootstepColumns =
    "index,side,x,y,theta,t_start,t_end,planned_x,planned_y,planned_theta,shift_x,shift_y";
const char* const kSolverColumns =
    "t,solver,status,iterations,active_set_size,time_us,added,removed,samples,shift,hot,"
    "retried_cold,objective,kkt_relative,bound_violation,applied";

namespace {

namespace fs = std::filesystem;

/// A CSV file written through a buffer, numbers in their shortest round-trip form.
class CsvFile {
 public:
  CsvFile(const fs::path& path, const char* header) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr)
      throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
    std::fputs(header, file_);
    std::fputc('\n', file_);
  }
  ~CsvFile() {
    if (file_ != nullptr) std::fclose(file_);
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  /// A number that is not finite (an objective or residual without a solution) is an
  /// empty field, as summary.json writes null.
  CsvFile& num(double v) {
    sep();
    if (!std::isfinite(v)) return *this;
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    std::fwrite(buf, 1, static_cast<std::size_t>(res.ptr - buf), file_);
    return *this;
  }
  CsvFile& integer(long long v) {
    sep();
    std::fprintf(file_, "%lld", v);
    return *this;
  }
  CsvFile& text(const char* s) {
    sep();
    std::fputs(s, file_);
    return *this;
  }
  void end_row() {
    std::fputc('\n', file_);
    first_ = true;
  }
  void close() {
    const bool bad = std::ferror(file_) != 0;
    const int rc = std::fclose(file_);
    file_ = nullptr;
    if (bad || rc != 0)
      throw std::runtime_error(path_.string() + ": write failed: " + std::strerror(errno));
  }

 private:
  void sep() {
    if (!first_) std::fputc(',', file_);
    first_ = false;
  }
  fs::path path_;
  std::FILE* file_ = nullptr;
  bool first_ = true;
};

void write_text(const fs::path& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr)
    throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok)
    throw std::runtime_error(path.string() + ": write failed: " + std::strerror(errno));
}

nlohmann::json vec(const Vector2& v) { return {v.x(), v.y()}; }
nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

WalkSummary write_walk(const Scenario& scenario, const std::string& directory) {
  const fs::path dir(directory);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(directory + ": cannot create the output directory" +
                             (ec ? ": " + ec.message() : std::string()));
  const char* names[] = {"trajectory.csv", "footsteps.csv", "solver.csv", "summary.json",
                         "top_view.png",   "time_series.png", "solve_time.png"};
  // Only regular files are replaced: a symlink, FIFO, device or directory of the same name
  // is not ours to remove or rename over.
  for (const char* name : names) {
    require_replaceable((dir / name).string());
    require_replaceable((dir / name).string() + ".partial");
  }
  for (const char* name : names) fs::remove(dir / name, ec);

  auto partial = [&](const char* name) { return dir / (std::string(name) + ".partial"); };
  CsvFile trajectory(partial("trajectory.csv"), kTrajectoryColumns);
  CsvFile solver(partial("solver.csv"), kSolverColumns);
  const std::string label = scenario.solver.label();

  WalkSimulation sim(scenario);
  auto write_tick = [&](const TickRecord& r) {
    trajectory.num(to_seconds(r.t))
        .num(r.com.x(0)).num(r.com.y(0)).num(r.com_z)
        .num(r.com.x(1)).num(r.com.y(1))
        .num(r.com.x(2)).num(r.com.y(2))
        .num(r.zmp.x()).num(r.zmp.y())
        .num(r.support.centre.x()).num(r.support.centre.y()).num(r.support.theta)
        .num(-r.support.half_size.x()).num(r.support.half_size.x())
        .num(-r.support.half_size.y()).num(r.support.half_size.y())
        .num(r.jerk.x()).num(r.jerk.y())
        .num(r.push.x()).num(r.push.y())
        .num(r.capture_point.x()).num(r.capture_point.y())
        .num(r.fall_distance).num(r.zmp_violation)
        .integer(r.phase).text(to_string(r.kind));
    trajectory.end_row();
  };
  TickRecord tick;
  SolveRecord qp;
  while (!sim.finished()) {
    sim.step(tick, qp);
    write_tick(tick);
    // A QP rejected as invalid has no solution: no objective, no residual (empty fields).
    const bool no_solution = qp.status == SolveStatus::invalid_problem;
    solver.num(to_seconds(qp.t)).text(label.c_str()).text(to_string(qp.status))
        .integer(qp.iterations).integer(qp.active_set_size).num(qp.time_us)
        .integer(qp.added).integer(qp.removed).integer(qp.samples).integer(qp.shift)
        .integer(qp.hot ? 1 : 0).integer(qp.retried_cold ? 1 : 0)
        .num(no_solution ? NAN : qp.objective).num(no_solution ? NAN : qp.kkt.max_relative())
        .num(qp.kkt.bound_violation).text(to_string(qp.applied));
    solver.end_row();
  }
  write_tick(sim.final_record());
  trajectory.close();
  solver.close();

  {
    CsvFile steps(partial("footsteps.csv"), kFootstepColumns);
    for (std::size_t i = 0; i < sim.plan().footsteps().size(); ++i) {
      const FootstepRow f = footstep_row(sim, static_cast<int>(i));
      steps.integer(f.index).text(to_string(f.side)).num(f.x).num(f.y).num(f.theta)
          .num(f.t_start).num(f.t_end).num(f.planned_x).num(f.planned_y).num(f.planned_theta)
          .num(f.shift_x).num(f.shift_y);
      steps.end_row();
    }
    steps.close();
  }
  write_text(partial("summary.json"), summary_json(scenario, sim.summary()) + "\n");

  for (const char* name : {"trajectory.csv", "solver.csv", "footsteps.csv", "summary.json"}) {
    fs::rename(partial(name), dir / name, ec);
    if (ec) throw std::runtime_error((dir / name).string() + ": cannot rename: " + ec.message());
  }
  return sim.summary();
}

std::string summary_json(const Scenario& sc, const WalkSummary& s) {
  using nlohmann::json;
  const TickRecord& f = s.final_state;
  json j;
  j["scenario"] = sc.name;
  j["source"] = sc.source;
  j["solver"] = sc.solver.label();
  j["hot_start"] = sc.solver.hot_start;
  j["control_period_s"] = to_seconds(sc.control_period);
  j["preview"] = {{"samples", sc.preview.samples},
                  {"period_s", to_seconds(sc.preview.period)},
                  {"sampling", to_string(sc.preview.sampling)},
                  {"first_sample", to_string(sc.preview.first_sample)}};
  j["duration_s"] = to_seconds(f.t);
  j["finished_plan"] = s.finished_plan;
  j["qps"] = s.qps;
  j["solved"] = s.solved;
  j["failures"] = s.failures;
  j["failures_by_status"] = {{"iteration_limit", s.iteration_limit},
                             {"numerical_failure", s.numerical_failure},
                             {"invalid_problem", s.invalid_problem}};
  j["cold_retries"] = s.cold_retries;
  j["fallbacks"] = s.fallbacks;
  j["max_constraint_violation"] = {{"zmp_closed_loop_m", number_or_null(s.max_zmp_violation)},
                                   {"qp_bounds", number_or_null(s.max_qp_bound_violation)},
                                   {"qp_kkt_relative", number_or_null(s.max_kkt_relative)}};
  j["solve_time_us"] = {{"median", s.solve_time_median_us},
                        {"p90", s.solve_time_p90_us},
                        {"max", s.solve_time_max_us},
                        {"mean", s.solve_time_mean_us}};
  j["iterations"] = {{"mean", s.iterations_mean}, {"max", s.iterations_max}};
  j["active_set_max"] = s.active_set_max;
  j["final_com"] = {{"t", to_seconds(f.t)},
                    {"position", {f.com.x(0), f.com.y(0), f.com_z}},
                    {"velocity", vec(f.com.velocity())},
                    {"acceleration", vec(f.com.acceleration())},
                    {"zmp", vec(f.zmp)},
                    {"capture_point", vec(f.capture_point)}};
  j["at_rest"] = s.at_rest;
  j["fell"] = s.fell;
  j["fall"] = {{"criterion",
                "capture point c + cdot*sqrt(c^z/g) farther than margin_m from the convex hull"
                " of the feet on the ground and the next footstep"},
               {"margin_m", sc.fall.margin},
               {"max_distance_m", number_or_null(s.max_fall_distance)},
               {"time_s", s.fell ? json(to_seconds(s.fall_time)) : json(nullptr)}};
  j["footsteps"] = sc.footsteps.size();
  j["foot"] = {{"length", sc.robot.foot.length},
               {"width", sc.robot.foot.width},
               {"safety_margin", sc.robot.foot.safety_margin}};
  const FootstepAdaptation& a = sc.adaptation;
  j["adaptation"] = {{"enabled", a.enabled}};
  if (a.enabled) {
    j["adaptation"]["weight"] = a.weight;
    j["adaptation"]["shift_min"] = vec(a.shift_min);
    j["adaptation"]["shift_max"] = vec(a.shift_max);
    j["adaptation"]["mirror_right"] = a.mirror_right;
    j["adaptation"]["footsteps"] =
        a.max_footsteps > 0 ? json(a.max_footsteps) : json("all");
    j["adaptation"]["freeze_before_landing_s"] = to_seconds(a.freeze_before);
    j["adaptation"]["carry"] = a.carry;
    j["adaptation"]["footsteps_landed_adapted"] = s.footsteps_landed_adapted;
    j["adaptation"]["max_landing_shift_m"] = s.max_landing_shift;
    j["adaptation"]["footstep_variables_max"] = s.footstep_variables_max;
  }
  j["warnings"] = sc.warnings;
  // Non-finite numbers would make invalid JSON: replaced by null above or impossible.
  return j.dump(2, ' ', false, json::error_handler_t::replace);
}

std::string summary_text(const Scenario& sc, const WalkSummary& s) {
  char buf[1024];
  const TickRecord& f = s.final_state;
  std::string out;
  // The name comes from the file: escaped, so that it cannot drive the terminal, and short.
  const std::string name =
      printable_text(shortened_text(sc.name.empty() ? sc.source : sc.name, 200));
  std::snprintf(buf, sizeof buf,
                "%s: %s after %.3f s, %zu footsteps, %d QPs (%s, N = %d): %d solved, %d "
                "failed\n",
                name.c_str(),
                s.fell ? "FELL" : (s.finished_plan ? "walked to the end" : "stopped"),
                to_seconds(f.t), sc.footsteps.size(), s.qps, sc.solver.label().c_str(),
                sc.preview.samples, s.solved, s.failures);
  out += buf;
  std::snprintf(buf, sizeof buf,
                "  solve time median %.1f us, p90 %.1f us, max %.1f us; iterations mean %.2f, "
                "max %d\n",
                s.solve_time_median_us, s.solve_time_p90_us, s.solve_time_max_us,
                s.iterations_mean, s.iterations_max);
  out += buf;
  std::snprintf(buf, sizeof buf,
                "  max ZMP violation %.3g m (closed loop), %.3g (QP bounds); final CoM (%.4f, "
                "%.4f, %.4f) m, speed %.2g m/s%s\n",
                s.max_zmp_violation, s.max_qp_bound_violation, f.com.x(0), f.com.y(0),
                f.com_z, f.com.velocity().norm(), s.at_rest ? ", at rest" : ", NOT at rest");
  out += buf;
  if (sc.adaptation.enabled) {
    std::snprintf(buf, sizeof buf,
                  "  footstep adaptation (mu %.3g): %d footsteps landed moved, largest landing "
                  "shift %.3f m\n",
                  sc.adaptation.weight, s.footsteps_landed_adapted, s.max_landing_shift);
    out += buf;
  }
  if (s.fell) {
    std::snprintf(buf, sizeof buf,
                  "  fell at t = %.3f s: the capture point left the feet's hull by more than "
                  "%.3g m\n",
                  to_seconds(s.fall_time), sc.fall.margin);
    out += buf;
  }
  for (const std::string& w : sc.warnings) out += "  warning: " + w + "\n";
  return out;
}

std::string find_plot_script(const std::string& explicit_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto exists = [&](const fs::path& p) { return !p.empty() && fs::is_regular_file(p, ec); };
  if (!explicit_path.empty()) return exists(explicit_path) ? explicit_path : "";
  if (const char* env = std::getenv("ZMPC_PLOT_SCRIPT"); env != nullptr && *env != '\0')
    return exists(env) ? env : "";
  char exe[4096];
  const ssize_t len = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (len > 0) {
    exe[len] = '\0';
    const fs::path relocated =
        fs::path(exe).parent_path().parent_path() / "share" / "zmpc" / "plot_walk.py";
    if (exists(relocated)) return relocated.string();
  }
  for (const char* p : {ZMPC_PLOT_SCRIPT_INSTALL, ZMPC_PLOT_SCRIPT_SOURCE})
    if (exists(p)) return p;
  return "";
}

}  // namespace zmpc::walking
