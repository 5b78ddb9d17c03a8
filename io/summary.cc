/**
 * @file io/summary.cc
 * @brief summary.json (see summary.h).
 */
#include "io/summary.h"

#include "io/output.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <vector>

namespace io {

std::string to_json(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["scene"] = s.scene;
  j["variant"] = s.variant;
  j["method"] = s.method;
  j["dim"] = s.dim;
  j["status"] = s.status;
  j["run"] = {{"steps", s.steps},
              {"end_time_s", s.end_time},
              {"wall_s", s.wall_s},
              {"threads", s.threads},
              {"particles", s.particles},
              {"pair_interactions_per_s", s.pair_interactions_per_s}};
  if (s.particles > 0) {
    j["run"]["neighbour_list_builds"] = s.list_builds;
    j["run"]["wall_reflections"] = s.wall_reflections;
  }
  nlohmann::ordered_json limits = nlohmann::ordered_json::object();
  for (const auto& [reason, n] : s.step_limits.by_reason)
    limits[reason] = n;
  j["run"]["steps_by_limit"] = limits;
  // the five that set the most steps, most first (ties in name order)
  std::vector<std::pair<std::string, long>> top(s.step_limits.by_where.begin(),
                                                s.step_limits.by_where.end());
  std::stable_sort(top.begin(), top.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  if (top.size() > 5) top.resize(5);
  nlohmann::ordered_json setters = nlohmann::ordered_json::array();
  for (const auto& [where, n] : top)
    setters.push_back({{"where", where}, {"steps", n}});
  j["run"]["step_set_most_by"] = setters;
  if (s.elements > 0) {
    j["run"]["elements"] = s.elements;
    j["run"]["nodes"] = s.nodes;
    j["run"]["element_updates_per_s"] = s.element_updates_per_s;
  }
  if (s.hybrid) {
    nlohmann::ordered_json by = nlohmann::ordered_json::object();
    for (const auto& [k, v] : s.conversions_by_criterion) by[k] = v;
    j["coupling"] = {{"conversions", s.conversions},
                     {"by_criterion", by},
                     {"elements_alive", s.elements_alive},
                     {"interface_work_J", s.interface_work_J},
                     {"interface_heat_J", s.interface_heat_J},
                     {"energy_error_mesh_rel", s.energy_mesh_rel},
                     {"energy_error_particles_rel", s.energy_particles_rel},
                     {"conversion_mass_rel", s.conversion_mass_rel},
                     {"conversion_momentum_rel", s.conversion_momentum_rel},
                     {"conversion_energy_rel", s.conversion_energy_rel}};
  }
  j["conservation"] = {
      {"mass_rel", s.mass_rel}, {"momentum_rel", s.momentum_rel}, {"energy_rel", s.energy_rel}};
  if (s.elements > 0) j["conservation"]["walls_energy_rel"] = s.walls_energy_rel;
  nlohmann::ordered_json obs = nlohmann::ordered_json::object();
  for (const auto& [k, v] : s.observables) obs[k] = v;
  j["observables"] = obs;
  return j.dump(2) + "\n";
}

void write_summary(const std::string& path, const RunSummary& s) {
  write_atomically(path, to_json(s));
}

} // namespace io
