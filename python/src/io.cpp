// Python bindings of the io layer: the JSON problem and solution of `zmpc solve`
// (include/zmpc/io/problem_json.hpp, docs/io.md), and the entry point that mirrors the CLI,
// which solves with the same solver table as apps/zmpc/solve_command.cpp
// (include/zmpc/io/solve.hpp; docs/python.md).

#include <limits>
#include <string>

#include "solvers.hpp"
#include "zmpc/io/problem_json.hpp"
#include "zmpc/io/solve.hpp"

namespace zmpc::python {
namespace {

/// JSON text from a str (as is) or from a dict/list (json.dumps; numpy arrays and scalars
/// are converted with tolist()). NaN and infinities are written as NaN/Infinity, which the
/// strict reader then rejects naming the field (the format writes an unbounded bound as
/// null).
std::string json_text(const py::handle& obj, const char* what) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::isinstance<py::bytes>(obj)) return obj.cast<std::string>();
  if (py::isinstance<py::dict>(obj)) {
    const py::cpp_function to_list([](const py::object& o) -> py::object {
      if (py::hasattr(o, "tolist")) return o.attr("tolist")();
      throw py::type_error("Object of type " +
                           std::string(py::str(o.get_type().attr("__name__"))) +
                           " is not JSON serializable");
    });
    return py::module_::import("json").attr("dumps")(obj, py::arg("default") = to_list)
        .cast<std::string>();
  }
  throw py::type_error(std::string(what) + ": expected a dict or a JSON string, got " +
                       std::string(py::str(obj.get_type().attr("__name__"))));
}

bool is_path(const py::handle& obj) {
  return py::isinstance(obj, py::module_::import("os").attr("PathLike"));
}

/// A problem from a zmpc.Problem (copied), a dict or JSON string (parsed and validated), or
/// an os.PathLike (read_problem_file: messages prefixed by the file name).
Problem problem_of(const py::handle& obj) {
  if (py::isinstance<Problem>(obj)) return obj.cast<Problem>();
  if (is_path(obj))
    return read_problem_file(path_string(obj, "problem"));
  const std::string text = json_text(obj, "problem");
  py::gil_scoped_release release;
  return problem_from_json(text);
}

/// The entry of the shared solver table (src/io/solve.cpp, as `zmpc solve`).
const SolverEntry& find_solver(const std::string& name) {
  const SolverEntry* s = find_solver_entry(name);
  if (s == nullptr)
    throw py::value_error("solver='" + name + "': unknown solver (available: " +
                          available_solvers() + ")");
  if (s->solve == nullptr)
    throw py::value_error("solver='" + name + "': " + s->description +
                          " is not available yet (available: " + available_solvers() + ")");
  return *s;
}

/// The text `zmpc solve` would print for this problem and these options.
std::string solve_json(const py::object& problem_obj, const std::string& solver,
                       const py::object& mode_obj, const py::object& max_iterations_obj,
                       int indent, const py::object& guess_obj) {
  const SolverEntry& entry = find_solver(solver);
  SolveRequest options;
  if (!mode_obj.is_none()) {
    if (!py::isinstance<py::str>(mode_obj))
      throw py::type_error("mode = " + value_string(mode_obj) + ": expected a str or None, got " +
                           type_name(mode_obj));
    options.mode = mode_obj.cast<std::string>();
  }
  if (!options.mode.empty()) {
    if (entry.modes == nullptr)
      throw py::value_error("mode='" + options.mode + "': solver '" + entry.name +
                            "' has no modes");
    if (!is_listed(options.mode, entry.modes))
      throw py::value_error("mode='" + options.mode + "': unknown mode of solver '" +
                            entry.name + "' (available: " + entry.modes + ")");
  }
  if (!max_iterations_obj.is_none()) {
    // The range of `zmpc solve --max-iterations`.
    const long long n = to_integer(max_iterations_obj, "max_iterations",
                                   std::numeric_limits<int>::min(), 1000000000);
    if (n < 1)
      throw py::value_error("max_iterations = " + std::to_string(n) + ": must be at least 1");
    options.max_iterations = static_cast<int>(n);
    if (!entry.takes_max_iterations)
      throw py::value_error("max_iterations: solver '" + std::string(entry.name) +
                            "' has no iteration limit");
  }
  // `zmpc solve --no-guess` is guess_violation_peaks=False.
  options.guess_violation_peaks = field_value<bool>(guess_obj, "guess_violation_peaks");
  if (!options.guess_violation_peaks && !entry.takes_guess)
    throw py::value_error("guess_violation_peaks: solver '" + std::string(entry.name) +
                          "' has no cold-start guess");
  const Problem problem = problem_of(problem_obj);
  // A size no solver can be built for: the reader's message, as `zmpc solve` gives it (the
  // size is check_problem's first test). Other faults are the solver's invalid_problem.
  if (problem.size() == 0 || problem.size() > ProblemLimits{}.max_samples) validate(problem);
  py::gil_scoped_release release;
  SolverRun run;
  entry.solve(problem, options, run);
  run.info.message = run.message.c_str();
  return solution_to_json(problem, run.solution, run.info, entry.name, indent);
}

}  // namespace

void bind_io(py::module_& m) {
  m.attr("MAX_JSON_BYTES") = kMaxJsonBytes;
  m.def(
      "problem_from_json",
      [](const py::object& text, const ProblemLimits& limits) {
        const std::string t = json_text(text, "text");
        py::gil_scoped_release release;
        return problem_from_json(t, limits);
      },
      py::arg("text"), py::arg("limits") = ProblemLimits{},
      "Parses and validates a problem in the JSON format of `zmpc solve` (a str, or a dict "
      "as json.load gives it). ValueError with the reader's one-line message.");
  m.def(
      "problem_to_json",
      [](const Problem& p, int indent) { return problem_to_json(p, indent); },
      py::arg("problem"), py::arg("indent") = 2,
      "The problem as JSON text that problem_from_json reads back exactly (indent < 0: one "
      "line).");
  m.def(
      "read_problem_file",
      [](const py::object& path, const ProblemLimits& limits) {
        const std::string p = path_string(path, "path");
        py::gil_scoped_release release;
        return read_problem_file(p, limits);
      },
      py::arg("path"), py::arg("limits") = ProblemLimits{},
      "Reads a problem file (\"-\": standard input); messages are prefixed by the file name.");
  m.def(
      "solution_to_json",
      [](const Problem& p, const Solution& s, const Info& info, const std::string& solver,
         int indent) {
        SolveInfo i = info.info;
        i.message = info.message.c_str();
        return solution_to_json(p, s, i, solver, indent);
      },
      py::arg("problem"), py::arg("solution"), py::arg("info"), py::arg("solver"),
      py::arg("indent") = 2,
      "The solution file of `zmpc solve` (objective and kkt recomputed from the problem).");
  m.def("_solve_json", &solve_json, py::arg("problem"), py::arg("solver") = "as",
        py::arg("mode") = py::none(), py::arg("max_iterations") = py::none(),
        py::arg("indent") = 2, py::arg("guess_violation_peaks") = true,
        "The JSON text `zmpc solve` prints (see zmpc.solve).");
  m.def("_available_solvers", &available_solvers);

  // JSON methods of Problem.
  auto problem = py::reinterpret_borrow<py::class_<Problem>>(m.attr("Problem"));
  problem
      .def_static(
          "from_json",
          [](const py::object& text, const ProblemLimits& limits) {
            const std::string t = json_text(text, "text");
            py::gil_scoped_release release;
            return problem_from_json(t, limits);
          },
          py::arg("text"), py::arg("limits") = ProblemLimits{},
          "From the JSON of `zmpc solve` (str or dict); parsed strictly and validated, "
          "ValueError naming the field otherwise.")
      .def_static(
          "read",
          [](const py::object& path, const ProblemLimits& limits) {
            const std::string p = path_string(path, "path");
            py::gil_scoped_release release;
            return read_problem_file(p, limits);
          },
          py::arg("path"), py::arg("limits") = ProblemLimits{}, "From a JSON problem file.")
      .def(
          "to_json", [](const Problem& p, int indent) { return problem_to_json(p, indent); },
          py::arg("indent") = 2, "JSON text that from_json reads back exactly.")
      .def(
          "to_dict",
          [](const Problem& p) {
            return py::module_::import("json").attr("loads")(problem_to_json(p, -1));
          },
          "The JSON document as a dict (unbounded bounds are None).");
}

}  // namespace zmpc::python
