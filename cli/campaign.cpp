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

std::filesystem::path trial_folder(const std::filesystem::path& out, std::uint64_t seed) {
  return out / "trials" / fmt::format("seed-{}", seed);
}

// The trial's `aerie demo` command line.
std::vector<std::string> trial_argv(const CampaignOptions& o, const std::filesystem::path& scenario,
                                    std::uint64_t seed, const std::filesystem::path& folder) {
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
  for (const std::string& f : o.faults) argv.insert(argv.end(), {"--fault", f});
  return argv;
}

nlohmann::json meta_json(const CampaignOptions& o, const std::filesystem::path& scenario,
                         const std::vector<std::uint64_t>& seeds) {
  nlohmann::json m;
  m["scenario"] = scenario.string();
  m["seeds"] = o.seeds;
  m["trials_asked"] = seeds.size();
  m["faults"] = o.faults;
  m["duration_s"] = o.duration_s;
  m["agents"] = o.agents;
  return m;
}

int emit_jobs(const CampaignOptions& o, const std::filesystem::path& scenario,
              const std::vector<std::uint64_t>& seeds) {
  const std::filesystem::path out = std::filesystem::absolute(o.out);
  const std::filesystem::path file = std::filesystem::absolute(*o.emit_jobs);
  std::string lines;
  for (std::uint64_t seed : seeds) {
    const std::filesystem::path folder = trial_folder(out, seed);
    std::string cmd;
    for (const std::string& a : trial_argv(o, scenario, seed, folder)) {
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
      seeds.size(), scenario.filename().string(), shell_quote(file.string() + ".sbatch"), merge,
      out.string(), shell_quote(file.string()));
  write_file_atomically(file.string() + ".sbatch", sbatch);
  std::filesystem::permissions(file.string() + ".sbatch", std::filesystem::perms::owner_exec,
                               std::filesystem::perm_options::add);
  std::filesystem::create_directories(out);
  write_file_atomically(out / "campaign-meta.json", meta_json(o, scenario, seeds).dump(2) + "\n");
  fmt::print("wrote {} ({} trials, one command a line) and {}.sbatch\n", file.string(),
             seeds.size(), file.string());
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
             const std::vector<std::uint64_t>& seeds) {
  const int jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::filesystem::create_directories(o.out / "trials");
  struct Running {
    std::uint64_t seed;
    std::filesystem::path folder;
    std::unique_ptr<ChildProcess> child;
  };
  std::deque<std::uint64_t> pending(seeds.begin(), seeds.end());
  std::vector<Running> running;
  CampaignResults results;
  results.meta = meta_json(o, scenario, seeds);
  results.meta["jobs"] = jobs;
  fmt::print("aerie campaign: {} trials of {} ({} simulated s each{}), {} at a time\n",
             seeds.size(), scenario.filename().string(), o.duration_s,
             o.faults.empty() ? "" : ", faults " + fmt::format("{}", fmt::join(o.faults, " ")),
             jobs);
  std::fflush(stdout);
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  struct sigaction old_int {
  }, old_term{};
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);
  Progress progress(seeds.size());
  const auto finish = [&](Running& r) {
    TrialRow row = read_trial(r.folder);
    if (row.status == "failed") row.faults = fmt::format("{}", fmt::join(o.faults, " "));
    results.trials.push_back(row);
    progress.trial_done(row, results.trials.size(), running.size() - 1);
  };
  while ((!pending.empty() || !running.empty()) && g_stop_signal == 0) {
    while (!pending.empty() && static_cast<int>(running.size()) < jobs) {
      const std::uint64_t seed = pending.front();
      pending.pop_front();
      const std::filesystem::path folder = trial_folder(o.out, seed);
      std::filesystem::remove_all(folder);
      std::filesystem::create_directories(folder);
      ChildOptions co;
      co.argv = trial_argv(o, scenario, seed, folder);
      co.log = folder / "trial.log";
      running.push_back({seed, folder, std::make_unique<ChildProcess>(std::move(co))});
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
  // In the seed list's order, whichever ended first.
  std::map<std::uint64_t, std::size_t> order;
  for (std::size_t i = 0; i < seeds.size(); ++i) order[seeds[i]] = i;
  std::stable_sort(
      results.trials.begin(), results.trials.end(),
      [&](const TrialRow& a, const TrialRow& b) { return order.at(a.seed) < order.at(b.seed); });
  results.meta["wall_time_s"] = progress.elapsed();
  results.meta["interrupted"] = stopped_by != 0;
  write_results(results, o.out);
  int failed = 0;
  for (const TrialRow& r : results.trials) failed += r.status == "failed";
  fmt::print("{} trials in {} ({} failed); wrote {}\n", results.trials.size(),
             duration_text(progress.elapsed()), failed, (o.out / "campaign.html").string());
  return failed == 0 && stopped_by == 0 ? 0 : 1;
}

}  // namespace

int run_campaign(const CampaignOptions& o) {
  try {
    if (!o.merge.empty()) {
      if (!o.seeds.empty() || !o.faults.empty() || o.emit_jobs)
        throw std::invalid_argument("--merge takes folders and --out only");
      return merge(o);
    }
    if (o.seeds.empty()) throw std::invalid_argument("--seeds is required (e.g. --seeds 1-20)");
    const std::vector<std::uint64_t> seeds = parse_seed_list(o.seeds);
    // Every trial gets the faults written out (mav-lost with its MAV), as its summary names them.
    CampaignOptions c = o;
    c.faults.clear();
    for (const std::string& spec : o.faults) {
      sil::Fault f = sil::parse_fault(spec);
      if (f.kind == sil::FaultKind::kMavLost && !f.mav_id) f.mav_id = o.agents;
      c.faults.push_back(sil::to_spec(f));
    }
    if (!std::isfinite(o.duration_s) || o.duration_s <= 0)
      throw std::invalid_argument("--duration must be finite and positive");
    if (o.agents < 1) throw std::invalid_argument("--agents must be at least 1");
    if (o.jobs < 0) throw std::invalid_argument("--jobs must be >= 0 (0: every core)");
    const std::filesystem::path scenario = scenario_file(c);
    if (c.emit_jobs) return emit_jobs(c, scenario, seeds);
    return run_here(c, scenario, seeds);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "aerie campaign: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie campaign: {}\n", e.what());
    return 1;
  }
}

}  // namespace aerie::cli
