/**
 * @file io/progress.h
 * @brief The progress line on stderr: step, t, dt and what limits it, what is alive, ETA.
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
  /// `alive`: what the model holds now, as it says it ("particles 1340", "elements 1340",
  /// "particles 1232, elements 1032")
  void update(long step, double t, double dt, const std::string& reason, const std::string& alive,
              bool force = false);
  /// Whether update() would redraw now: the caller need not build the line's strings otherwise
  bool due() const;
  void finish();

private:
  bool quiet_;
  double end_time_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

} // namespace io
