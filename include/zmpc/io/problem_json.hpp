#pragma once
// The JSON files of `zmpc solve`: one problem in, one solution out (docs/io.md).
//
// Problem:
//   {"weights": {"zmp": w, "velocity": w, "acceleration": w, "jerk": w},
//    "initial_state": {"h": h0, "zmp" | "com": [x, y], "velocity": [x, y],
//                      "acceleration": [x, y]},
//    "preview": [{"T": s, "h": s2, "theta": rad, "zmp_ref": [x, y],
//                 "zmp_min": [a, b], "zmp_max": [a, b]}, ...]}     (N = preview size)
// and, optionally, footstep variables (Sec. IV-C; docs/formulation.md Sec. 7):
//    top level  "footsteps": [{"weight": mu, "theta": rad, "shift_min": [a, b],
//                              "shift_max": [a, b]}, ...]
//    per sample "footsteps": [{"index": i, "share": a}, ...]   (at most 2 entries)
//
// Reading is strict, so that a typo cannot silently keep a default:
//  - every key above is required (initial_state takes exactly one of "zmp" and "com";
//    with "com" the ZMP is z = c - h0 * cddot, InitialState::from_com), except the two
//    "footsteps" keys; within a footstep or a share every key is required;
//  - unknown and duplicate keys are rejected, naming the key;
//  - numbers must be JSON numbers (no strings, booleans or null) and finite: a literal that
//    overflows a double (1e999) is rejected. The one exception: an element of zmp_min,
//    zmp_max, shift_min or shift_max may be null, meaning unbounded (-inf for the minima,
//    +inf for the maxima); a share's index must be an integer >= 0;
//  - vectors are arrays of exactly 2 numbers;
//  - the result is then checked by zmpc::check_problem() (sizes, signs, ranges, T^3/6 != h*T,
//    zmp_min < zmp_max), whose messages use the same field names.
// Every error is a std::invalid_argument with a one-line message naming the field, the sample
// index and the value, e.g. `preview[3].zmp_min: expected an array of 2 numbers, got "abc"`
// or `preview[12].T = -0.01: must lie in [min_T, max_T] seconds`.
//
// The JSON library stays out of this header (text in, text out), so that users of zmpc::zmpc
// need no JSON package and the solver core carries no JSON types; the parser is private to
// src/io/problem_json.cpp.

#include <cstddef>
#include <string>
#include <string_view>

#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc {

/// Inputs larger than this are refused before parsing (a problem of max_samples = 100000
/// samples, pretty-printed, takes about 30 MB).
inline constexpr std::size_t kMaxJsonBytes = std::size_t{64} << 20;

/// Parses and validates a problem. Throws std::invalid_argument (see above); malformed JSON
/// gives `invalid JSON at line L, column C (in FIELD): ...`.
Problem problem_from_json(std::string_view text, const ProblemLimits& limits = {});

/// Reads a problem file ("-" reads standard input). Messages are prefixed by the file name
/// ("<stdin>" for "-"): `walk.json: preview[3].T = ...`. An unreadable or oversized file is
/// a std::invalid_argument too.
Problem read_problem_file(const std::string& path, const ProblemLimits& limits = {});

/// The problem as JSON text that problem_from_json reads back exactly (doubles are written
/// with the shortest representation that round-trips; infinite bounds as null).
/// indent < 0 writes one line. Throws std::invalid_argument naming the field for a NaN, or an
/// infinity other than a bound's, which JSON cannot hold.
std::string problem_to_json(const Problem& problem, int indent = 2);

/// The solution file:
///   {"status", "solver", "objective", "iterations", "added", "removed", "active_set_size",
///    "kkt": {...}, "time_us", ["message",] "samples": [{"jerk", "zmp", "com", "velocity",
///    "acceleration"}, ...], ["footsteps": [{"shift", "world_shift", "multiplier"}, ...]]}
/// where samples[k] (k = 0..N-1) holds the jerk u_k applied from sample k to k+1 and the
/// state reached at sample k+1. "objective" and "kkt" are recomputed from the problem data
/// (zmpc::objective, zmpc::compute_kkt_residuals), not taken from the solver; the counters
/// and the time come from info. Non-finite numbers (a failed solve) are written as null.
/// "footsteps" is written when the problem has footstep variables: s_i (own frame),
/// R(theta_i) s_i and the bound multiplier nu_i. A solution whose sizes are not the
/// problem's gives, with status invalid_problem (a solver that rejected the problem), the
/// status, solver, counters, time and message only; with any other status it throws
/// std::invalid_argument.
std::string solution_to_json(const Problem& problem, const Solution& solution,
                             const SolveInfo& info, std::string_view solver, int indent = 2);

/// The whole content of a file ("-": standard input). Throws std::invalid_argument
/// `PATH: cannot open: REASON`, `PATH: larger than N bytes`, ...
std::string read_text_file(const std::string& path, std::size_t max_bytes = kMaxJsonBytes);

/// Writes text to PATH.tmp, then renames it to PATH, so that PATH is either the complete new
/// content or untouched; PATH.tmp is removed on failure. Throws std::runtime_error
/// `PATH: cannot write: REASON`, and that of require_replaceable for PATH.tmp.
void write_text_file(const std::string& path, std::string_view text);

/// Throws std::runtime_error `PATH: exists and is not a regular file: not replaced` when PATH
/// names a symlink, FIFO, device, socket or directory (lstat): what a file of our own may be
/// renamed over or truncated without touching anything else.
void require_replaceable(const std::string& path);

}  // namespace zmpc
