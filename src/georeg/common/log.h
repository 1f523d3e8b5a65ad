#pragma once
// One logger for the whole project (spdlog), plus a terminal progress line.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstddef>
#include <string>

namespace georeg {

/// Sets the global log level from a name ("trace" … "off"); unknown names throw.
void set_log_level(const std::string& level);

/// Progress of a long loop, printed to stderr at most every `min_interval`
/// (in place on a terminal, as plain lines otherwise); silent when quiet.
class Progress {
 public:
  Progress(std::string label, std::size_t total, bool quiet = false,
           std::chrono::milliseconds min_interval = std::chrono::milliseconds(500));
  void update(std::size_t done);
  void finish();
  ~Progress();

 private:
  std::string label_;
  std::size_t total_;
  bool quiet_, tty_, finished_ = false;
  std::chrono::milliseconds min_interval_;
  std::chrono::steady_clock::time_point start_, last_;
};

/// Wall-clock stopwatch (seconds as double).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  double milliseconds() const { return 1e3 * seconds(); }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace georeg
