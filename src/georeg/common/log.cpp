#include "georeg/common/log.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

namespace georeg {

void set_log_level(const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    throw std::invalid_argument("unknown log level '" + level +
                                "' (expected trace, debug, info, warn, error, critical or off)");
  }
  spdlog::set_level(lvl);
}

Progress::Progress(std::string label, std::size_t total, bool quiet,
                   std::chrono::milliseconds min_interval)
    : label_(std::move(label)),
      total_(total),
      quiet_(quiet),
      tty_(isatty(fileno(stderr)) != 0),
      min_interval_(min_interval),
      start_(std::chrono::steady_clock::now()),
      last_(start_ - min_interval) {}

void Progress::update(std::size_t done) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < min_interval_ && done < total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double pct = total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0;
  std::fprintf(stderr, "%s%s: %zu/%zu (%.0f%%) %.1f s%s", tty_ ? "\r" : "", label_.c_str(), done,
               total_, pct, elapsed, tty_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (quiet_) return;
  update(total_);
  if (tty_) std::fprintf(stderr, "\n");
}

Progress::~Progress() {
  if (!finished_ && !quiet_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace georeg
