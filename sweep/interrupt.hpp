#pragma once
// SIGINT / SIGTERM during a command that stores runs as they end (`hca sweep`, `hca calibrate`):
// the finished runs are in the store already (each is committed as it ends) and runs in flight are
// redone on resume, exactly as after a SIGKILL. While an InterruptMessage lives, either signal
// prints what is stored where and the command that resumes, then exits 130 (SIGINT) or 143
// (SIGTERM). The message is made up front: the handler only write(2)s it and _exit(2)s.
#include <csignal>
#include <string>

namespace hca::sweep {

// A word for a shell command line: as is when it needs no quoting, else in single quotes.
std::string shell_word(const std::string& w);

class InterruptMessage {
 public:
  // tool: "hca sweep"; db: the store; resume: the command line that resumes
  InterruptMessage(const std::string& tool, const std::string& db, const std::string& resume);
  ~InterruptMessage();
  InterruptMessage(const InterruptMessage&) = delete;
  InterruptMessage& operator=(const InterruptMessage&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace hca::sweep
