// The suite commands of the CLI (`fitbench run`, `leaderboard`, `export`,
// `report`), as functions so tests drive them. They print to stdout/stderr and
// return the exit code; bad input throws (SuiteError, std::runtime_error).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace fitbench::cli {

struct RunCommand {
  std::string suite;       // empty: the default suite
  std::string db = "results/fitbench.db";
  int jobs = 0;
  bool force = false, quiet = false;
  std::string baseline, write_baseline;
  long max_episodes = -1;
  double budget_us = 0;    // > 0: overrides every episode's update budget  // stop after this many new episodes (tests of interruption)
  int shard_k = 1, shard_n = 1;  // run shard K of N (suite.h, shardOf)
};
int run(const RunCommand& c);

// `fitbench slurm`: writes an sbatch job array (task K runs shard K/N into
// OUT/shards/shard-K.db) and a merge job (merge, leaderboard, report) into OUT;
// with `submit`, submits both, the merge with --dependency=afterok on the array,
// and prints the job ids. The fitbench that writes the scripts is the one they run.
struct SlurmCommand {
  std::string suite;           // empty: the default suite
  int shards = 2;
  int cpus_per_task = 1;       // --jobs of each shard
  std::string partition, time;  // empty: the cluster's defaults; time as [D-]HH:MM:SS
  std::string out = "results/slurm";
  bool submit = false;
};
int slurm(const SlurmCommand& c);
int leaderboard(const std::string& db, const std::string& suite);
// The nightly history: `record` appends the suite's headline figures under this
// code version (success rate, median peak |F| and |T|, median latency p99 and the
// episode count per controller variant) to the database's history table;
// `json_out` writes them as Google Benchmark JSON (one "benchmark" per figure,
// for benchmark-tracking tools); `csv_out` writes the whole history; the history
// is printed as Markdown.
int history(const std::string& db, const std::string& suite, bool record, const std::string& json_out,
            const std::string& csv_out);
int clearanceLeaderboard(const std::string& db, const std::string& suite, int bins);
// Merges results databases into `out` (ResultsDb::merge); exit 1 on a conflict.
int merge(const std::string& out, const std::vector<std::string>& inputs);
int latency(const std::string& db, const std::string& suite);
int exportResults(const std::string& db, const std::string& suite, const std::string& format, bool all_versions,
                  FILE* out = stdout);
int report(const std::string& db, const std::string& suite, const std::string& out_dir);

}  // namespace fitbench::cli
