#include "cli/campaign.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>

#include "cli/campaign_results.hpp"
#include "protocol/atomic_file.hpp"
#include "protocol/child_process.hpp"
#include "sil/fault_plan.hpp"

namespace aerie::cli {

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int signo) { g_stop_signal = signo; }

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789@%+=:,./-_") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto t = static_cast<long>(std::lround(s));
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  return fmt::format("{}m{:02}s", t / 60, t % 60);
}

std::filesystem::path scenario_file(const CampaignOptions& o) {
  const std::filesystem::path given(o.scenario);
  if (std::filesystem::exists(given)) return std::filesystem::absolute(given);
  const std::filesystem::path named = o.source_dir / "deploy/scenarios" / (o.scenario + ".yaml");
  if (o.scenario.find('/') == std::string::npos && std::filesystem::exists(named)) return named;
  throw std::invalid_argument(fmt::format("--scenario {}: neither a file nor a scenario of {}",
                                          o.scenario,
                                          (o.source_dir / "deploy/scenarios").string()));
}

// One trial: a seed with a fault set, and where its demo writes.
struct Trial {
  std::uint64_t seed = 0;
  std::vector<std::string> faults;  // canonical specs (sil::to_spec)
  std::filesystem::path folder;
};

// The specs of a fault set ("none", or specs joined by ','), canonical: mav-lost gets its MAV.
// @throws std::invalid_argument for a bad spec.
std::vector<std::string> canonical_faults(const std::vector<std::string>& specs, int agents) {
  std::vector<std::string> out;
  for (const std::string& spec : specs) {
    sil::Fault f = sil::parse_fault(spec);
    if (f.kind == sil::FaultKind::kMavLost && !f.mav_id) f.mav_id = agents;
    out.push_back(sil::to_spec(f));
  }
  return out;
}

std::vector<std::string> split_set(const std::string& set) {
  std::vector<std::string> specs;
  if (set == "none") return specs;
  std::size_t at = 0;
  while (at <= set.size()) {
    const std::size_t comma = std::min(set.find(',', at), set.size());
    if (comma == at)
      throw std::invalid_argument(
          fmt::format("--fault-set '{}': an empty fault (\"none\", or KIND@T[:ARG],...)", set));
    specs.push_back(set.substr(at, comma - at));
    at = comma + 1;
  }
  return specs;
}

// Every seed with every fault set, set by set; the folders seed-S (one set) or seed-S-FAULTS.
std::vector<Trial> plan_trials(const std::vector<std::uint64_t>& seeds,
                               const std::vector<std::vector<std::string>>& sets,
                               const std::filesystem::path& out) {
  std::vector<Trial> trials;
  for (const auto& set : sets)
    for (std::uint64_t seed : seeds) {
      std::string name = fmt::format("seed-{}", seed);
      if (sets.size() > 1)
        name = fmt::format("{}-{}", name,
                           set.empty() ? "none" : fmt::format("{}", fmt::join(set, "+")));
      trials.push_back({seed, set, out / "trials" / name});
    }
  return trials;
}

// The trial's `aerie demo` command line.
std::vector<std::string> trial_argv(const CampaignOptions& o, const std::filesystem::path& scenario,
                                    const Trial& trial) {
  const std::uint64_t seed = trial.seed;
  const std::filesystem::path& folder = trial.folder;
  std::vector<std::string> argv = {o.aerie.string(),
                                   "demo",
                                   "--lockstep",
                                   "--seed",
                                   std::to_string(seed),
                                   "--agents",
                                   std::to_string(o.agents),
                                   "--duration",
                                   fmt::format("{}", o.duration_s),
                                   "--scenario",
                                   scenario.string(),
                                   "--out",
                                   folder.string(),
                                   "--no-bus-log"};
  if (!o.arena.empty()) argv.insert(argv.end(), {"--arena", std::filesystem::absolute(o.arena)});
  if (!o.fleet.empty()) argv.insert(argv.end(), {"--fleet", std::filesystem::absolute(o.fleet)});
  for (const std::string& f : trial.faults) argv.insert(argv.end(), {"--fault", f});
  return argv;
}

nlohmann::json meta_json(const CampaignOptions& o, const std::filesystem::path& scenario,
                         const std::vector<Trial>& trials,
                         const std::vector<std::vector<std::string>>& sets) {
  nlohmann::json m;
  m["scenario"] = scenario.string();
  m["seeds"] = o.seeds;
  m["trials_asked"] = trials.size();
  m["faults"] = o.faults;
  if (sets.size() > 1) {
    nlohmann::json js = nlohmann::json::array();
    for (const auto& set : sets) js.push_back(set);
    m["fault_sets"] = js;
  }
  m["duration_s"] = o.duration_s;
  m["agents"] = o.agents;
  return m;
}

int emit_jobs(const CampaignOptions& o, const std::filesystem::path& scenario,
              const std::vector<std::uint64_t>& seeds,
              const std::vector<std::vector<std::string>>& sets) {
  const std::filesystem::path out = std::filesystem::absolute(o.out);
  const std::filesystem::path file = std::filesystem::absolute(*o.emit_jobs);
  const std::vector<Trial> trials = plan_trials(seeds, sets, out);
  std::string lines;
  for (const Trial& trial : trials) {
    const std::filesystem::path& folder = trial.folder;
    std::string cmd;
    for (const std::string& a : trial_argv(o, scenario, trial)) {
      if (!cmd.empty()) cmd += ' ';
      cmd += shell_quote(a);
    }
    // The job's status is whether the trial wrote its summary (a mission that did not complete
    // is a result, exit 1 of the demo), so GNU parallel and Slurm count the trials that failed.
    lines +=
        fmt::format("mkdir -p {0} && {1} > {2} 2>&1; test -s {3}\n", shell_quote(folder.string()),
                    cmd, shell_quote((folder / "trial.log").string()),
                    shell_quote((folder / "summary.json").string()));
  }
  write_file_atomically(file, lines);
  const std::string merge =
      fmt::format("{} campaign --merge {} --out {}", shell_quote(o.aerie.string()),
                  shell_quote(out.string()), shell_quote(out.string()));
  const std::string sbatch = fmt::format(
      "#!/bin/bash\n"
      "# aerie campaign: {0} trials of {1}, one per task of a Slurm job array. Each runs line\n"
      "# $SLURM_ARRAY_TASK_ID of the job file (paths as on the submitting host: a shared file\n"
      "# system). Submit with `sbatch {2}`; once every task ended, fold the results with\n"
      "#   {3}\n"
      "#SBATCH --job-name=aerie-campaign\n"
      "#SBATCH --array=1-{0}\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --output={4}/slurm-%A_%a.out\n"
      "set -euo pipefail\n"
      "line=$(sed -n \"${{SLURM_ARRAY_TASK_ID}}p\" {5})\n"
      "exec bash -c \"$line\"\n",
      trials.size(), scenario.filename().string(), shell_quote(file.string() + ".sbatch"), merge,
      out.string(), shell_quote(file.string()));
  write_file_atomically(file.string() + ".sbatch", sbatch);
  std::filesystem::permissions(file.string() + ".sbatch", std::filesystem::perms::owner_exec,
                               std::filesystem::perm_options::add);
  std::filesystem::create_directories(out);
  write_file_atomically(out / "campaign-meta.json",
                        meta_json(o, scenario, trials, sets).dump(2) + "\n");
  fmt::print("wrote {} ({} trials, one command a line) and {}.sbatch\n", file.string(),
             trials.size(), file.string());
  fmt::print("run them:   parallel --sshlogin : < {}   (or sbatch {}.sbatch)\n", file.string(),
             file.string());
  fmt::print("then merge: {}\n", merge);
  return 0;
}

int merge(const CampaignOptions& o) {
  CampaignResults results;
  results.trials = collect_trials(o.merge);
  for (const std::filesystem::path& d : o.merge) {
    const std::filesystem::path meta = d / "campaign-meta.json";
    if (std::filesystem::exists(meta) && results.meta.empty()) {
      std::ifstream in(meta);
      results.meta = nlohmann::json::parse(in, nullptr, false);
      if (results.meta.is_discarded()) results.meta = nlohmann::json::object();
    }
  }
  nlohmann::json merged = nlohmann::json::array();
  for (const std::filesystem::path& d : o.merge) merged.push_back(d.string());
  results.meta["merged_from"] = merged;
  write_results(results, o.out);
  int failed = 0;
  for (const TrialRow& r : results.trials) failed += r.status == "failed";
  fmt::print("merged {} trials ({} failed) into {}\n", results.trials.size(), failed,
             (o.out / "campaign.html").string());
  return failed == 0 ? 0 : 1;
}

class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), tty_(::isatty(STDOUT_FILENO) == 1) {}

  void trial_done(const TrialRow& r, std::size_t done, std::size_t running) {
    if (tty_) fmt::print("\r\033[K");
    std::string figures;
    if (r.status != "failed")
      figures =
          fmt::format(", {} delivered, {} points, min separation {:.2f} m",
                      r.figures.at("discs_delivered"), r.figures.at("points"),
                      r.figures.count("min_separation_m") ? r.figures.at("min_separation_m") : NAN);
    fmt::print("seed {}: {}{} [{}/{}, ETA {}]\n", r.seed, r.status, figures, done, total_,
               duration_text(eta(done)));
    std::fflush(stdout);
    bar(done, running);
  }
  void bar(std::size_t done, std::size_t running) {
    if (!tty_) return;
    constexpr int kCells = 30;
    const int full = static_cast<int>(kCells * done / std::max<std::size_t>(total_, 1));
    fmt::print("\r\033[K[{}{}] {}/{} trials, {} running, {} elapsed, ETA {}",
               std::string(static_cast<std::size_t>(full), '#'),
               std::string(static_cast<std::size_t>(kCells - full), '.'), done, total_, running,
               duration_text(elapsed()), duration_text(eta(done)));
    std::fflush(stdout);
  }
  void end() {
    if (tty_) fmt::print("\n");
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  // The wall time per ended trial so far (the parallel slots included), times what is left.
  double eta(std::size_t done) const {
    if (done == 0) return NAN;
    return elapsed() / static_cast<double>(done) * static_cast<double>(total_ - done);
  }

  std::size_t total_;
  bool tty_;
  Clock::time_point start_ = Clock::now();
};

int run_here(const CampaignOptions& o, const std::filesystem::path& scenario,
             const std::vector<std::uint64_t>& seeds,
             const std::vector<std::vector<std::string>>& sets) {
  const int jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::filesystem::create_directories(o.out / "trials");
  const std::vector<Trial> trials = plan_trials(seeds, sets, o.out);
  struct Running {
    const Trial* trial;
    std::unique_ptr<ChildProcess> child;
  };
  std::deque<const Trial*> pending;
  for (const Trial& t : trials) pending.push_back(&t);
  std::vector<Running> running;
  CampaignResults results;
  results.meta = meta_json(o, scenario, trials, sets);
  results.meta["jobs"] = jobs;
  std::string what;
  if (sets.size() > 1)
    what = fmt::format(", {} seeds x {} fault sets", seeds.size(), sets.size());
  else if (!sets.front().empty())
    what = ", faults " + fmt::format("{}", fmt::join(sets.front(), " "));
  fmt::print("aerie campaign: {} trials of {} ({} simulated s each{}), {} at a time\n",
             trials.size(), scenario.filename().string(), o.duration_s, what, jobs);
  std::fflush(stdout);
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  struct sigaction old_int {
  }, old_term{};
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);
  Progress progress(trials.size());
  const auto finish = [&](Running& r) {
    TrialRow row = read_trial(r.trial->folder);
    if (row.status == "failed") row.faults = fmt::format("{}", fmt::join(r.trial->faults, " "));
    results.trials.push_back(row);
    progress.trial_done(row, results.trials.size(), running.size() - 1);
  };
  while ((!pending.empty() || !running.empty()) && g_stop_signal == 0) {
    while (!pending.empty() && static_cast<int>(running.size()) < jobs) {
      const Trial* trial = pending.front();
      pending.pop_front();
      std::filesystem::remove_all(trial->folder);
      std::filesystem::create_directories(trial->folder);
      ChildOptions co;
      co.argv = trial_argv(o, scenario, *trial);
      co.log = trial->folder / "trial.log";
      running.push_back({trial, std::make_unique<ChildProcess>(std::move(co))});
    }
    progress.bar(results.trials.size(), running.size());
    bool any = false;
    for (std::size_t i = 0; i < running.size();) {
      if (running[i].child->wait_for(std::chrono::milliseconds(0))) {
        finish(running[i]);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
        any = true;
      } else {
        ++i;
      }
    }
    // Nothing ended: wait for the oldest trial a moment (the bar's clock ticks meanwhile).
    if (!any && !running.empty())
      (void)running.front().child->wait_for(std::chrono::milliseconds(500));
  }
  const int stopped_by = g_stop_signal;
  if (stopped_by != 0) {
    progress.end();
    fmt::print(stderr,
               "aerie campaign: {}: stopping {} running trials, writing the results of "
               "the {} that ended\n",
               stopped_by == SIGINT ? "SIGINT" : "SIGTERM", running.size(), results.trials.size());
    running.clear();  // each terminated (SIGTERM, then SIGKILL)
  }
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  progress.end();
  // In the planned order (set by set, seeds as listed), whichever ended first.
  std::map<std::pair<std::string, std::uint64_t>, std::size_t> order;
  for (std::size_t i = 0; i < trials.size(); ++i)
    order[{fmt::format("{}", fmt::join(trials[i].faults, " ")), trials[i].seed}] = i;
  const auto rank = [&](const TrialRow& r) {
    const auto it = order.find({r.faults, r.seed});
    return it == order.end() ? trials.size() : it->second;
  };
  std::stable_sort(results.trials.begin(), results.trials.end(),
                   [&](const TrialRow& a, const TrialRow& b) { return rank(a) < rank(b); });
  results.meta["wall_time_s"] = progress.elapsed();
  results.meta["interrupted"] = stopped_by != 0;
  write_results(results, o.out);
  int failed = 0;
  for (const TrialRow& r : results.trials) failed += r.status == "failed";
  if (sets.size() > 1) {
    const std::string table = fault_table_markdown(results.trials);
    write_file_atomically(o.out / "fault-table.md", table);
    fmt::print("\n{}\n", table);
  }
  fmt::print("{} trials in {} ({} failed); wrote {}\n", results.trials.size(),
             duration_text(progress.elapsed()), failed, (o.out / "campaign.html").string());
  return failed == 0 && stopped_by == 0 ? 0 : 1;
}

}  // namespace

int run_campaign(const CampaignOptions& o) {
  try {
    if (!o.merge.empty()) {
      if (!o.seeds.empty() || !o.faults.empty() || !o.fault_sets.empty() || o.fault_table ||
          o.emit_jobs)
        throw std::invalid_argument("--merge takes folders and --out only");
      return merge(o);
    }
    if (o.seeds.empty()) throw std::invalid_argument("--seeds is required (e.g. --seeds 1-20)");
    const std::vector<std::uint64_t> seeds = parse_seed_list(o.seeds);
    if (!o.faults.empty() && (o.fault_table || !o.fault_sets.empty()))
      throw std::invalid_argument(
          "--fault gives every trial's faults; --fault-set and --fault-table give sets: not both");
    // Every trial gets the faults written out (mav-lost with its MAV), as its summary names them.
    std::vector<std::vector<std::string>> sets;
    std::vector<std::string> set_texts = o.fault_table ? kFaultTable : std::vector<std::string>{};
    set_texts.insert(set_texts.end(), o.fault_sets.begin(), o.fault_sets.end());
    for (const std::string& text : set_texts) {
      std::vector<std::string> set = canonical_faults(split_set(text), o.agents);
      if (std::find(sets.begin(), sets.end(), set) != sets.end())
        throw std::invalid_argument(fmt::format("--fault-set '{}' is given twice", text));
      sets.push_back(std::move(set));
    }
    if (sets.empty()) sets.push_back(canonical_faults(o.faults, o.agents));
    CampaignOptions c = o;
    c.faults = sets.size() == 1 ? sets.front() : std::vector<std::string>{};
    if (!std::isfinite(o.duration_s) || o.duration_s <= 0)
      throw std::invalid_argument("--duration must be finite and positive");
    if (o.agents < 1) throw std::invalid_argument("--agents must be at least 1");
    if (o.jobs < 0) throw std::invalid_argument("--jobs must be >= 0 (0: every core)");
    const std::filesystem::path scenario = scenario_file(c);
    if (c.emit_jobs) return emit_jobs(c, scenario, seeds, sets);
    return run_here(c, scenario, seeds, sets);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "aerie campaign: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie campaign: {}\n", e.what());
    return 1;
  }
}

}  // namespace aerie::cli
