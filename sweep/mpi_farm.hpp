#pragma once
// MPI task farm (compiled only with HCA_HAVE_MPI): rank 0 schedules and is the only writer of the
// store; ranks 1..N-1 pull tasks one at a time (a worker asks for work whenever it is idle), run
// them and send back the result as JSON. Every rank reads and expands the study itself, so a task
// is just a point index and run id.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "sweep/executor.hpp"

namespace hca::sweep {

struct MpiContext {
  bool active = false;  // launched under mpirun with more than one rank
  int rank = 0, size = 1;
};

// Initialises MPI when the process was launched by mpirun (OMPI_COMM_WORLD_SIZE, PMI_SIZE or
// PMIX_RANK in the environment) and finalises it on destruction.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  const MpiContext& context() const { return ctx_; }

 private:
  MpiContext ctx_;
  bool initialised_ = false;
};

// Rank 0's side. Its destructor tells every worker to stop (also when rank 0 fails early).
std::unique_ptr<Executor> make_mpi_farm(const MpiContext& ctx);
// A worker's side: serves tasks until told to stop.
// `st` and `d` are null when this rank could not expand the study: it answers tasks with errors.
void mpi_worker(const MpiContext& ctx, const Study* st, const Design* d,
                const std::filesystem::path& results_dir);
// The same for a design that grows while it runs (a calibration): `point_of` makes a task's point
// from the values the task carries (Task::values); nullopt answers the task with an error.
using PointOf = std::function<std::optional<Point>(const Task& task)>;
void mpi_worker(const MpiContext& ctx, const Study& st, const PointOf& point_of,
                const std::filesystem::path& results_dir);

bool mpi_available();

}  // namespace hca::sweep
