// Python bindings of the benchmark runner of `zmpc bench` (include/zmpc/bench/*,
// docs/bench.md), as the submodule zmpc._zmpc.bench (re-exported by zmpc.bench): the walk
// sequences of QPs, the solver table, run_sequence() and the whole run_bench() with the
// bench.json of the CLI. Compiled when the library builds src/bench/ (python/CMakeLists.txt
// sets ZMPC_PYTHON_HAVE_BENCH).

#include <Python.h>

#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "zmpc/bench/report.hpp"
#include "zmpc/bench/runner.hpp"
#include "zmpc/bench/sequence.hpp"
#include "zmpc/bench/solvers.hpp"
#include "zmpc/bench/statistics.hpp"

namespace zmpc::python {
namespace {

using namespace zmpc::bench;

template <class T>
T from_kwargs(const py::kwargs& kw) {
  py::object o = py::cast(T{});
  set_from_kwargs(o, kw);
  return o.cast<T>();
}

/// A progress callback for the C++ runner, called without the GIL: it takes the GIL, checks
/// for Ctrl-C (KeyboardInterrupt stops the run) and passes the line to `callback` if given.
std::function<void(const std::string&)> progress_of(const py::object& callback) {
  auto held = std::make_shared<py::object>(callback);
  return [held](const std::string& line) {
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!held->is_none()) (*held)(line);
  };
}

py::dict statistics_dict(const Statistics& s) {
  py::dict d;
  d["count"] = s.count;
  d["median"] = s.median;
  d["p90"] = s.p90;
  d["min"] = s.min;
  d["max"] = s.max;
  d["mean"] = s.mean;
  return d;
}

template <class T>
py::array_t<T> array_of(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict solver_result_dict(const SolverResult& r) {
  py::dict d;
  d["solver"] = r.solver;
  d["accuracy"] = r.accuracy == Accuracy::exact ? "exact" : "approximate";
  d["repeats"] = r.repeats;
  d["qp_index"] = array_of(r.qp_index);
  d["time_us"] = array_of(r.time_us);
  d["form_us"] = array_of(r.form_us);
  d["qp_us"] = array_of(r.qp_us);
  d["iterations"] = array_of(r.iterations);
  d["active_set"] = array_of(r.active_set);
  d["objective_error"] = array_of(r.objective_error);
  d["com_difference"] = array_of(r.com_difference);
  d["time"] = statistics_dict(r.time);
  d["form"] = statistics_dict(r.form);
  d["qp"] = statistics_dict(r.qp);
  d["best"] = statistics_dict(r.best);
  d["cpu"] = statistics_dict(r.cpu);
  d["has_phases"] = r.has_phases;
  d["pass_median_min"] = r.pass_median_min;
  d["pass_median_max"] = r.pass_median_max;
  d["iterations_mean"] = r.iterations_mean;
  d["iterations_max"] = r.iterations_max;
  d["active_set_mean"] = r.active_set_mean;
  d["active_set_max"] = r.active_set_max;
  d["failures"] = r.failures;
  d["objective_error_min"] = r.objective_error_min;
  d["objective_error_max"] = r.objective_error_max;
  d["max_abs_objective_error"] = r.max_abs_objective_error;
  d["max_com_difference"] = r.max_com_difference;
  d["agrees"] = r.agrees;
  d["first_failure"] = r.first_failure;
  return d;
}

py::dict sequence_result_dict(const SequenceResult& s) {
  py::dict d;
  d["setup"] = s.setup;
  d["qps"] = s.qps;
  d["excluded_initial"] = s.excluded_initial;
  d["first_t"] = s.first_t;
  d["last_t"] = s.last_t;
  d["T_min"] = s.T_min;
  d["T_max"] = s.T_max;
  d["com_height_min"] = s.com_height_min;
  d["com_height_max"] = s.com_height_max;
  d["t"] = array_of(s.t);
  d["reference_active_set"] = array_of(s.reference_active_set);
  d["reference_objective"] = array_of(s.reference_objective);
  py::dict solvers;
  for (const SolverResult& r : s.solvers) solvers[py::str(r.solver)] = solver_result_dict(r);
  d["solvers"] = solvers;
  return d;
}

std::vector<const SolverSpec*> specs_of(const py::object& names) {
  std::vector<const SolverSpec*> out;
  if (names.is_none()) {  // as the runner: the table's by_default entries
    for (const SolverSpec& s : solver_table())
      if (s.by_default) out.push_back(&s);
  } else {
    for (const std::string& n : names.cast<std::vector<std::string>>())
      out.push_back(&find_solver(n));
  }
  return out;
}

}  // namespace

void bind_bench(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "bench", "The benchmark runner of `zmpc bench` (docs/bench.md). Times in ticks of one "
               "microsecond unless a name says otherwise.");
  m.attr("OBJECTIVE_TOLERANCE") = kObjectiveTolerance;

  py::enum_<Grid>(m, "Grid").value("uniform", Grid::uniform).value("nonuniform", Grid::nonuniform);
  py::enum_<Accuracy>(m, "Accuracy")
      .value("exact", Accuracy::exact)
      .value("approximate", Accuracy::approximate);

  py::class_<WalkSetup>(m, "WalkSetup",
                        "The closed-loop straight walk a QP sequence comes from "
                        "(WalkSetup(**fields); preview and control_period in ticks).")
      .def(py::init(&from_kwargs<WalkSetup>))
      .def_property("scenario", field_get(&WalkSetup::scenario),
                    field_set(&WalkSetup::scenario, "WalkSetup.scenario"))
      .def_property("samples", field_get(&WalkSetup::samples),
                    field_set(&WalkSetup::samples, "WalkSetup.samples"))
      .def_property("preview", field_get(&WalkSetup::preview),
                    field_set(&WalkSetup::preview, "WalkSetup.preview"))
      .def_property("control_period", field_get(&WalkSetup::control_period),
                    field_set(&WalkSetup::control_period, "WalkSetup.control_period"))
      .def_property("grid", field_get(&WalkSetup::grid),
                    field_set(&WalkSetup::grid, "WalkSetup.grid"))
      .def_property("varying_height", field_get(&WalkSetup::varying_height),
                    field_set(&WalkSetup::varying_height, "WalkSetup.varying_height"))
      .def_property("steps", field_get(&WalkSetup::steps),
                    field_set(&WalkSetup::steps, "WalkSetup.steps"))
      .def_property("weights", field_get(&WalkSetup::weights),
                    field_set(&WalkSetup::weights, "WalkSetup.weights"))
      .def("validate", &WalkSetup::validate)
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"scenario", "samples", "preview", "control_period", "grid",
                                  "varying_height", "steps"});
      });
  m.def("paper_walk", &paper_walk, py::arg("steps") = 10,
        "The paper's walk: N = 75, T = 20 ms, uniform, constant height.");
  m.def("discretisation_scenarios", &discretisation_scenarios, py::arg("steps") = 10,
        "The four Sec. IV variants: uniform, nonuniform_T, varying_h, nonuniform_T+varying_h.");

  py::class_<QpCase>(m, "QpCase", "One QP of a sequence.")
      .def_readonly("problem", &QpCase::problem)
      .def_readonly("t", &QpCase::t, "the control instant [ticks]")
      .def_property_readonly("times", [](const QpCase& q) { return array_of(q.times); },
                             "(N,) int64 sample end times t_1..t_N [ticks]")
      .def_readonly("phase", &QpCase::phase)
      .def_readonly("kind", &QpCase::kind);

  py::class_<WalkSequence>(m, "WalkSequence", "The measured QPs of a walk, in time order.")
      .def_readonly("setup", &WalkSequence::setup)
      .def_readonly("qps", &WalkSequence::qps, "list of QpCase (copies)")
      .def_property_readonly("problems",
                             [](const WalkSequence& s) {
                               py::list l;
                               for (const QpCase& q : s.qps) l.append(q.problem);
                               return l;
                             },
                             "the Problems of the QPs (copies)")
      .def("__len__", [](const WalkSequence& s) { return s.qps.size(); })
      .def_readonly("excluded_initial", &WalkSequence::excluded_initial)
      .def_readonly("first_t", &WalkSequence::first_t)
      .def_readonly("last_t", &WalkSequence::last_t)
      .def_readonly("T_min", &WalkSequence::T_min)
      .def_readonly("T_max", &WalkSequence::T_max)
      .def_readonly("h_min", &WalkSequence::h_min)
      .def_readonly("h_max", &WalkSequence::h_max)
      .def_readonly("com_height_min", &WalkSequence::com_height_min)
      .def_readonly("com_height_max", &WalkSequence::com_height_max);
  m.def(
      "make_walk_sequence",
      [](const WalkSetup& setup) {
        py::gil_scoped_release release;
        return make_walk_sequence(setup);
      },
      py::arg("setup"),
      "Runs the closed loop (exact active set, cold) and records its QPs; ValueError for a "
      "bad setup.");
  m.def("sample_times", [](const WalkSetup& setup, Tick now) {
    std::vector<Tick> times;
    sample_times(setup, now, times);
    return array_of(times);
  }, py::arg("setup"), py::arg("now"));

  m.def("solver_names", []() {
    std::vector<std::string> names;
    for (const SolverSpec& s : solver_table()) names.push_back(s.name);
    return names;
  }, "The solvers of the table, in order.");
  m.def("solver_table", []() {
    py::list l;
    for (const SolverSpec& s : solver_table()) {
      py::dict d;
      d["name"] = s.name;
      d["description"] = s.description;
      d["accuracy"] = s.accuracy;
      d["cubic"] = s.cubic;
      d["by_default"] = s.by_default;
      l.append(d);
    }
    return l;
  });

  py::class_<RunOptions>(m, "RunOptions",
                         "Options of run_sequence (RunOptions(**fields)); progress is given to "
                         "run_sequence itself.")
      .def(py::init(&from_kwargs<RunOptions>))
      .def_property("repeats", field_get(&RunOptions::repeats),
                    field_set(&RunOptions::repeats, "RunOptions.repeats"))
      .def_property("cubic_full_samples", field_get(&RunOptions::cubic_full_samples),
                    field_set(&RunOptions::cubic_full_samples, "RunOptions.cubic_full_samples"))
      .def_property("cubic_min_qps", field_get(&RunOptions::cubic_min_qps),
                    field_set(&RunOptions::cubic_min_qps, "RunOptions.cubic_min_qps"))
      .def_property("cubic_capped_repeats", field_get(&RunOptions::cubic_capped_repeats),
                    field_set(&RunOptions::cubic_capped_repeats, "RunOptions.cubic_capped_repeats"))
      .def("validate", &RunOptions::validate);
  m.def(
      "_run_sequence",
      [](const WalkSequence& sequence, const py::object& solvers, RunOptions options,
         const py::object& progress) {
        const std::vector<const SolverSpec*> specs = specs_of(solvers);
        options.progress = progress_of(progress);
        std::unique_ptr<SequenceResult> result;
        {
          py::gil_scoped_release release;
          result = std::make_unique<SequenceResult>(run_sequence(sequence, specs, options));
        }
        return sequence_result_dict(*result);
      },
      py::arg("sequence"), py::arg("solvers"), py::arg("options"), py::arg("progress"));

  py::class_<BenchOptions>(m, "BenchOptions",
                           "Options of run_bench, as `zmpc bench`'s (BenchOptions(**fields)).")
      .def(py::init(&from_kwargs<BenchOptions>))
      .def_property("quick", field_get(&BenchOptions::quick),
                    field_set(&BenchOptions::quick, "BenchOptions.quick"))
      .def_property("repeats", field_get(&BenchOptions::repeats),
                    field_set(&BenchOptions::repeats, "BenchOptions.repeats"))
      .def_property("sizes", field_get(&BenchOptions::sizes),
                    field_set(&BenchOptions::sizes, "BenchOptions.sizes"))
      .def_property("solvers", field_get(&BenchOptions::solvers),
                    field_set(&BenchOptions::solvers, "BenchOptions.solvers"))
      .def_property("steps", field_get(&BenchOptions::steps),
                    field_set(&BenchOptions::steps, "BenchOptions.steps"))
      .def_property("scenarios", field_get(&BenchOptions::scenarios),
                    field_set(&BenchOptions::scenarios, "BenchOptions.scenarios"))
      .def("validate", &BenchOptions::validate)
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"quick", "repeats", "sizes", "solvers", "steps", "scenarios"});
      });

  py::class_<BenchResult>(m, "BenchResult", "What run_bench measured.")
      .def("to_json", &bench_json, "bench.json's text (docs/bench.md, Sec. 5).")
      .def(
          "to_dict",
          [](const BenchResult& r) {
            return py::module_::import("json").attr("loads")(bench_json(r));
          },
          "bench.json as a dict.")
      .def("table", &bench_table, "The tables `zmpc bench` prints.")
      .def("write_json", &write_bench_json, py::arg("directory"),
           "Writes DIRECTORY/bench.json (atomically); returns its path.")
      .def_property_readonly("walk", [](const BenchResult& r) {
        return sequence_result_dict(r.walk);
      })
      .def_property_readonly("sweep", [](const BenchResult& r) {
        py::list l;
        for (const SequenceResult& s : r.sweep) l.append(sequence_result_dict(s));
        return l;
      })
      .def_property_readonly("scenarios", [](const BenchResult& r) {
        py::list l;
        for (const SequenceResult& s : r.scenarios) l.append(sequence_result_dict(s));
        return l;
      })
      .def_readonly("elapsed_s", &BenchResult::elapsed_s);
  m.def(
      "_run_bench",
      [](BenchOptions options, const py::object& progress) {
        options.progress = progress_of(progress);
        std::unique_ptr<BenchResult> result;
        {
          py::gil_scoped_release release;
          result = std::make_unique<BenchResult>(run_bench(options));
        }
        // Drop the copies of the Python callback here, with the GIL held.
        result->options.progress = nullptr;
        result->run.progress = nullptr;
        return result;
      },
      py::arg("options"), py::arg("progress"));

  m.def("quantile", &quantile, py::arg("samples"), py::arg("q"),
        "The q-quantile by linear interpolation (numpy.percentile's default).");
  m.def("summarize", [](const std::vector<double>& s) { return statistics_dict(summarize(s)); },
        py::arg("samples"));
  m.def("log_log_slope", &log_log_slope, py::arg("x"), py::arg("y"));
}

}  // namespace zmpc::python
