/**
 * @file apps/preview.h
 * @brief What a scene sets up before its first step, for `impact check`.
 */
#pragma once

#include <cstddef>
#include <string>

namespace app {

/// A scene's initial state: its particles and elements, and the first stable step with what sets
/// it (the reason, and the particle or element).
struct Preview {
  std::size_t particles = 0, elements = 0, nodes = 0;
  double dt = 0;
  std::string reason, where;
};

} // namespace app
