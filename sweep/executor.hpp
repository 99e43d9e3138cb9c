#pragma once
// Running the tasks of a sweep: execute() runs one task (scene, fields, failure capture); an
// Executor runs many (a local thread pool here, the MPI task farm in mpi_farm.hpp). The caller
// is the single writer: it submits at most capacity() tasks at a time and records each result.
#include <filesystem>
#include <memory>
#include <string>

#include "sweep/design.hpp"
#include "sweep/task.hpp"

namespace hca::sweep {

// Runs one task. Never throws: a run that throws is reported with status "error".
TaskResult execute(const Study& st, const Point& point, const Task& task,
                   const std::filesystem::path& results_dir, const std::string& worker);

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::size_t capacity() const = 0;
  virtual void submit(const Task& task) = 0;
  virtual TaskResult wait() = 0;  // blocks until one submitted task is done
  virtual std::string describe() const = 0;
};

std::unique_ptr<Executor> make_thread_pool(const Study& st, const Design& d,
                                           const std::filesystem::path& results_dir, int jobs);

std::string host_name();

}  // namespace hca::sweep
