// `aerie campaign`: seeded lockstep trials of one scenario, run in parallel child processes
// (each `aerie demo --lockstep --seed S ... --out OUT/trials/seed-S`, its output in
// OUT/trials/seed-S/trial.log), folded into OUT/trials.csv, aggregates.csv, campaign.json and
// campaign.html (campaign_results.hpp). Reproducible from the seed list: a trial is a function
// of (scenario, arena, fleet, seed, duration, agents, faults), so the same options give the same
// rows (wall_time_s aside) wherever and in whatever order they run.
//
//   aerie campaign --seeds 1-100 [--fault KIND@T ...] [--jobs N] --out DIR   run them here
//   aerie campaign --seeds 1-5 --fault-set none --fault-set gs-killed@60,packet-loss@0:0.3 ...
//       every seed once per fault set (trials/seed-S-FAULTS), and a table of the sets side by
//       side (fault-table.md, printed at the end); --fault-table: none and each fault kind alone
//       (kFaultTable)
//   aerie campaign --seeds 1-100 ... --out DIR --emit-jobs FILE   write the trials' commands,
//       one per line (its status: whether the trial wrote its summary), for GNU parallel (`parallel
//       --sshlogin HOSTS < FILE`: the paths must be the same on every host), and FILE.sbatch, a
//       Slurm job array running line $SLURM_ARRAY_TASK_ID of FILE; nothing runs
//   aerie campaign --merge DIR... --out DIR   fold trials run elsewhere (campaign_results.hpp,
//       collect_trials) into the results
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace aerie::cli {

struct CampaignOptions {
  std::filesystem::path source_dir;  // where deploy/ is
  std::filesystem::path aerie;       // the aerie binary the trials run
  // A scenario file, or the name of one in deploy/scenarios/ ("ch3").
  std::string scenario = "ch3";
  std::filesystem::path arena;      // empty: the demo's default
  std::filesystem::path fleet;      // empty: the demo's default
  std::string seeds;                // parse_seed_list
  std::vector<std::string> faults;  // every trial's, KIND@T[:ARG] (sil/fault_plan.hpp)
  // Each a fault set every seed runs with: "none", or KIND@T[:ARG] specs joined by ','. Not
  // with `faults`.
  std::vector<std::string> fault_sets;
  bool fault_table = false;  // the sets of kFaultTable before `fault_sets`
  int jobs = 0;              // trials at once; 0: every core
  double duration_s = 1200;  // [s] simulated per trial
  int agents = 3;
  std::filesystem::path out = "build/campaign";
  std::optional<std::filesystem::path> emit_jobs;
  std::vector<std::filesystem::path> merge;
};

// The fault sets of --fault-table: no fault, then each kind alone, injected once the mission
// flies (60 s after START; packet loss from the start).
inline const std::vector<std::string> kFaultTable = {"none",
                                                     "gs-killed@60",
                                                     "mav-lost@60",
                                                     "rtk-link-down@60",
                                                     "corrections-stopped@60",
                                                     "packet-loss@0:0.3"};

// Runs, emits or merges as the options say, printing progress on stdout (a bar with ETA on a
// terminal, a line per trial otherwise). SIGINT and SIGTERM stop the running trials and write
// the results of those that ended. Returns 0 when every trial wrote its summary (completed or
// not: campaign.json counts them), 1 when one did not or the campaign was interrupted, 2 for
// bad options (one line on stderr naming what is wrong, nothing run or written).
int run_campaign(const CampaignOptions& options);

}  // namespace aerie::cli
