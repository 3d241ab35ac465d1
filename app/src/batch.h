#pragma once
/// `exitance batch`: many cases, `jobs` at a time, each solved by its own `exitance solve`
/// process into OUT/<case name>/, so that one case's failure (bad input, a crash, memory)
/// is recorded and the rest go on.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "exitance/report/batch.h"

namespace exitance::app {

struct BatchOptions {
    std::vector<std::string> inputs;  ///< case files, or folders searched for *.toml
    std::filesystem::path out = "out";
    int jobs = 1;
    int shard = 0, shards = 1;            ///< --shard I/N: cases I, I + N, I + 2N, ...
    bool resume = false;                  ///< skip cases whose summary.json is complete
    std::vector<std::string> solve_args;  ///< passed on to each `exitance solve`
    int threads = 0;                      ///< per case; 0: the machine's cores / jobs
    std::filesystem::path exe;            ///< this program
};

/// Every case file the inputs name, folders searched recursively, in sorted order, then
/// this shard's share. Throws scene::InputError for an input that does not exist, or a
/// shard that takes no case.
std::vector<std::string> batch_cases(const BatchOptions& o);

/// Parses "I/N" (0 <= I < N). Throws scene::InputError.
void parse_shard(const std::string& text, BatchOptions& o);

struct BatchRun {
    std::vector<report::BatchRow> rows;  ///< in case order
    int exit_code = 0;  ///< 0; 3 when a case stopped at max_shots; 4 when one failed
};

/// Runs the cases; `on_done` sees each row as its case ends (done of total). batch.csv is
/// rewritten after each case, so a long batch can be watched; batch.html is written at the end.
BatchRun run_batch(const BatchOptions& o,
                   const std::function<void(const report::BatchRow&, std::size_t done,
                                            std::size_t total)>& on_done = {});

}  // namespace exitance::app
