#pragma once
// The outputs of `zmpc bench` (docs/bench.md, Sec. 5): bench.json, the printed table, and
// the plotting script tools/plot_bench.py.

#include <string>

#include "zmpc/bench/runner.hpp"

namespace zmpc::bench {

/// bench.json's text (the schema: docs/bench.md, Sec. 5).
std::string bench_json(const BenchResult& result);
/// The printed tables.
std::string bench_table(const BenchResult& result);
/// The files of DIR that `zmpc bench` writes: bench.json and the plots.
inline constexpr const char* kBenchOutputs[] = {"bench.json", "fig1.png", "scaling.png",
                                                "scenarios.png", "fig1.svg", "scaling.svg",
                                                "scenarios.svg"};
/// Throws std::runtime_error naming the first of DIR's outputs (or DIR itself) that exists
/// and is not ours to replace: DIR not a directory, or an output (or bench.json.tmp) a
/// symlink, FIFO, device or directory. `zmpc bench` checks this before it runs.
void check_bench_outputs(const std::string& directory);
/// Writes DIR/bench.json (DIR created if missing) as bench.json.tmp, renamed when complete
/// (write_text_file); returns its path. Throws std::runtime_error when it cannot be written,
/// and as check_bench_outputs.
std::string write_bench_json(const BenchResult& result, const std::string& directory);

/// tools/plot_bench.py: `explicit_path` if given, else $ZMPC_BENCH_PLOT_SCRIPT, else
/// <executable dir>/../share/zmpc/plot_bench.py, else the installed path, else the source
/// tree's; "" when none exists (as walking::find_plot_script).
std::string find_bench_plot_script(const std::string& explicit_path = "");

}  // namespace zmpc::bench
