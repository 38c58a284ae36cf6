// Planning: the processes that run an experiment together. A plain run is a team of one;
// under mpirun (or srun) every rank is a member. Goals are spread over the members, each
// member fits the same models from the same data, and only the root (rank 0) touches the
// output folder: it reads the progress files, writes every file and reports progress.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace decant::planning {

class Team {
 public:
  virtual ~Team() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  bool is_root() const { return rank() == 0; }

  // Collective: every member returns the root's `text` (the others' argument is ignored).
  virtual std::string broadcast(const std::string& text) { return text; }
  // A non-root member hands the root the result of job `job` and goes on at once.
  virtual void send_to_root(int job, const std::string& bytes);
  // The root takes the next result a member sent: waits for one, or with wait = false
  // returns nothing when none has arrived.
  virtual std::optional<std::pair<int, std::string>> receive(bool wait);
  // A non-root member waits until the root has taken everything it sent.
  virtual void finish_sends() {}
};

// The team of one process (the default of every run).
Team& solo_team();

// Runs jobs 0..count-1 spread over the team (job j on member j % size, in order) and
// returns every job's result on every member, in job order. On the root, `finished` sees
// each result as it arrives (its own at once; the others' between its own jobs), so it
// can save progress; with one member the jobs run in order and `finished` follows each.
std::vector<std::string> share_jobs(Team& team, int count, const std::function<std::string(int job)>& work,
                                    const std::function<void(int job, const std::string& result)>& finished);

}  // namespace decant::planning
