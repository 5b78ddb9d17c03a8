/**
 * @file io/progress.cc
 * @brief Progress line (see progress.h); redrawn at most four times a second.
 */
#include "io/progress.h"

#include <cstdio>
#include <string>

namespace io {

Progress::Progress(bool quiet, double end_time)
    : quiet_(quiet), end_time_(end_time), start_(std::chrono::steady_clock::now()), last_(start_) {}

std::string format_duration(double s) {
  char buf[32];
  if (!(s >= 0)) return "?";
  if (s < 120)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else if (s < 2 * 86400)
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  else if (s < 1000 * 86400)
    std::snprintf(buf, sizeof buf, "%.1f days", s / 86400);
  else
    std::snprintf(buf, sizeof buf, "%.1e years", s / (365.25 * 86400));
  return buf;
}

void Progress::update(long step, double t, double dt, const std::string& reason,
                      const std::string& alive, bool force) {
  if (quiet_ || !(force || due())) return;
  const auto now = std::chrono::steady_clock::now();
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = t > 0 ? elapsed * (end_time_ - t) / t : 0.0;
  std::fprintf(stderr, "\rstep %8ld  t %.4e s  dt %.3e s (%s)  %s  ETA %s   ", step, t, dt,
               reason.c_str(), alive.c_str(), format_duration(eta > 0 ? eta : 0.0).c_str());
  std::fflush(stderr);
  printed_ = true;
}

bool Progress::due() const {
  return !quiet_ && std::chrono::steady_clock::now() - last_ >= std::chrono::milliseconds(250);
}

void Progress::finish() {
  if (!quiet_ && printed_) std::fprintf(stderr, "\n");
}

} // namespace io
