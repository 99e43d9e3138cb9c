#include "sweep/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <iostream>

namespace hca::sweep {

std::string format_duration(double s) {
  if (!std::isfinite(s)) return "--:--";
  const auto t = static_cast<long long>(std::llround(s));
  if (t >= 3600) return fmt::format("{}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60);
  return fmt::format("{:02d}:{:02d}", t / 60, t % 60);
}

Progress::Progress(std::size_t total, bool quiet)
    : total_(total), tty_(isatty(STDERR_FILENO) != 0), quiet_(quiet), t0_(std::chrono::steady_clock::now()) {}

void Progress::draw() {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double rate = el > 0 ? double(done_) / el : 0;
  const double eta = rate > 0 ? double(total_ - done_) / rate : NAN;
  std::cerr << fmt::format("\r\x1b[2Khca sweep: {}/{} done, {} failed, {:.2f} runs/s, ETA {}", done_,
                           total_, failed_, rate, format_duration(eta))
            << std::flush;
}

void Progress::note(const std::string& line) {
  if (tty_) std::cerr << "\r\x1b[2K";
  std::cerr << line << "\n";
  if (tty_ && !quiet_) draw();
}

void Progress::finished(const TaskResult& r, std::size_t point) {
  ++done_;
  if (!is_finished(r.status)) ++failed_;
  if (quiet_) return;
  if (tty_) {
    if (!is_finished(r.status))
      note(fmt::format("hca sweep: point {} run {} FAILED ({}: {})", point, r.task.run_id, r.status, r.message));
    draw();
    return;
  }
  std::string what = r.status;
  if (!is_finished(r.status)) what = "FAILED (" + r.status + ": " + r.message + ")";
  else if (r.outcomes.contains("strength_Pa") && r.outcomes["strength_Pa"].is_number())
    what += fmt::format(", strength {:.4g} MPa", r.outcomes["strength_Pa"].get<double>() * 1e-6);
  std::cerr << fmt::format("hca sweep: [{}/{}] point {} run {} {} ({:.2f} s, {})\n", done_, total_,
                           point, r.task.run_id, what, r.wall_s, r.worker);
}

void Progress::done() {
  if (tty_ && !quiet_) std::cerr << "\n";
}

}  // namespace hca::sweep
