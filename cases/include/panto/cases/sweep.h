// `panto sweep`: one case run over a grid or a Latin hypercube of values of any numeric case
// keys, one row of statistics per point (docs/sweeps.md).
//
// A sweep file names a base case, the overrides every point shares, the aerodynamic model and
// the axes; each point is the base case with `--set KEY=VALUE` for every axis, so a row equals
// the `panto run` of that point bit for bit. The sweep directory holds:
//   sweep.csv     one row per point, in point order (axis columns named by their keys)
//   summary.json  the sweep, its counts, each column's range, the full-order check (last)
//   map_*.png / lines.png    figures over two axes / one axis, with their gnuplot scripts
//   points/       one file per finished point (what --resume reads), written atomically
//   runs/         whole run directories, with `keep: runs`
//   check/        the full-order cross-check (--check, --check-dirs)
//   sweep_state.json  the sweep file's text and the base case's, for --resume
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "panto/cases/case.h"
#include "panto/cases/summary.h"

namespace panto {

// One axis: a case key and its values, as listed or as a range.
struct SweepAxis {
  std::string key;
  std::vector<double> values;  // in the key's SI unit
  bool range = false;          // from/to (Latin hypercubes sample between them)
  double from = 0, to = 0;     // SI
  bool log = false;            // log spacing (and log-uniform hypercube strata)
  bool integer = false;        // an integer key: values are rounded and must be whole
  // The unit the file wrote the values in ("" = the key's own): figures show that unit.
  std::string written_unit;
  double written_per_si = 1.0;  // written value = SI value * this (3.6 for km/h)
};

enum class SweepSampler { kGrid, kLatinHypercube };
const EnumNames<SweepSampler>& SweepSamplerNames();
enum class SweepKeep { kStatistics, kRuns };
const EnumNames<SweepKeep>& SweepKeepNames();

struct SweepSpec {
  std::string name;                    // the sweep file's stem
  std::string source;                  // the sweep file
  std::string text;                    // as written
  std::string base_case;               // resolved path; "" = the built-in default case
  std::vector<std::string> overrides;  // `set:`, then run.aero_model
  std::string aero_model = "rom";
  std::vector<SweepAxis> axes;
  SweepSampler sampler = SweepSampler::kGrid;
  int samples = 0;  // Latin hypercube: points
  int seed = 1;
  SweepKeep keep = SweepKeep::kStatistics;
};

// Reads a sweep file (or `text` from it, when resuming). Throws panto::Error naming the file
// and the key or axis for anything wrong: an unknown key (with the nearest), a case key that
// does not exist or is not numeric, an empty axis, a range with a count of 0, an unknown sampler.
SweepSpec LoadSweep(const std::string& path);
SweepSpec ParseSweep(const std::string& text, const std::string& source);

struct SweepPoint {
  size_t index = 0;            // 0-based, in sweep.csv's order
  std::vector<double> values;  // one per axis
};

// The points: the grid with the first axis outermost, or the hypercube's samples.
std::vector<SweepPoint> SweepPoints(const SweepSpec& spec);

// The `--set` overrides of a point: the sweep's, then KEY=VALUE per axis (17 digits, so that the
// value read back is the point's to the bit).
std::vector<std::string> PointOverrides(const SweepSpec& spec, const SweepPoint& point);

// Loads every point's case before any runs, so that a value outside a key's range, or a
// combination the case refuses (a train larger than the tunnel), stops the sweep at once.
// Throws panto::Error naming the sweep file, the axis values and the case's message.
void ValidateSweepPoints(const SweepSpec& spec, const std::vector<SweepPoint>& points);

// How points reach the process that writes the outputs: in-process, or over MPI ranks
// (sweep_mpi.cc). Rank 0 writes; every other rank sends each finished row to it.
class SweepTransport {
 public:
  virtual ~SweepTransport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Another rank: sends a finished row (`done`: the rank has no more).
  virtual void Send(const std::string& row, bool done) = 0;
  // Rank 0: the next message that has arrived, if any; `from_done`: a rank said it is done.
  virtual bool Poll(std::string* row, bool* from_done) = 0;
  // Rank 0 to all: `text` (the indices already done, when resuming; an error).
  virtual void Broadcast(std::string* text) = 0;
  virtual std::string Describe() const = 0;  // "1 process", "2 MPI ranks"
  // Stops every rank (a rank that failed while the others wait for it).
  virtual void Abort(int /*code*/) {}
};
// The MPI transport when panto was built with MPI and started by mpirun; else a single process.
// Throws panto::Error when mpirun started a panto built without MPI.
std::unique_ptr<SweepTransport> MakeSweepTransport();
// Whether this panto was built with MPI.
bool SweepHasMpi();

// The points --check K reruns at full order: the one nearest the centre of the axes (log axes
// in log), then each next the farthest from those chosen (the corners of a grid come next).
// Returns point indices.
std::vector<size_t> ChooseCheckPoints(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                                      size_t count);

struct SweepOptions {
  std::string out_dir;
  bool resume = false;
  int threads = 0;  // per rank; 0 = the usable cores (shared among the ranks on a node)
  int check = 0;    // points to rerun at full order
  std::vector<std::string> check_dirs;  // full-order runs to check the surrogate against
  bool figures = true;
  // A line per finished point (rank 0), e.g. for a progress printout.
  std::function<void(const std::string&)> progress;
};

struct SweepColumnRange {
  std::string column;
  double min = 0, max = 0;
};

struct SweepSummary {
  std::string name, source, base_case, aero_model, sampler, transport;
  std::vector<std::string> axes;
  size_t points = 0, ok = 0, failed = 0, errors = 0, resumed = 0;
  int threads = 1, ranks = 1;
  double wall_time_s = 0, point_time_sum_s = 0;
  std::vector<SweepColumnRange> ranges;
  std::vector<std::pair<std::string, size_t>> warnings;  // distinct warnings and their counts
  std::vector<size_t> check_points;                      // the points checked at full order
  std::optional<RomCheckSummary> check;
  std::vector<std::string> figure_warnings;
};

// Runs the sweep (validating first) and, on rank 0, writes the sweep directory. Other ranks
// return an empty summary. Throws panto::Error for bad input (before any point runs), for an
// out directory that already holds another sweep (without `resume`), and for a resumed
// directory whose sweep or base case has changed.
SweepSummary RunSweep(const SweepSpec& spec, const SweepOptions& options,
                      SweepTransport& transport);

// The numeric result columns of sweep.csv, in order; the file's columns are point, the axes,
// status, these, failure, warning_messages and wall_time_s.
const std::vector<std::string>& SweepResultColumns();

// One point's row as computed (the axis values first); `status` ok, failed (numerical) or error
// (bad input met while building the point's models).
struct SweepRow {
  size_t index = 0;
  std::vector<double> axis_values;
  std::string status;
  std::vector<double> results;  // SweepResultColumns() but status, failure, wall time
  std::string failure;
  std::vector<std::string> warning_texts;  // the run's warnings (out of the surrogate's range)
  double wall_time_s = 0;
};
SweepRow RunSweepPoint(const SweepSpec& spec, const SweepPoint& point, const std::string& run_dir);
// The row as a line of sweep.csv, and back.
std::string FormatSweepRow(const SweepRow& row);
SweepRow ParseSweepRow(const std::string& line, size_t axes);

}  // namespace panto
