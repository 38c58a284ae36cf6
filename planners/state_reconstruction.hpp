// Planning: an engine state for a high-level state s = [x, z, theta, w_cc, w_tc] that no
// simulation reached: the pourer at (x, z, theta) holding w_cc of the water at rest, the
// target holding w_tc at rest, the rest on the floor beyond the target. Each holder's
// water is settled once per particle count (and, for the pourer, per tilt) and cached.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "engine/measure.hpp"
#include "engine/simulation.hpp"

namespace decant::planning {

struct ReconstructionSettings {
  int settle_steps = 100;          // steps each cached configuration settles (the experiment's start state: 1 s)
  double theta_resolution = 0.01;  // rad: the pourer's water is settled at tilts on this grid
};

// Where the water of a reconstructed state is, in particles.
struct WaterCounts {
  int pourer = 0, target = 0, floor = 0;
};

class StateReconstruction {
 public:
  // Settles in `sim` (whose state it overwrites), which must outlive this object.
  explicit StateReconstruction(Simulation& sim, ReconstructionSettings settings = {});

  // The scene's particle count N shared out: round(w_cc N) in the pourer, round(w_tc N)
  // (at most what is left) in the target, the rest on the floor; shares outside [0, 1]
  // are clamped.
  WaterCounts counts_for(const HighLevelState& s) const;

  // The engine state for s, or nothing when there is none: the pourer may not take the
  // pose (it would meet the target or the floor), it would stand in the target's or the
  // floor's water, or its water does not stay in it at rest at that tilt. `why` (if
  // given) says which.
  std::optional<State> reconstruct(const HighLevelState& s, std::string* why = nullptr);

  std::size_t particles() const { return particles_; }
  // Cached configurations, and the engine steps spent settling them so far.
  std::size_t cached_configurations() const { return cache_.size(); }
  std::int64_t settle_steps_taken() const { return settle_steps_taken_; }

 private:
  enum class Holder { Pourer, Target, Floor };
  // A settled group of particles: positions and velocities in the pourer's own frame
  // (Pourer) or in the world (Target, Floor); empty `ok` when it would not stay.
  struct Settled {
    bool ok = true;
    std::vector<Vec3> x, v;
  };
  const Settled& settled(Holder holder, int count, int tilt_step);
  std::vector<Vec3> lattice(Holder holder, float tilt) const;
  Pose parking_pose(float tilt) const;

  Simulation& sim_;
  ReconstructionSettings settings_;
  std::size_t particles_ = 0;
  State scene_state_;  // the scene's initial state: container poses
  int pourer_ = -1, target_ = -1;
  std::map<std::tuple<int, int, int>, Settled> cache_;
  std::int64_t settle_steps_taken_ = 0;
};

}  // namespace decant::planning
