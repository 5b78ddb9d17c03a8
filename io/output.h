/**
 * @file io/output.h
 * @brief ParaView output: one VTP file of the particles per frame (VTK's XML writer) and one
 *        .pvd series listing them, with other parts of the same frame (the FE mesh's VTU) beside
 *        them (written with VTK's XML elements). Every file is written atomically.
 */
#pragma once

#include "sph/particle_system.h"

#include <string>
#include <utility>
#include <vector>

namespace io {

/// Rename the finished temporary file `tmp` to `path`; if that fails, remove `tmp` and throw
/// std::runtime_error naming `path` and why.
void commit_file(const std::string& tmp, const std::string& path);

/// Write `content` to `path` through a temporary file and a rename, so no reader sees half a file.
/// Throws std::runtime_error naming `path` if it cannot (the temporary file removed).
void write_atomically(const std::string& path, const std::string& content);

/// Create the run directory `dir` and its frames/ folder, or throw naming it (--output,
/// Output/Directory).
void make_run_directory(const std::string& dir);

/// The effective parameters into `dir`: parameters.prm, or after a restart at step `step`
/// parameters_restart_<step>.prm (beside the first run's). Nothing if `prm` is empty.
void write_parameters(const std::string& dir, const std::string& prm, long step);

class FrameWriter {
public:
  /// Frames go to `dir`/frames/`prefix`_NNNNNN.vtp, the series to `dir`/`basename`.pvd.
  FrameWriter(std::string dir, std::string basename, std::string prefix = "particles");

  /// The particles as part 0 of the frame at `time`.
  template <int dim>
  void write(const sph::ParticleSystem<dim>& system, double time, long step);
  /// Another part of the frame at `time` (a file written by someone else, relative to `dir`).
  void add_part(double time, const std::string& file, int part);

  /// Frames of the particles written so far.
  std::size_t frames() const { return frames_; }
  const std::string& dir() const { return dir_; }

private:
  void write_series() const;

  struct Record {
    double time;
    std::string file;
    int part;
  };
  std::string dir_, basename_, prefix_;
  std::vector<Record> records_;
  std::size_t frames_ = 0;
};

} // namespace io
