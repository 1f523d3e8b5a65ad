// Test helper of the flight tests (label "flight"): the simulator's `ci`
// scenario (40 s, 512-column LiDAR, small synthetic campus), simulated once
// into the build tree and shared by every flight test (ctest RESOURCE_LOCK
// sim_ci keeps two from simulating at once).
#pragma once

#include <filesystem>
#include <string>

#include "georeg/sim/scenario.h"
#include "georeg/sim/simulator.h"

namespace georeg::testing {

inline std::string ci_flight() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(GEOREG_BINARY_DIR) / "test_data" / "sim_ci";
  if (!fs::exists(dir / "simulation_summary.json")) {
    fs::remove_all(dir);
    sim::SimulateOptions o;
    o.out_dir = dir.string();
    o.quiet = true;
    sim::simulate(sim::scenario_preset("ci"), o);
  }
  return dir.string();
}

}  // namespace georeg::testing
