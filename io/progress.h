/**
 * @file io/progress.h
 * @brief The progress line on stderr: step, t, dt and what limits it, particles, ETA.
 */
#pragma once

#include <chrono>
#include <string>

namespace io {

/// A duration for people: "12.3 s", "4.5 min", "2.0 h", "3.1 days", "1.2e+140 years".
std::string format_duration(double seconds);

class Progress {
public:
  Progress(bool quiet, double end_time);
  void update(long step, double t, double dt, const std::string& reason, std::size_t particles,
              bool force = false);
  void finish();

private:
  bool quiet_;
  double end_time_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

} // namespace io
