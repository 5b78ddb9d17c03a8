/**
 * @file io/output.h
 * @brief ParaView output: one VTP file of the particles per frame (VTK's XML writer) and one
 *        .pvd series listing them, with other parts of the same frame (the FE mesh's VTU) beside
 *        them (written with VTK's XML elements). Every file is written atomically.
 */
#pragma once

#include "sph/particle_system.h"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace io {

/// A file of the run that could not be written (the message names it and why). Mid-run, the run
/// stops on it as on a bad state (exit 3), after trying to write its checkpoint and summary.
class OutputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Flush the finished temporary file `tmp` to the disk (fsync), rename it to `path`, and flush the
/// directory's entry, so that `path` holds the old file or the whole new one even after a power
/// loss; if the flush or the rename fails, remove `tmp` and throw OutputError naming `path` and
/// why.
void commit_file(const std::string& tmp, const std::string& path);

/// Write `content` to `path` through a temporary file and a rename, so no reader sees half a file.
/// Throws OutputError naming `path` if it cannot (the temporary file removed).
void write_atomically(const std::string& path, const std::string& content);

/// Create the run directory `dir` and its frames/ folder, or throw naming it (--output,
/// Output/Directory).
void make_run_directory(const std::string& dir);

/// Before a fresh run (not a restart) writes its first file into `dir`: remove what an earlier
/// run left there under the names a run writes (summary.json, checkpoint.h5, history*.csv,
/// parameters*.prm, conversions.csv, *.pvd, frames/particles*.vtp and mesh*.vtu, and their .tmp
/// files), so that the directory holds one run; any other file is left alone. Called once the
/// scene has been set up and its initial state checked, so that a run refused as bad input
/// leaves the earlier run's files as they were. Returns how many files it removed.
std::size_t clear_earlier_run(const std::string& dir);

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
