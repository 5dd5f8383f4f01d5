// Long runs: 100,000 undamped implicit Euler steps of a small clamped bar swinging under gravity, and a block
// resting on the ground for 20,000 steps. Implicit Euler only dissipates, so the mechanical energy never rises above
// its start; no state is ever non-finite; the resident memory does not grow once the run is warm; the last
// thousand steps take about as long as the first thousand (no state that grows with the step count); the block
// never touches the ground (the barrier keeps every collision point above it).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "framesim/simulation/simulation.hpp"
#include "support/built_scene.hpp"

namespace framesim {
namespace {

/// The resident set size of this process, bytes (/proc/self/statm).
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0.0;
  double resident = 0.0;
  statm >> pages >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

TEST(Soak, HundredThousandUndampedStepsStayBoundedFiniteAndSteady) {
  const nlohmann::json scene = nlohmann::json::parse(R"({
    "grid": { "voxel_size": 0.05, "bounds": { "min": [0, 0, 0], "max": [0.4, 0.1, 0.1] } },
    "materials": [ { "name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "gel" } ],
    "frames": { "count": 2 },
    "model": { "frame_type": "affine" },
    "elasticity": { "law": "corotational", "relaxation": false },
    "boundary_conditions": [ { "type": "clamp", "region": { "min": [0, 0, 0], "max": [0.05, 0.1, 0.1] } } ],
    "loads": [ { "type": "gravity", "acceleration": [0, 0, -9.81] } ],
    "analysis": { "type": "dynamic", "steps": 100000, "time_step": 0.01 }
  })");
  const auto built = testing::build(scene, "soak.json");
  simulation::Simulation sim(built->scene, built->pre);
  constexpr int STEPS = 100000;
  constexpr int WINDOW = 1000;
  // At rest the mechanical energy (kinetic + elastic + the load's potential) is 0; implicit Euler dissipates.
  const double start_energy = sim.elastic().value(sim.q()) + sim.load_energy(sim.q());
  double peak = -std::numeric_limits<double>::infinity();
  double max_excess = 0.0;
  double first_window = 0.0;
  double last_window = 0.0;
  double warm_memory = 0.0;
  for (int k = 0; k < STEPS; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const simulation::StepReport r = sim.step();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
    ASSERT_TRUE(sim.q().allFinite() && sim.velocity().allFinite()) << "step " << r.step;
    const double energy = r.kinetic_energy + r.elastic_energy + sim.load_energy(sim.q());
    peak = std::max(peak, energy);
    max_excess = std::max(max_excess, energy - start_energy);
    if (k >= WINDOW && k < 2 * WINDOW)
      first_window += seconds; // the second thousand: warm caches, the first swings
    if (k >= STEPS - WINDOW)
      last_window += seconds;
    if (k == 2 * WINDOW)
      warm_memory = resident_bytes();
  }
  const double end_memory = resident_bytes();
  RecordProperty("peak_energy", std::to_string(peak));
  RecordProperty("first_window_seconds", std::to_string(first_window));
  RecordProperty("last_window_seconds", std::to_string(last_window));
  RecordProperty("memory_growth_bytes", std::to_string(end_memory - warm_memory));
  // The energy's scale: the elastic energy of the bar's static sag, |E_load| at equilibrium is of its order.
  const double scale = std::abs(sim.load_energy(sim.q())) + 1e-12;
  EXPECT_LE(max_excess, 1e-6 * scale) << "the mechanical energy rose above its start";
  // Memory: nothing kept per step (1 MiB of allocator slack at most over 98,000 steps).
  EXPECT_LT(end_memory - warm_memory, 1024.0 * 1024.0);
  // Time per step: steady within a factor of 2 (noise on a shared machine is well inside it).
  EXPECT_LT(last_window, 2.0 * first_window + 0.05);
}

TEST(Soak, ABlockRestingOnTheGroundNeverTouchesIt) {
  const nlohmann::json scene = nlohmann::json::parse(R"({
    "grid": { "voxel_size": 0.05, "bounds": { "min": [0, 0, 0.01], "max": [0.2, 0.2, 0.21] } },
    "materials": [ { "name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0.01], "max": [0.2, 0.2, 0.21], "material": "gel" } ],
    "frames": { "count": 2 },
    "model": { "frame_type": "affine" },
    "elasticity": { "law": "stable_neo_hookean" },
    "loads": [ { "type": "gravity", "acceleration": [0, 0, -9.81] } ],
    "contact": { "obstacles": [ { "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1] } ] },
    "analysis": { "type": "dynamic", "steps": 20000, "time_step": 0.005, "damping": { "mass": 5 } }
  })");
  const auto built = testing::build(scene, "rest.json");
  simulation::Simulation sim(built->scene, built->pre);
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 20000; ++k) {
    const simulation::StepReport r = sim.step();
    ASSERT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
    ASSERT_GT(r.min_contact_distance, 0.0) << "step " << r.step;
    closest = std::min(closest, r.min_contact_distance);
  }
  RecordProperty("closest_distance", std::to_string(closest));
  // It came to rest on the ground: within the barrier's reach, no longer moving.
  EXPECT_LT(sim.velocity().norm(), 1e-3);
}

} // namespace
} // namespace framesim
