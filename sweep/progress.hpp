#pragma once
// Progress of a sweep on stderr: on a terminal one updating line (done/total, failed, rate, ETA);
// otherwise one plain log line per finished run.
#include <chrono>
#include <string>

#include "sweep/task.hpp"

namespace hca::sweep {

class Progress {
 public:
  Progress(std::size_t total, bool quiet);
  void finished(const TaskResult& r, std::size_t point_count);
  void note(const std::string& line);  // a log line (clears the progress line first)
  void done();
  std::size_t completed() const { return done_; }
  std::size_t failed() const { return failed_; }

 private:
  void draw();
  std::size_t total_, done_ = 0, failed_ = 0;
  bool tty_, quiet_;
  std::chrono::steady_clock::time_point t0_;
};

std::string format_duration(double seconds);

}  // namespace hca::sweep
