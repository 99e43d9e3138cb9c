#pragma once
// The engine runs of a calibration, through a study store (sweep/store.hpp). A calibration is a
// study whose points grow as the optimizer asks: each point is one data row's conditions with one
// parameter vector; its run id is the hash of the resolved scene, so a point asked twice runs
// once, and a restarted calibration finds every stored run and reruns none. The runs of one
// request (a parameter vector's data rows, or all vectors of a finite-difference Jacobian) go to
// the thread pool together (--jobs).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calib/calibration.hpp"
#include "sweep/design.hpp"
#include "sweep/executor.hpp"
#include "sweep/store.hpp"

namespace hca::calib {

// The engine's answer for one data row at one parameter vector.
struct RowOutcome {
  bool ok = false;         // finished, with a finite outcome (status "ok" for a strength)
  double value = 0;        // the outcome (when ok)
  double a_fluid_Pa = 0;   // the run's A_fluid (NaN for a dry scene)
  std::string status, run_id;
};

struct RunCounts {
  std::size_t distinct = 0;   // distinct runs this calibration asked for (its cost: the budget counts these)
  std::size_t executed = 0;   // runs the engine ran in this invocation
  std::size_t from_store = 0; // runs found finished in the store (a resumed calibration)
  std::size_t asked = 0;      // points asked (repeats included)
  std::size_t failed = 0;     // distinct runs that failed or gave no outcome
};

// The study a calibration runs as: its base with one factor of kind "points" over the calibrated
// keys and the condition columns (docs/calibrate.md, "The store").
sweep::Study calibration_study(const Calibration& cal);
// The factor level of a point's stored values (derived keys left out); InputError at `where` for a
// key the calibration does not know.
sweep::Level level_from_values(const sweep::Study& st, const nlohmann::json& values, const SourceLoc& where);
// The point `index` of a calibration study at those values (what an MPI worker runs).
std::optional<sweep::Point> point_of_values(const sweep::Study& st, std::size_t index, const nlohmann::json& values);

class EngineRuns {
 public:
  // farm: the MPI task farm of rank 0 (null: the local thread pool of `jobs` threads)
  EngineRuns(const Calibration& cal, const std::string& db, int jobs, bool quiet, sweep::Executor* farm = nullptr);
  ~EngineRuns();
  EngineRuns(const EngineRuns&) = delete;
  EngineRuns& operator=(const EngineRuns&) = delete;

  // Outcomes of every data row at each parameter vector (natural units), in one batch.
  std::vector<std::vector<RowOutcome>> evaluate(const std::vector<std::vector<double>>& thetas);
  // How many distinct runs these vectors would add (0 when all were asked before).
  std::size_t new_runs(const std::vector<std::vector<double>>& thetas);
  const RunCounts& counts() const { return counts_; }
  // The calibration's progress, recorded in its store session after each batch (`hca status
  // CALIB.toml` shows it, during a calibration and after a kill).
  void record_progress(std::size_t evaluations, double last_chi2, double best_chi2);
  const std::string& db() const { return db_; }

 private:
  sweep::Level level_of(const std::vector<double>& theta, const DataRow& row) const;
  std::string key_of(const sweep::Level& level) const;
  std::size_t add_points(const std::vector<sweep::Level>& levels);  // returns the first new index
  void load_stored();
  void run_missing(const std::vector<std::string>& run_ids);
  RowOutcome outcome_of(const std::string& run_id) const;

  const Calibration& cal_;
  std::string db_;
  int jobs_;
  bool quiet_;
  sweep::Study study_;    // the calibration as a study: one "points" factor that grows
  sweep::Design design_;  // every point asked so far (and every stored one)
  std::map<std::string, std::size_t> point_of_;  // canonical level text -> point index
  struct Stored {
    std::string status;
    std::map<std::string, double> outcomes;
  };
  std::map<std::string, Stored> results_;        // run id -> what it gave
  std::map<std::string, bool> asked_;            // run ids asked by this calibration
  std::unique_ptr<sweep::Store> store_;
  sweep::Executor* farm_ = nullptr;
  int session_ = 0;
  nlohmann::json session_info_;
  RunCounts counts_;
  std::size_t outcome_names_ = 0;  // outcome names of the view last built
};

}  // namespace hca::calib
