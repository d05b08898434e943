// Python bindings of the walking layer, as the submodule zmpc._zmpc.walking (re-exported by
// zmpc.walking): scenarios (YAML, dict or code), the footstep plan, and the closed-loop
// simulation returning numpy columns (include/zmpc/walking/*; docs/walking.md,
// docs/python.md).

#include <Python.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "zmpc/walking/preview.hpp"
#include "zmpc/walking/report.hpp"
#include "zmpc/walking/scenario.hpp"
#include "zmpc/walking/simulation.hpp"

namespace zmpc::python {
namespace {

using namespace zmpc::walking;

template <class T>
T from_kwargs(const py::kwargs& kw) {
  py::object o = py::cast(T{});
  set_from_kwargs(o, kw);
  return o.cast<T>();
}

std::vector<std::string> split_columns(const char* columns) {
  std::vector<std::string> out;
  std::string s(columns);
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = s.find(',', start);
    out.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

/// Columns of a table: numbers as float64 or int64 arrays, text as numpy str arrays, in the
/// order (and with the names) of the CSV files of `zmpc walk`.
class Table {
 public:
  Table(const char* columns, std::size_t rows) : names_(split_columns(columns)), rows_(rows) {}

  double* real(std::size_t column) {
    auto a = py::array_t<double>(static_cast<py::ssize_t>(rows_));
    columns_[names_.at(column).c_str()] = a;
    return a.mutable_data();
  }
  std::int64_t* integer(std::size_t column) {
    auto a = py::array_t<std::int64_t>(static_cast<py::ssize_t>(rows_));
    columns_[names_.at(column).c_str()] = a;
    return a.mutable_data();
  }
  template <class F>
  void text(std::size_t column, F get) {
    py::list l(rows_);
    for (std::size_t i = 0; i < rows_; ++i) l[i] = py::str(get(i));
    columns_[names_.at(column).c_str()] = py::module_::import("numpy").attr("array")(l, "U");
  }
  py::dict done() {
    if (columns_.size() != names_.size())
      throw std::logic_error("zmpc python: a walking table misses columns");
    return columns_;
  }

 private:
  std::vector<std::string> names_;
  std::size_t rows_;
  py::dict columns_;
};

py::dict trajectory_table(const std::vector<TickRecord>& ticks) {
  Table t(kTrajectoryColumns, ticks.size());
  const std::size_t n = ticks.size();
  // One getter per numeric column, in the order of kTrajectoryColumns (report.cpp).
  using Get = double (*)(const TickRecord&);
  static const Get getters[] = {
      [](const TickRecord& r) { return to_seconds(r.t); },
      [](const TickRecord& r) { return r.com.x(0); },
      [](const TickRecord& r) { return r.com.y(0); },
      [](const TickRecord& r) { return r.com_z; },
      [](const TickRecord& r) { return r.com.x(1); },
      [](const TickRecord& r) { return r.com.y(1); },
      [](const TickRecord& r) { return r.com.x(2); },
      [](const TickRecord& r) { return r.com.y(2); },
      [](const TickRecord& r) { return r.zmp.x(); },
      [](const TickRecord& r) { return r.zmp.y(); },
      [](const TickRecord& r) { return r.support.centre.x(); },
      [](const TickRecord& r) { return r.support.centre.y(); },
      [](const TickRecord& r) { return r.support.theta; },
      [](const TickRecord& r) { return -r.support.half_size.x(); },
      [](const TickRecord& r) { return r.support.half_size.x(); },
      [](const TickRecord& r) { return -r.support.half_size.y(); },
      [](const TickRecord& r) { return r.support.half_size.y(); },
      [](const TickRecord& r) { return r.jerk.x(); },
      [](const TickRecord& r) { return r.jerk.y(); },
      [](const TickRecord& r) { return r.push.x(); },
      [](const TickRecord& r) { return r.push.y(); },
      [](const TickRecord& r) { return r.capture_point.x(); },
      [](const TickRecord& r) { return r.capture_point.y(); },
      [](const TickRecord& r) { return r.fall_distance; },
      [](const TickRecord& r) { return r.zmp_violation; },
  };
  constexpr std::size_t numeric = sizeof getters / sizeof getters[0];
  for (std::size_t c = 0; c < numeric; ++c) {
    double* d = t.real(c);
    for (std::size_t i = 0; i < n; ++i) d[i] = getters[c](ticks[i]);
  }
  std::int64_t* phase = t.integer(numeric);
  for (std::size_t i = 0; i < n; ++i) phase[i] = ticks[i].phase;
  t.text(numeric + 1, [&](std::size_t i) { return to_string(ticks[i].kind); });
  return t.done();
}

py::dict solver_table(const std::vector<SolveRecord>& qps, const std::string& label) {
  Table t(kSolverColumns, qps.size());
  const std::size_t n = qps.size();
  // t,solver,status,iterations,active_set_size,time_us,added,removed,samples,shift,hot,
  // retried_cold,objective,kkt_relative,bound_violation,applied
  double* time = t.real(0);
  t.text(1, [&](std::size_t) { return label; });
  t.text(2, [&](std::size_t i) { return to_string(qps[i].status); });
  std::int64_t* iterations = t.integer(3);
  std::int64_t* active = t.integer(4);
  double* time_us = t.real(5);
  std::int64_t* added = t.integer(6);
  std::int64_t* removed = t.integer(7);
  std::int64_t* samples = t.integer(8);
  std::int64_t* shift = t.integer(9);
  std::int64_t* hot = t.integer(10);
  std::int64_t* retried = t.integer(11);
  double* objective = t.real(12);
  double* kkt = t.real(13);
  double* bound = t.real(14);
  t.text(15, [&](std::size_t i) { return to_string(qps[i].applied); });
  for (std::size_t i = 0; i < n; ++i) {
    const SolveRecord& q = qps[i];
    time[i] = to_seconds(q.t);
    iterations[i] = q.iterations;
    active[i] = q.active_set_size;
    time_us[i] = q.time_us;
    added[i] = q.added;
    removed[i] = q.removed;
    samples[i] = q.samples;
    shift[i] = q.shift;
    hot[i] = q.hot ? 1 : 0;
    retried[i] = q.retried_cold ? 1 : 0;
    objective[i] = q.objective;
    kkt[i] = q.kkt.max_relative();
    bound[i] = q.kkt.bound_violation;
  }
  return t.done();
}

py::dict footstep_table(const WalkSimulation& sim) {
  const std::size_t n = sim.plan().footsteps().size();
  Table t(kFootstepColumns, n);
  // index,side,x,y,theta,t_start,t_end,planned_x,planned_y,planned_theta,shift_x,shift_y
  std::vector<FootstepRow> rows;
  for (std::size_t i = 0; i < n; ++i) rows.push_back(footstep_row(sim, static_cast<int>(i)));
  std::int64_t* index = t.integer(0);
  t.text(1, [&](std::size_t i) { return to_string(rows[i].side); });
  double* col[10];
  for (std::size_t c = 0; c < 10; ++c) col[c] = t.real(c + 2);
  for (std::size_t i = 0; i < n; ++i) {
    const FootstepRow& f = rows[i];
    index[i] = f.index;
    const double v[10] = {f.x,         f.y,         f.theta,         f.t_start, f.t_end,
                          f.planned_x, f.planned_y, f.planned_theta, f.shift_x, f.shift_y};
    for (std::size_t c = 0; c < 10; ++c) col[c][i] = v[c];
  }
  return t.done();
}

/// Runs the walk as run_walk() does, without the GIL, in chunks so that Ctrl-C (a pending
/// signal) stops it between chunks with KeyboardInterrupt.
py::dict simulate(Scenario scenario) {
  // Fields changed in code bypass the reader: a giant preview would be a giant allocation.
  if (scenario.preview.samples < 1 || scenario.preview.samples > kMaxPreviewSamples)
    throw py::value_error("preview.samples = " + std::to_string(scenario.preview.samples) +
                          ": must be in [1, " + std::to_string(kMaxPreviewSamples) + "]");
  std::stable_sort(scenario.disturbances.begin(), scenario.disturbances.end(),
                   [](const Disturbance& a, const Disturbance& b) { return a.t < b.t; });
  std::unique_ptr<WalkSimulation> sim;
  std::vector<TickRecord> ticks;
  std::vector<SolveRecord> qps;
  {
    py::gil_scoped_release release;
    sim = std::make_unique<WalkSimulation>(scenario);
    if (scenario.control_period > 0) {
      const Tick steps = std::min<Tick>(sim->plan().end() / scenario.control_period + 2,
                                        Tick{1} << 22);
      ticks.reserve(static_cast<std::size_t>(steps));
      qps.reserve(static_cast<std::size_t>(steps));
    }
  }
  constexpr int kChunk = 2000;
  for (;;) {
    bool finished = false;
    {
      py::gil_scoped_release release;
      TickRecord tick;
      SolveRecord qp;
      for (int i = 0; i < kChunk && !(finished = sim->finished()); ++i) {
        sim->step(tick, qp);
        ticks.push_back(tick);
        qps.push_back(qp);
      }
    }
    if (finished) break;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  ticks.push_back(sim->final_record());

  py::dict out;
  out["trajectory"] = trajectory_table(ticks);
  out["footsteps"] = footstep_table(*sim);
  out["solver"] = solver_table(qps, scenario.solver.label());
  out["summary_json"] = summary_json(scenario, sim->summary());
  out["summary_text"] = summary_text(scenario, sim->summary());
  return out;
}

py::array_t<double> corners_array(const Rectangle& r) {
  py::array_t<double> out({py::ssize_t{4}, py::ssize_t{2}});
  double* d = out.mutable_data();
  const auto c = r.corners();
  for (int i = 0; i < 4; ++i) {
    d[2 * i] = c[static_cast<std::size_t>(i)].x();
    d[2 * i + 1] = c[static_cast<std::size_t>(i)].y();
  }
  return out;
}

/// A WalkPlan method of one footstep index, i checked first (IndexError naming it).
template <typename R>
auto footstep_query(R (WalkPlan::*method)(int) const, const char* name) {
  return [method, name](const WalkPlan& plan, int i) {
    const int n = static_cast<int>(plan.footsteps().size());
    if (i < 0 || i >= n)
      throw py::index_error(std::string(name) + ": i = " + std::to_string(i) +
                            ": must lie in [0, " + std::to_string(n) + ") (the footsteps)");
    return (plan.*method)(i);
  };
}

}  // namespace

void bind_walking(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "walking", "The walking pattern generator (docs/walking.md). Times are integer ticks of "
                 "one microsecond (TICKS_PER_SECOND) unless a name ends in _s.");
  m.attr("TICKS_PER_SECOND") = kTicksPerSecond;
  m.attr("TRAJECTORY_COLUMNS") = py::cast(split_columns(kTrajectoryColumns));
  m.attr("FOOTSTEP_COLUMNS") = py::cast(split_columns(kFootstepColumns));
  m.attr("SOLVER_COLUMNS") = py::cast(split_columns(kSolverColumns));
  m.def("to_seconds", &to_seconds, py::arg("ticks"));
  m.def(
      "seconds_to_ticks",
      [](double s) {
        Tick t = 0;
        if (!seconds_to_ticks(s, t))
          throw py::value_error("seconds = " + std::string(py::repr(py::float_(s))) +
                                ": not a finite whole number of microseconds within a week");
        return t;
      },
      py::arg("seconds"), "Seconds to ticks; ValueError unless a whole number of microseconds.");

  // The hot-start map of the walk (docs/walking.md Sec. 6.2), for a control loop in Python.
  m.def(
      "match_samples",
      [](const std::vector<Tick>& old_times, const std::vector<Tick>& new_times) {
        auto increasing = [](const std::vector<Tick>& t, const char* name) {
          for (std::size_t k = 1; k < t.size(); ++k)
            if (!(t[k] > t[k - 1]))
              throw py::value_error(std::string("match_samples: ") + name + "[" +
                                    std::to_string(k) + "] = " + std::to_string(t[k]) +
                                    ": must be later than " + name + "[" +
                                    std::to_string(k - 1) + "] = " + std::to_string(t[k - 1]));
        };
        increasing(old_times, "old_times");
        increasing(new_times, "new_times");
        std::vector<int> from;
        match_samples(old_times, new_times, from);
        return from;
      },
      py::arg("old_times"), py::arg("new_times"),
      "eq. W6.2: for each new sample time, the index of the old sample nearest in time (ties "
      "to the later), or -1 past the old window; the times in ticks, increasing. Pass the "
      "result to keep_terminal, then to ActiveSet.remap.");
  m.def(
      "keep_terminal",
      [](std::vector<int> from, int old_samples) {
        if (old_samples < 0)
          throw py::value_error("keep_terminal: old_samples = " + std::to_string(old_samples) +
                                ": must be >= 0");
        keep_terminal(from, old_samples);
        return from;
      },
      py::arg("from_"), py::arg("old_samples"),
      "eq. W6.3: the map with the new last sample taking the old last one, and a sample that "
      "took the old last one taking the one before it (as zmpc walk's hot start).");

  py::enum_<Side>(m, "Side").value("left", Side::left).value("right", Side::right);
  py::enum_<PhaseKind>(m, "PhaseKind")
      .value("double_support", PhaseKind::double_support)
      .value("single_support", PhaseKind::single_support);
  py::enum_<Sampling>(m, "Sampling")
      .value("uniform", Sampling::uniform)
      .value("aligned", Sampling::aligned);
  py::enum_<FirstSample>(m, "FirstSample")
      .value("regular", FirstSample::regular)
      .value("control", FirstSample::control);
  py::enum_<Applied>(m, "Applied")
      .value("solution", Applied::solution)
      .value("previous_plan", Applied::previous_plan)
      .value("zero_jerk", Applied::zero_jerk);

  py::class_<Footstep>(m, "Footstep", "Footstep(side=Side.left, x=0, y=0, theta=0) [m, rad]")
      .def(py::init(&from_kwargs<Footstep>))
      .def_property("side", field_get(&Footstep::side), field_set(&Footstep::side, "Footstep.side"))
      .def_property("x", field_get(&Footstep::x), field_set(&Footstep::x, "Footstep.x"))
      .def_property("y", field_get(&Footstep::y), field_set(&Footstep::y, "Footstep.y"))
      .def_property("theta", field_get(&Footstep::theta),
                    field_set(&Footstep::theta, "Footstep.theta"))
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"side", "x", "y", "theta"});
      });

  py::class_<FootGeometry>(m, "FootGeometry",
                           "FootGeometry(length=0.2, width=0.1, safety_margin=0.01) [m]")
      .def(py::init(&from_kwargs<FootGeometry>))
      .def_property("length", field_get(&FootGeometry::length),
                    field_set(&FootGeometry::length, "FootGeometry.length"))
      .def_property("width", field_get(&FootGeometry::width),
                    field_set(&FootGeometry::width, "FootGeometry.width"))
      .def_property("safety_margin", field_get(&FootGeometry::safety_margin),
                    field_set(&FootGeometry::safety_margin, "FootGeometry.safety_margin"))
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"length", "width", "safety_margin"});
      });

  py::class_<Timing>(m, "Timing", "Phase durations in ticks (microseconds).")
      .def(py::init(&from_kwargs<Timing>))
      .def_property("single_support", field_get(&Timing::single_support),
                    field_set(&Timing::single_support, "Timing.single_support"))
      .def_property("double_support", field_get(&Timing::double_support),
                    field_set(&Timing::double_support, "Timing.double_support"))
      .def_property("initial_double_support", field_get(&Timing::initial_double_support),
                    field_set(&Timing::initial_double_support, "Timing.initial_double_support"))
      .def_property("final_double_support", field_get(&Timing::final_double_support),
                    field_set(&Timing::final_double_support, "Timing.final_double_support"))
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"single_support", "double_support", "initial_double_support",
                                  "final_double_support"});
      });

  py::class_<Rectangle>(m, "Rectangle", "A rectangle: centre (2,), angle theta, half_size (2,).")
      .def(py::init(&from_kwargs<Rectangle>))
      .def_property("centre", field_get(&Rectangle::centre),
                    field_set(&Rectangle::centre, "Rectangle.centre"))
      .def_property("theta", field_get(&Rectangle::theta),
                    field_set(&Rectangle::theta, "Rectangle.theta"))
      .def_property("half_size", field_get(&Rectangle::half_size),
                    field_set(&Rectangle::half_size, "Rectangle.half_size"))
      .def("local", &Rectangle::local, py::arg("p"), "R(theta)^T (p - centre)")
      .def("lower_bound", &Rectangle::lower_bound, "Bounds on R(theta)^T z (world units).")
      .def("upper_bound", &Rectangle::upper_bound)
      .def("violation", &Rectangle::violation, py::arg("p"))
      .def("corners", &corners_array, "(4, 2) corners")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"centre", "theta", "half_size"});
      });

  py::class_<Phase>(m, "Phase", "One interval [start, end) of the support state machine.")
      .def_readonly("kind", &Phase::kind)
      .def_readonly("start", &Phase::start)
      .def_readonly("end", &Phase::end)
      .def_readonly("from_", &Phase::from)
      .def_readonly("to", &Phase::to)
      .def_readonly("s_start", &Phase::s_start)
      .def_readonly("s_end", &Phase::s_end)
      .def_readonly("swing_to", &Phase::swing_to)
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"kind", "start", "end", "from_", "to", "swing_to"});
      });

  py::class_<WalkPlan>(m, "WalkPlan", "The footsteps and their support phases (plan.hpp).")
      .def(py::init<std::vector<Footstep>, const Timing&, const FootGeometry&>(),
           py::arg("footsteps"), py::arg("timing"), py::arg("foot"))
      .def_property_readonly("footsteps", &WalkPlan::footsteps)
      .def_property_readonly("phases", &WalkPlan::phases)
      .def_property_readonly("foot", &WalkPlan::foot)
      .def_property_readonly("timing", &WalkPlan::timing)
      .def_property_readonly("end", &WalkPlan::end, "The end of the final double support.")
      .def("phase_at", &WalkPlan::phase_at, py::arg("t"))
      .def("support", py::overload_cast<Tick>(&WalkPlan::support, py::const_), py::arg("t"),
           "The ZMP support rectangle (safety margin applied) at t.")
      .def("foot_rectangle", footstep_query(&WalkPlan::foot_rectangle, "foot_rectangle"),
           py::arg("i"), "The full foot rectangle (no margin) of footstep i.")
      .def("landing", footstep_query(&WalkPlan::landing, "landing"), py::arg("i"),
           "When footstep i lands (0 for the first two).")
      .def("lift_off", footstep_query(&WalkPlan::lift_off, "lift_off"), py::arg("i"),
           "When footstep i lifts off (end for the last two).");

  py::class_<FootstepGenerator>(m, "FootstepGenerator",
                                "Regular footsteps (docs/walking.md, Sec. 2.1).")
      .def(py::init(&from_kwargs<FootstepGenerator>))
      .def_property("steps", field_get(&FootstepGenerator::steps),
                    field_set(&FootstepGenerator::steps, "FootstepGenerator.steps"))
      .def_property("step_length", field_get(&FootstepGenerator::step_length),
                    field_set(&FootstepGenerator::step_length, "FootstepGenerator.step_length"))
      .def_property("step_width", field_get(&FootstepGenerator::step_width),
                    field_set(&FootstepGenerator::step_width, "FootstepGenerator.step_width"))
      .def_property("turn", field_get(&FootstepGenerator::turn),
                    field_set(&FootstepGenerator::turn, "FootstepGenerator.turn"))
      .def_property("first_swing", field_get(&FootstepGenerator::first_swing),
                    field_set(&FootstepGenerator::first_swing, "FootstepGenerator.first_swing"))
      .def_property("x", field_get(&FootstepGenerator::x),
                    field_set(&FootstepGenerator::x, "FootstepGenerator.x"))
      .def_property("y", field_get(&FootstepGenerator::y),
                    field_set(&FootstepGenerator::y, "FootstepGenerator.y"))
      .def_property("theta", field_get(&FootstepGenerator::theta),
                    field_set(&FootstepGenerator::theta, "FootstepGenerator.theta"));
  m.def("generate_footsteps", &generate_footsteps, py::arg("generator"));

  py::class_<HeightProfile> height(m, "HeightProfile",
                                   "The CoM height c^z(t): HeightProfile(constant) or "
                                   "HeightProfile(knots, interpolation).");
  py::enum_<HeightProfile::Interpolation>(height, "Interpolation")
      .value("linear", HeightProfile::Interpolation::linear)
      .value("smooth", HeightProfile::Interpolation::smooth);
  py::class_<HeightProfile::Knot>(height, "Knot", "Knot(t=ticks, z=metres)")
      .def(py::init([](Tick t, double z) {
             return HeightProfile::Knot{t, z};
           }),
           py::arg("t"), py::arg("z"))
      .def_property("t", field_get(&HeightProfile::Knot::t),
                    field_set(&HeightProfile::Knot::t, "Knot.t"))
      .def_property("z", field_get(&HeightProfile::Knot::z),
                    field_set(&HeightProfile::Knot::z, "Knot.z"));
  height.def(py::init<>())
      .def(py::init<double>(), py::arg("constant"))
      .def(py::init<std::vector<HeightProfile::Knot>, HeightProfile::Interpolation>(),
           py::arg("knots"), py::arg("interpolation"))
      .def("at", &HeightProfile::at, py::arg("t"), "c^z(t) [m]")
      .def("min", &HeightProfile::min)
      .def("max", &HeightProfile::max)
      .def_property_readonly("knots", &HeightProfile::knots)
      .def_property_readonly("interpolation", &HeightProfile::interpolation);

  py::class_<PreviewSettings>(m, "PreviewSettings",
                              "PreviewSettings(samples=75, period=20000 ticks, sampling, "
                              "first_sample)")
      .def(py::init(&from_kwargs<PreviewSettings>))
      .def_property("samples", field_get(&PreviewSettings::samples),
                    field_set(&PreviewSettings::samples, "PreviewSettings.samples"))
      .def_property("period", field_get(&PreviewSettings::period),
                    field_set(&PreviewSettings::period, "PreviewSettings.period"))
      .def_property("sampling", field_get(&PreviewSettings::sampling),
                    field_set(&PreviewSettings::sampling, "PreviewSettings.sampling"))
      .def_property("first_sample", field_get(&PreviewSettings::first_sample),
                    field_set(&PreviewSettings::first_sample, "PreviewSettings.first_sample"))
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"samples", "period", "sampling", "first_sample"});
      });

  py::class_<Robot>(m, "Robot", "Robot(com_height=0.8, mass=0, foot=FootGeometry())")
      .def(py::init(&from_kwargs<Robot>))
      .def_property("com_height", field_get(&Robot::com_height),
                    field_set(&Robot::com_height, "Robot.com_height"))
      .def_property("mass", field_get(&Robot::mass), field_set(&Robot::mass, "Robot.mass"))
      .def_property("foot", field_get(&Robot::foot), field_set(&Robot::foot, "Robot.foot"));

  py::class_<Disturbance>(m, "Disturbance",
                          "An impulse: the CoM velocity jumps by delta_velocity (2,) at t.")
      .def(py::init(&from_kwargs<Disturbance>))
      .def_property("t", field_get(&Disturbance::t), field_set(&Disturbance::t, "Disturbance.t"))
      .def_property("delta_velocity", field_get(&Disturbance::delta_velocity),
                    field_set(&Disturbance::delta_velocity, "Disturbance.delta_velocity"));

  py::class_<SolverChoice>(m, "SolverChoice",
                           "name ('as'), active_set (ActiveSetSettings), hot_start")
      .def(py::init(&from_kwargs<SolverChoice>))
      .def_property("name", field_get(&SolverChoice::name),
                    field_set(&SolverChoice::name, "SolverChoice.name"))
      .def_property("active_set", field_get(&SolverChoice::active_set),
                    field_set(&SolverChoice::active_set, "SolverChoice.active_set"))
      .def_property("hot_start", field_get(&SolverChoice::hot_start),
                    field_set(&SolverChoice::hot_start, "SolverChoice.hot_start"))
      .def("label", &SolverChoice::label);

  py::class_<FallCriterion>(m, "FallCriterion", "margin [m], stop_after [ticks]")
      .def(py::init(&from_kwargs<FallCriterion>))
      .def_property("margin", field_get(&FallCriterion::margin),
                    field_set(&FallCriterion::margin, "FallCriterion.margin"))
      .def_property("stop_after", field_get(&FallCriterion::stop_after),
                    field_set(&FallCriterion::stop_after, "FallCriterion.stop_after"));

  py::class_<Scenario>(m, "Scenario", R"doc(A walking scenario (docs/walking.md, Sec. 7).

Read one with load_scenario(path) or parse_scenario(text_or_dict); both run every check of
the YAML reader. The fields can then be changed in code (e.g. scenario.weights.zmp = 1e3,
scenario.solver.hot_start = False); such changes bypass the reader's checks, but the
simulation still refuses bad footsteps, timing, preview and solver settings (ValueError).
Nested fields are references: scenario.robot.foot.length = 0.22 changes the scenario.)doc")
      .def(py::init<>())
      .def_property("name", field_get(&Scenario::name), field_set(&Scenario::name, "Scenario.name"))
      .def_property("source", field_get(&Scenario::source),
                    field_set(&Scenario::source, "Scenario.source"))
      .def_property("robot", field_get(&Scenario::robot),
                    field_set(&Scenario::robot, "Scenario.robot"))
      .def_property("footsteps", field_get(&Scenario::footsteps),
                    field_set(&Scenario::footsteps, "Scenario.footsteps"),
                    "list of Footstep (a copy)")
      .def_property("timing", field_get(&Scenario::timing),
                    field_set(&Scenario::timing, "Scenario.timing"))
      .def_property("control_period", field_get(&Scenario::control_period),
                    field_set(&Scenario::control_period, "Scenario.control_period"), "[ticks]")
      .def_property("preview", field_get(&Scenario::preview),
                    field_set(&Scenario::preview, "Scenario.preview"))
      .def_property("height", field_get(&Scenario::height),
                    field_set(&Scenario::height, "Scenario.height"))
      .def_property("weights", field_get(&Scenario::weights),
                    field_set(&Scenario::weights, "Scenario.weights"))
      .def_property("solver", field_get(&Scenario::solver),
                    field_set(&Scenario::solver, "Scenario.solver"))
      .def_property("disturbances", field_get(&Scenario::disturbances),
                    field_set(&Scenario::disturbances, "Scenario.disturbances"),
                    "list of Disturbance (a copy)")
      .def_property("fall", field_get(&Scenario::fall), field_set(&Scenario::fall, "Scenario.fall"))
      .def_property("warnings", field_get(&Scenario::warnings),
                    field_set(&Scenario::warnings, "Scenario.warnings"))
      .def("plan", &Scenario::plan, "The WalkPlan (ValueError if the footsteps are bad).")
      .def("copy", [](const Scenario& s) { return Scenario(s); })
      .def("__copy__", [](const Scenario& s) { return Scenario(s); })
      .def("__deepcopy__", [](const Scenario& s, const py::dict&) { return Scenario(s); })
      .def("__repr__", [](const Scenario& s) {
        return "<zmpc.walking.Scenario '" + (s.name.empty() ? s.source : s.name) + "', " +
               std::to_string(s.footsteps.size()) + " footsteps>";
      });

  m.def(
      "load_scenario",
      [](const py::object& path) {
        const std::string p = path_string(path, "path");
        py::gil_scoped_release release;
        return load_scenario(p);
      },
      py::arg("path"),
      "Reads a YAML scenario file; ValueError 'FILE:LINE: FIELD = VALUE: what' otherwise.");
  m.def(
      "_parse_scenario",
      [](const std::string& text, const std::string& source) {
        py::gil_scoped_release release;
        return parse_scenario(text, source);
      },
      py::arg("text"), py::arg("source"));
  m.def("_simulate", &simulate, py::arg("scenario"));
  m.def(
      "fall_region_distance",
      [](const WalkPlan& plan, Tick t, const Vector2& p) {
        return fall_region_distance(plan, t, p);
      },
      py::arg("plan"), py::arg("t"), py::arg("p"));
}

}  // namespace zmpc::python
