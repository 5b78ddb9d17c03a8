/**
 * @file tests/armco_iron.h
 * @brief The Taylor plate's material for tests: Armco iron, Mie–Grüneisen (c0 3630 m/s, s 1.8,
 *        Gamma0 1.81), elastic–perfectly plastic (G 80 GPa, Y 0.6 GPa).
 */
#pragma once

#include "materials/eos.h"
#include "materials/material.h"
#include "materials/strength.h"

#include <memory>

namespace test_scenes {

inline materials::Material armco_iron() {
  materials::Material m;
  m.name = "armco_iron";
  m.density = 7850;
  m.eos = std::make_shared<materials::MieGruneisen>(7850, 3630, 1.8, 1.81);
  m.strength = std::make_shared<materials::ElasticPerfectlyPlastic>(80e9, 0.6e9);
  return m;
}

} // namespace test_scenes
