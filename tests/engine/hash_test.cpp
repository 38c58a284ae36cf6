// The project's one FNV-1a (common/fnv1a.hpp): the published test vectors, and the hashes
// built on it. The goal seeds' task codes and the planner's seed names hash with the same
// standard basis as before, so experiments keep their goals; the engine's state hash had a
// basis one digit short and now uses the standard one (it is compared within a run and
// stored nowhere, so no file changes).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "common/fnv1a.hpp"
#include "engine/model.hpp"
#include "planners/goal_seeds.hpp"

namespace decant {
namespace {

TEST(Fnv1a, GivesThePublishedTestVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
  const std::string text = "foobar";
  EXPECT_EQ(Fnv1a64().add(text.data(), 3).add(std::string_view(text).substr(3)).value(), fnv1a64(text))
      << "adding in pieces must equal hashing at once";
}

TEST(Fnv1a, TheStateHashIsFnv1aOfTheParticlesInIdOrderThenThePoses) {
  EXPECT_EQ(state_hash(State{}), kFnv1a64OffsetBasis) << "the standard basis (the old one was one digit short)";
  State s;
  s.x = {3, 1};
  s.y = {0, 0};
  s.z = {0, 0};
  s.vx = {0, 0};
  s.vy = {0, 2};
  s.vz = {0, 0};
  s.id = {1, 0};  // stored out of id order
  s.container_poses = {Pose{0.5f, 0, 0.25f, 0}};
  Fnv1a64 expected;
  const float particle0[6] = {1, 0, 0, 0, 2, 0}, particle1[6] = {3, 0, 0, 0, 0, 0};
  expected.add(particle0, sizeof particle0).add(particle1, sizeof particle1);
  expected.add(&s.container_poses[0], sizeof(Pose));
  EXPECT_EQ(state_hash(s), expected.value());
}

// A task other than the two built-in ones gets FNV-1a of its name with the top bit set;
// this code is the one every earlier release computed, so its goals stay the same.
TEST(Fnv1a, GoalSeedsOfANamedTaskAreUnchanged) {
  constexpr std::uint64_t kPourSomeCode = 0x80c8ba0089be482eull;  // computed by the previous code
  EXPECT_EQ(fnv1a64("pour-some") | (1ull << 63), kPourSomeCode);
  const planning::GoalSeeds g = planning::test_goal(5, "pour-some", 3);
  EXPECT_EQ(g.goal, planning::derive_seed(5, {2, kPourSomeCode, 3, 0}));
  EXPECT_EQ(g.planner, planning::derive_seed(5, {2, kPourSomeCode, 3, 1}));
}

}  // namespace
}  // namespace decant
