// Running a sweep: the points on a thread pool (and MPI ranks), resuming, the outputs and the
// full-order cross-check (panto/cases/sweep.h).
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "panto/cases/rom_check.h"
#include "panto/cases/run.h"
#include "panto/cases/summary_json.h"
#include "panto/cases/sweep.h"
#include "panto/core/case_file.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/threads.h"
#include "panto/rom/surrogate.h"
#include "sweep_output.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

constexpr const char* kStateFile = "sweep_state.json";

std::string PointName(size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "point_%06zu", index);
  return buffer;
}

std::string BaseCaseText(const SweepSpec& spec) {
  return spec.base_case.empty() ? std::string() : ReadTextFile(spec.base_case);
}

// Rank 0's part before any point runs: the directory, its state file and what a resumed
// sweep has already done. Returns the indices done.
std::vector<size_t> PrepareDirectory(const SweepSpec& spec, const SweepOptions& options,
                                     size_t points) {
  const fs::path dir(options.out_dir);
  const fs::path state = dir / kStateFile;
  std::vector<size_t> done;
  if (options.resume) {
    PANTO_CHECK(fs::is_regular_file(state), options.out_dir, ": no ", kStateFile,
                " (not a sweep directory, or the sweep never started)");
    const auto saved = nlohmann::json::parse(ReadTextFile(state.string()));
    PANTO_CHECK(saved.value("sweep_text", "") == spec.text, options.out_dir, "/", kStateFile,
                ": the sweep differs from the one this directory was started with");
    PANTO_CHECK(saved.value("base_case_text", "") == BaseCaseText(spec), options.out_dir,
                ": the base case ", spec.base_case,
                " has changed since the sweep started (its rows would not match)");
    const fs::path pdir = dir / "points";
    if (fs::is_directory(pdir))
      for (const auto& e : fs::directory_iterator(pdir)) {
        const std::string name = e.path().filename().string();
        // Finished points only: a temporary file is a write the kill interrupted.
        if (name.rfind("point_", 0) != 0 || e.path().extension() != ".csv") continue;
        const size_t index = std::stoull(name.substr(6, 6));
        if (index < points) done.push_back(index);
      }
    std::sort(done.begin(), done.end());
  } else {
    PANTO_CHECK(!fs::exists(state), options.out_dir,
                ": holds a sweep already (continue it with --resume ", options.out_dir,
                ", or give another --out)");
    nlohmann::json saved;
    saved["sweep_source"] = spec.source;
    saved["sweep_text"] = spec.text;
    saved["base_case"] = spec.base_case;
    saved["base_case_text"] = BaseCaseText(spec);
    saved["points"] = points;
    OpenRunDirectory(options.out_dir);
    WriteTextFileAtomic((dir / "sweep.yaml").string(), spec.text);
    WriteJsonAtomic(state.string(), saved);
  }
  // Until the new summary is written the directory does not look finished (a resumed one
  // keeps the summary and sweep.csv of no earlier run).
  std::error_code ec;
  fs::remove(dir / "summary.json", ec);
  fs::remove(dir / "sweep.csv", ec);
  fs::create_directories(dir / "points");
  return done;
}

std::string JoinIndices(const std::vector<size_t>& v) {
  std::string s;
  for (size_t i : v) s += (s.empty() ? "" : ",") + std::to_string(i);
  return s;
}
std::vector<size_t> SplitIndices(const std::string& s) {
  std::vector<size_t> v;
  for (size_t b = 0; b < s.size();) {
    const size_t e = s.find(',', b);
    v.push_back(std::stoull(s.substr(b, e == std::string::npos ? e : e - b)));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return v;
}

// Normalised coordinates of a point in [0, 1] per axis (log axes in log).
std::vector<double> Normalised(const SweepSpec& spec, const SweepPoint& p) {
  std::vector<double> x;
  for (size_t k = 0; k < spec.axes.size(); ++k) {
    const SweepAxis& a = spec.axes[k];
    double lo = *std::min_element(a.values.begin(), a.values.end());
    double hi = *std::max_element(a.values.begin(), a.values.end());
    if (a.range) lo = std::min(lo, a.from), hi = std::max(hi, a.to);
    double v = p.values[k];
    if (a.log && lo > 0) v = std::log(v), lo = std::log(lo), hi = std::log(hi);
    x.push_back(hi > lo ? (v - lo) / (hi - lo) : 0.5);
  }
  return x;
}

}  // namespace

std::vector<size_t> ChooseCheckPoints(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                                      size_t count) {
  // The centre first, then each next point the farthest from those chosen (maximin): the
  // corners of a grid come next, then the middles of its edges.
  std::vector<std::vector<double>> x;
  for (const auto& p : points) x.push_back(Normalised(spec, p));
  auto dist2 = [&](size_t i, const std::vector<double>& y) {
    double d = 0;
    for (size_t k = 0; k < y.size(); ++k) d += (x[i][k] - y[k]) * (x[i][k] - y[k]);
    return d;
  };
  std::vector<size_t> chosen;
  if (points.empty() || count == 0) return chosen;
  const std::vector<double> centre(spec.axes.size(), 0.5);
  size_t best = 0;
  for (size_t i = 1; i < points.size(); ++i)
    if (dist2(i, centre) < dist2(best, centre)) best = i;
  chosen.push_back(best);
  std::vector<double> nearest(points.size());
  for (size_t i = 0; i < points.size(); ++i) nearest[i] = dist2(i, x[best]);
  while (chosen.size() < std::min(count, points.size())) {
    size_t far = 0;
    for (size_t i = 1; i < points.size(); ++i)
      if (nearest[i] > nearest[far]) far = i;
    if (nearest[far] <= 0) break;  // every distinct point taken
    chosen.push_back(far);
    for (size_t i = 0; i < points.size(); ++i) nearest[i] = std::min(nearest[i], dist2(i, x[far]));
  }
  std::vector<size_t> indices;
  for (size_t c : chosen) indices.push_back(points[c].index);
  return indices;
}

namespace {

// The surrogate file the sweep's points use.
std::string RomFileOf(const SweepSpec& spec) {
  std::string file;
  for (const auto& o : spec.overrides)
    if (o.rfind("aero.rom_file=", 0) == 0) file = o.substr(14);
  if (file.empty()) return rom::DefaultSurrogatePath();
  fs::path p(file);
  if (p.is_relative()) p = fs::path(spec.source).parent_path() / p;
  return p.string();
}

// --check K: the chosen points at full order (aero_model cfd), then the surrogate against
// them; --check-dirs: against existing full-order runs.
void CrossCheck(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                const SweepOptions& options, SweepSummary* summary) {
  std::vector<std::string> dirs = options.check_dirs;
  const fs::path check_dir = fs::path(options.out_dir) / "check";
  if (options.check > 0) {
    summary->check_points = ChooseCheckPoints(spec, points, static_cast<size_t>(options.check));
    for (size_t index : summary->check_points) {
      std::vector<std::string> o = PointOverrides(spec, points[index]);
      o.push_back("run.aero_model=cfd");
      const std::string dir = (check_dir / "full" / PointName(index)).string();
      if (options.progress)
        options.progress("check: " + PointName(index) + " at full order into " + dir);
      // A finished full-order run there is reused (a resumed sweep does not redo it).
      std::error_code ec;
      if (!fs::exists(fs::path(dir) / "summary.json", ec)) {
        const RunResult r = RunCase(LoadCase(spec.base_case, o), dir, false,
                                    fs::exists(fs::path(dir) / "checkpoint.h5", ec));
        PANTO_CHECK(r.summary.ok(), "sweep --check: the full-order run of ", PointName(index),
                    " failed: ", r.summary.outcome.failure);
      }
      dirs.push_back(dir);
    }
  }
  if (dirs.empty()) return;
  summary->check = CheckSurrogate(RomFileOf(spec), dirs, check_dir.string());
}

}  // namespace

SweepSummary RunSweep(const SweepSpec& spec, const SweepOptions& options,
                      SweepTransport& transport) {
  const auto start = std::chrono::steady_clock::now();
  const int rank = transport.rank(), ranks = transport.size();
  PANTO_CHECK(!options.out_dir.empty(), "panto sweep: no output directory (--out DIR)");
  PANTO_CHECK(options.threads >= 0, "panto sweep: --threads = ", options.threads,
              ": must be >= 0 (0: the usable cores)");
  PANTO_CHECK(options.check >= 0, "panto sweep: --check = ", options.check, ": must be >= 0");
  PANTO_CHECK((options.check == 0 && options.check_dirs.empty()) || spec.aero_model != "cfd",
              "panto sweep: --check and --check-dirs compare a surrogate with the full order; "
              "this sweep runs the full order (sweep.aero_model = cfd) already");
  const std::vector<SweepPoint> points = SweepPoints(spec);
  // Every rank validates alike (the same files, the same answer), so bad input stops them all.
  ValidateSweepPoints(spec, points);
  const bool windowed =
      LoadCase(spec.base_case, PointOverrides(spec, points.front())).options.windowed();
  // The cross-check's inputs too, so that it cannot fail after hours of points: the chosen
  // points' cases at full order, the given run directories, the surrogate file.
  if (options.check > 0)
    for (size_t index : ChooseCheckPoints(spec, points, static_cast<size_t>(options.check))) {
      std::vector<std::string> o = PointOverrides(spec, points[index]);
      o.push_back("run.aero_model=cfd");
      try {
        LoadCase(spec.base_case, o);
      } catch (const Error& e) {
        throw Error(spec.source + ": --check: " + PointName(index) +
                    " at full order (run.aero_model = cfd): " + e.what());
      }
    }
  for (const std::string& d : options.check_dirs) ReadFinishedRunSummary(d, "sweep --check-dirs");
  if (options.check > 0 || !options.check_dirs.empty())
    PANTO_CHECK(fs::is_regular_file(RomFileOf(spec)), "panto sweep --check: the surrogate ",
                RomFileOf(spec), " does not exist");

  // Rank 0 prepares the directory and tells the others what is done, or why it stopped.
  std::string message;
  std::vector<size_t> done;
  if (rank == 0) {
    try {
      done = PrepareDirectory(spec, options, points.size());
      message = "ok:" + JoinIndices(done);
    } catch (const Error& e) {
      message = std::string("error:") + e.what();
    }
  }
  transport.Broadcast(&message);
  if (message.rfind("error:", 0) == 0) throw Error(message.substr(6));
  if (rank != 0) done = SplitIndices(message.substr(3));

  std::vector<bool> is_done(points.size(), false);
  for (size_t i : done) is_done[i] = true;
  std::vector<const SweepPoint*> todo;
  for (const auto& p : points)
    if (!is_done[p.index] && static_cast<int>(p.index % static_cast<size_t>(ranks)) == rank)
      todo.push_back(&p);

  // A windowed model (cfd) runs one point at a time: its flow takes the threads itself, and
  // its snapshot files go through HDF5, which must not be entered from two threads.
  const int threads = windowed ? 1 : std::max(1, ResolveThreads(options.threads));
  const int workers = std::max(1, std::min<int>(threads, static_cast<int>(todo.size())));

  std::mutex mutex;
  std::condition_variable ready;
  std::deque<SweepRow> finished;
  std::atomic<size_t> next{0};
  int running = workers;
  const fs::path dir(options.out_dir);
  auto work = [&] {
    for (size_t i; (i = next++) < todo.size();) {
      const SweepPoint& p = *todo[i];
      const std::string run_dir =
          spec.keep == SweepKeep::kRuns ? (dir / "runs" / PointName(p.index)).string() : "";
      SweepRow row = RunSweepPoint(spec, p, run_dir);
      const std::lock_guard<std::mutex> lock(mutex);
      finished.push_back(std::move(row));
      ready.notify_one();
    }
    const std::lock_guard<std::mutex> lock(mutex);
    --running;
    ready.notify_one();
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < (todo.empty() ? 0 : workers); ++w) pool.emplace_back(work);
  if (todo.empty()) running = 0;

  size_t accepted = 0;
  auto accept = [&](const SweepRow& row) {
    WriteTextFileAtomic((dir / "points" / (PointName(row.index) + ".csv")).string(),
                        FormatSweepRow(row) + "\n");
    ++accepted;
    if (options.progress) {
      char line[256];
      std::snprintf(line, sizeof line, "point %zu/%zu done (%s, %.2f s)", done.size() + accepted,
                    points.size(), row.status.c_str(), row.wall_time_s);
      options.progress(line);
    }
  };
  int ranks_running = ranks - 1;
  bool sent_done = false;
  try {
    for (;;) {
      std::deque<SweepRow> batch;
      bool local_finished;
      {
        std::unique_lock<std::mutex> lock(mutex);
        ready.wait_for(lock, std::chrono::milliseconds(ranks > 1 ? 5 : 200),
                       [&] { return !finished.empty() || running == 0; });
        batch.swap(finished);
        local_finished = running == 0 && finished.empty();
      }
      for (const SweepRow& row : batch) {
        if (rank == 0)
          accept(row);
        else
          transport.Send(FormatSweepRow(row), false);
      }
      if (rank == 0) {
        std::string text;
        bool from_done = false;
        while (transport.Poll(&text, &from_done)) {
          if (from_done)
            --ranks_running;
          else
            accept(ParseSweepRow(text, spec.axes.size()));
        }
      }
      if (local_finished) {
        if (rank != 0) {
          if (!sent_done) transport.Send("", true);
          sent_done = true;
          break;
        }
        if (ranks_running == 0) break;
      }
    }
  } catch (...) {
    next = todo.size();  // the workers finish the point they are on and stop
    for (auto& t : pool) t.join();
    throw;
  }
  for (auto& t : pool) t.join();

  SweepSummary summary;
  if (rank != 0) return summary;

  // Every row, from the points' files (this run's and a resumed run's alike).
  std::vector<SweepRow> rows;
  for (const auto& p : points) {
    const fs::path file = dir / "points" / (PointName(p.index) + ".csv");
    PANTO_CHECK(fs::is_regular_file(file), file.string(), ": missing (a point was lost)");
    std::string line = ReadTextFile(file.string());
    while (!line.empty() && line.back() == '\n') line.pop_back();
    rows.push_back(ParseSweepRow(line, spec.axes.size()));
  }
  summary.name = spec.name;
  summary.source = spec.source;
  summary.base_case =
      spec.base_case.empty() ? std::string(kDefaultCase) + " (built in)" : spec.base_case;
  summary.aero_model = spec.aero_model;
  summary.sampler = NameOf(SweepSamplerNames(), spec.sampler);
  summary.transport = transport.Describe();
  for (const auto& a : spec.axes) summary.axes.push_back(a.key);
  summary.points = rows.size();
  summary.resumed = done.size();
  summary.threads = threads;
  summary.ranks = ranks;
  std::map<std::string, size_t> warnings;
  for (const auto& r : rows) {
    summary.ok += r.status == "ok";
    summary.failed += r.status == "failed";
    summary.errors += r.status == "error";
    summary.point_time_sum_s += r.wall_time_s;
    for (const auto& w : r.warning_texts) ++warnings[w];
  }
  for (const auto& [w, n] : warnings) summary.warnings.emplace_back(w, n);
  const auto& columns = SweepResultColumns();
  for (size_t c = 0; c < columns.size(); ++c) {
    SweepColumnRange range{columns[c], 0, 0};
    bool any = false;
    for (const auto& r : rows) {
      const double v = r.results[c];
      if (std::isnan(v)) continue;
      range.min = any ? std::min(range.min, v) : v;
      range.max = any ? std::max(range.max, v) : v;
      any = true;
    }
    if (any) summary.ranges.push_back(range);
  }
  WriteSweepCsv((dir / "sweep.csv").string(), spec, rows);
  CrossCheck(spec, points, options, &summary);
  if (options.figures)
    summary.figure_warnings = WriteSweepFigures(options.out_dir, spec, rows, summary.check_points);
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteJsonAtomic((dir / "summary.json").string(), ToJson(summary));
  return summary;
}

}  // namespace panto
