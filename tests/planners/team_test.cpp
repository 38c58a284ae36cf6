// Sharing jobs over a team: with members simulated by threads (an in-process stand-in for
// MPI ranks), every member gets every job's result in job order, each job runs once on
// member job % size, and the root sees each result exactly once as it arrives.
#include <gtest/gtest.h>

#include <barrier>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "planners/team.hpp"

namespace decant::planning {
namespace {

// What the members share: the root's mailbox and a broadcast slot.
struct Shared {
  explicit Shared(int n) : size(n), sync(n) {}
  int size;
  std::mutex mutex;
  std::condition_variable arrived;
  std::deque<std::pair<int, std::string>> mailbox;
  std::string slot;
  std::barrier<> sync;
};

class ThreadTeam : public Team {
 public:
  ThreadTeam(Shared& shared, int rank) : shared_(shared), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return shared_.size; }
  std::string broadcast(const std::string& text) override {
    if (is_root()) shared_.slot = text;
    shared_.sync.arrive_and_wait();
    std::string out = shared_.slot;
    shared_.sync.arrive_and_wait();
    return out;
  }
  void send_to_root(int job, const std::string& bytes) override {
    std::lock_guard lock(shared_.mutex);
    shared_.mailbox.emplace_back(job, bytes);
    shared_.arrived.notify_all();
  }
  std::optional<std::pair<int, std::string>> receive(bool wait) override {
    std::unique_lock lock(shared_.mutex);
    if (wait) shared_.arrived.wait(lock, [&] { return !shared_.mailbox.empty(); });
    if (shared_.mailbox.empty()) return std::nullopt;
    auto next = shared_.mailbox.front();
    shared_.mailbox.pop_front();
    return next;
  }

 private:
  Shared& shared_;
  int rank_;
};

TEST(Team, EveryMemberGetsEveryResultInJobOrder) {
  constexpr int kMembers = 3, kJobs = 11;
  Shared shared(kMembers);
  std::vector<std::vector<std::string>> got(kMembers);
  std::vector<int> ran_on(kJobs, -1), seen_by_root(kJobs, 0);
  std::mutex record;
  std::vector<std::thread> threads;
  for (int r = 0; r < kMembers; ++r)
    threads.emplace_back([&, r] {
      ThreadTeam team(shared, r);
      got[r] = share_jobs(
          team, kJobs,
          [&](int j) {
            // Member 1 is slow, so its results arrive after later jobs of the others.
            if (r == 1) std::this_thread::sleep_for(std::chrono::milliseconds(20));
            std::lock_guard lock(record);
            ran_on[j] = r;
            return "result " + std::to_string(j);
          },
          [&](int j, const std::string& bytes) {
            EXPECT_EQ(team.rank(), 0);
            EXPECT_EQ(bytes, "result " + std::to_string(j));
            ++seen_by_root[j];
          });
    });
  for (auto& t : threads) t.join();
  for (int r = 0; r < kMembers; ++r) {
    ASSERT_EQ(got[r].size(), static_cast<std::size_t>(kJobs)) << "member " << r;
    for (int j = 0; j < kJobs; ++j) EXPECT_EQ(got[r][j], "result " + std::to_string(j));
  }
  for (int j = 0; j < kJobs; ++j) {
    EXPECT_EQ(ran_on[j], j % kMembers) << "job " << j;
    EXPECT_EQ(seen_by_root[j], 1) << "job " << j;
  }
}

TEST(Team, ATeamOfOneRunsTheJobsInOrder) {
  std::vector<int> order;
  const auto results = share_jobs(
      solo_team(), 4, [&](int j) { return std::string(static_cast<std::size_t>(j), 'x'); },
      [&](int j, const std::string& bytes) {
        order.push_back(j);
        EXPECT_EQ(bytes.size(), static_cast<std::size_t>(j));
      });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0], "");  // an empty result survives too
  EXPECT_EQ(results[3], "xxx");
  EXPECT_TRUE(share_jobs(solo_team(), 0, [](int) { return std::string(); }, {}).empty());
}

}  // namespace
}  // namespace decant::planning
