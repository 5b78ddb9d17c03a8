/**
 * @file io/output.h
 * @brief ParaView output: one VTP file of the particles per frame (VTK's XML writer) and one
 *        .pvd series listing them (deal.II's PVD record). Every file is written atomically.
 */
#pragma once

#include "sph/particle_system.h"

#include <string>
#include <utility>
#include <vector>

namespace io {

/// Write `content` to `path` through a temporary file and a rename, so no reader sees half a file.
void write_atomically(const std::string& path, const std::string& content);

class FrameWriter {
public:
  /// Frames go to `dir`/frames/`prefix`_NNNNNN.vtp, the series to `dir`/`basename`.pvd.
  FrameWriter(std::string dir, std::string basename, std::string prefix = "particles");

  template <int dim>
  void write(const sph::ParticleSystem<dim>& system, double time, long step);

  std::size_t frames() const { return records_.size(); }

private:
  void write_series() const;

  std::string dir_, basename_, prefix_;
  std::vector<std::pair<double, std::string>> records_;
};

} // namespace io
