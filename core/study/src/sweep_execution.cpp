// SPDX-License-Identifier: MIT
// Executes sweep runs, each as `pelletdem run` in a process of its own (a crash or an unstable
// run ends that run alone), `jobs` at once, reusing every run that already finished.
#include <fcntl.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <string_view>
#include <thread>

#include "pelletdem/error.hpp"
#include "pelletdem/interruption.hpp"
#include "pelletdem/sweep.hpp"

extern char** environ;

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

fs::path input_file(const fs::path& out_dir, const SweepRun& run) {
  return out_dir / "runs" / (run.hash + ".input.json");
}
fs::path log_file(const fs::path& out_dir, const SweepRun& run) {
  return out_dir / "runs" / (run.hash + ".log");
}
/// Written when the run's process ended without a summary of its own (exit 2, 4, 5, a crash):
/// its outcome is then "error", whatever an earlier attempt left in the run directory.
fs::path error_file(const fs::path& out_dir, const SweepRun& run) {
  return out_dir / "runs" / (run.hash + ".error");
}

/// The run's scenario with its file paths absolute, so it runs from runs/.
Json runnable_document(const SweepRun& run) {
  Json doc = run.document;
  const auto absolute = [&](Json& v) {
    v = fs::absolute(run.base_dir / v.get<std::string>()).string();
  };
  if (doc["particles"].contains("file")) absolute(doc["particles"]["file"]["path"]);
  if (doc.contains("plugins"))
    for (auto& p : doc["plugins"]) absolute(p);
  return doc;
}

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

/// Starts `pelletdem run` for one run and waits for it; returns its exit code (or 128 + signal).
int run_child(const SweepExecution& ex, const SweepRun& run) {
  const fs::path input = input_file(ex.out_dir, run);
  std::error_code ec;
  fs::remove(error_file(ex.out_dir, run), ec);
  {
    std::ofstream f(input);
    f << runnable_document(run).dump(2) << '\n';
    if (!f) throw std::runtime_error("cannot write " + input.string());
  }
  const std::string exe = ex.executable.string(), in = input.string(),
                    out = run_directory(ex.out_dir, run).string(),
                    threads = std::to_string(ex.threads), log = log_file(ex.out_dir, run).string();
  std::vector<std::string> args = {exe,         "run",   in,        "--out",      out,
                                   "--threads", threads, "--quiet", "--overwrite"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  // The run is a plain process: without the variables of an MPI launcher (a run that saw them
  // would try to join the sweep's MPI job).
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view v(*e);
    if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0) continue;
    env.push_back(*e);
  }
  env.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + exe + ": " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waitpid failed for run " + run.hash);
  }
  fs::remove(input);
  const int code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  // 0: finished; 3: unstable, 130/143: interrupted — each with the summary that says so.
  if (code != 0 && code != 3 && code != 130 && code != 143) {
    std::ofstream(error_file(ex.out_dir, run))
        << "exit " << code << ": " << last_line(log_file(ex.out_dir, run)) << '\n';
  }
  return code;
}

}  // namespace

bool RunOutcome::finished() const {
  return status == "failure" || status == "no_failure" || status == "completed";
}

fs::path run_directory(const fs::path& out_dir, const SweepRun& run) {
  return out_dir / "runs" / run.hash;
}

RunOutcome read_outcome(const fs::path& out_dir, const SweepRun& run) {
  RunOutcome o;
  o.status = "not_run";
  const fs::path summary = run_directory(out_dir, run) / "summary.json";
  if (fs::is_regular_file(error_file(out_dir, run))) {
    o.status = "error";
    o.error = last_line(error_file(out_dir, run));
  } else if (fs::is_regular_file(summary)) {
    try {
      std::ifstream in(summary);
      o.summary = Json::parse(in);
      o.status = o.summary.value("status", "error");
      o.stop_reason = o.summary.value("stop_reason", "");
      if (o.summary.contains("error"))
        o.error = "step " + o.summary["error"].value("step", Json(0)).dump() + ": " +
                  o.summary["error"].value("cause", "");
    } catch (const Json::exception&) {
      o.status = "error";
      o.error = "unreadable summary.json";
    }
  } else if (fs::is_regular_file(log_file(out_dir, run))) {
    o.status = "error";
    o.error = last_line(log_file(out_dir, run));
  }
  return o;
}

void claim_sweep_directory(const fs::path& dir, const std::string& kind) {
  const fs::path marker = dir / ("pelletdem_" + kind + ".manifest");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError("--out", "'" + dir.string() + "' is not a directory");
  if (fs::is_directory(dir) && !fs::is_regular_file(marker) && !fs::is_empty(dir))
    throw InputError("--out", "'" + dir.string() + "' holds files that are not an earlier " + kind +
                                  "; choose an empty or new directory");
  fs::create_directories(dir / "runs", ec);
  if (ec) throw InputError("--out", "'" + dir.string() + "' cannot be created: " + ec.message());
  std::ofstream(marker) << "# pelletdem " << kind << " directory: runs/ holds one run per hash\n";
}

std::size_t reuse_finished_runs(const std::vector<SweepRun>& runs, const fs::path& out_dir,
                                const std::vector<fs::path>& earlier_dirs) {
  std::size_t copied = 0;
  for (const SweepRun& run : runs) {
    if (read_outcome(out_dir, run).finished()) continue;
    for (const fs::path& earlier : earlier_dirs) {
      if (!read_outcome(earlier, run).finished()) continue;
      const fs::path target = run_directory(out_dir, run);
      std::error_code ec;
      fs::remove_all(target, ec);  // a started, unfinished attempt of this sweep
      fs::copy(run_directory(earlier, run), target, fs::copy_options::recursive, ec);
      if (ec) throw IoError(target.string());
      ++copied;
      break;
    }
  }
  return copied;
}

std::vector<RunOutcome> execute_sweep(const std::vector<SweepRun>& runs, const SweepExecution& ex) {
  // Runs with the same hash (repeated values or seeds, rounded integers) run once.
  std::vector<std::size_t> todo;
  std::size_t reused = 0;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!seen.insert(runs[i].hash).second) continue;
    if (read_outcome(ex.out_dir, runs[i]).finished())
      ++reused;
    else
      todo.push_back(i);
  }
  std::atomic<std::size_t> cursor{0};
  const auto next_local = [&]() -> std::optional<std::size_t> {
    const std::size_t k = cursor.fetch_add(1);
    return k < todo.size() ? std::optional<std::size_t>(todo[k]) : std::nullopt;
  };
  // With a shared (MPI) counter, indices of finished runs are skipped by the taker.
  const auto take = [&]() -> std::optional<std::size_t> {
    if (!ex.next) return next_local();
    for (;;) {
      const auto k = ex.next();
      if (!k || *k >= runs.size()) return std::nullopt;
      const bool first_of_its_hash =
          std::find_if(runs.begin(), runs.begin() + static_cast<long>(*k), [&](const SweepRun& r) {
            return r.hash == runs[*k].hash;
          }) == runs.begin() + static_cast<long>(*k);
      if (first_of_its_hash && !read_outcome(ex.out_dir, runs[*k]).finished()) return k;
    }
  };
  std::mutex mutex;
  std::size_t done = 0, failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  if (!ex.quiet)
    spdlog::info(
        "sweep: {} runs, {} finished earlier and reused, {} to run ({} at once, {} "
        "thread(s) each)",
        runs.size(), reused, todo.size(), ex.jobs, ex.threads);
  std::exception_ptr first_error;
  const auto worker = [&] {
    try {
      while (interrupt_signal() == 0) {
        const auto k = take();
        if (!k) break;
        const int rc = run_child(ex, runs[*k]);
        const RunOutcome o = read_outcome(ex.out_dir, runs[*k]);
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (!o.finished()) ++failed;
        if (!ex.quiet) {
          const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const std::size_t left = todo.size() > done ? todo.size() - done : 0;
          spdlog::info(
              "sweep: run {} ({}) {} [exit {}] | {}/{} done this session, {} reused, {} "
              "not finished | ETA {:.0f} s",
              *k, runs[*k].hash, o.status, rc, done, todo.size(), reused, failed,
              elapsed / static_cast<double>(done) * static_cast<double>(left));
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first_error) first_error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, ex.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  std::vector<RunOutcome> outcomes;
  for (const auto& r : runs) outcomes.push_back(read_outcome(ex.out_dir, r));
  return outcomes;
}

}  // namespace pelletdem
