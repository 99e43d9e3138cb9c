#include "sweep/interrupt.hpp"

#include <fmt/format.h>

#include <unistd.h>

namespace hca::sweep {

namespace {

std::string g_interrupt_msg[2];  // SIGINT, SIGTERM

extern "C" void on_interrupt(int sig) {
  const std::string& m = g_interrupt_msg[sig == SIGINT ? 0 : 1];
  [[maybe_unused]] const auto n = ::write(2, m.data(), m.size());
  ::_exit(128 + sig);
}

}  // namespace

std::string shell_word(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@") ==
                        std::string::npos)
    return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

InterruptMessage::InterruptMessage(const std::string& tool, const std::string& db, const std::string& resume) {
  for (int k = 0; k < 2; ++k)
    g_interrupt_msg[k] = fmt::format(
        "\n{}: interrupted ({}): the finished runs are stored in {}; runs in flight are redone on "
        "resume. Resume with:\n  {}\n",
        tool, k == 0 ? "SIGINT" : "SIGTERM", db, resume);
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptMessage::~InterruptMessage() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

}  // namespace hca::sweep
