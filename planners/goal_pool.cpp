#include "planners/goal_pool.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>

#include "planners/records.hpp"

namespace decant::planning {

std::string summary_of(const std::vector<GoalRecord>& records) {
  int found = 0, success = 0, errors = 0;
  for (const GoalRecord& r : records) {
    found += r.plan.found;
    success += r.executed && r.execution.success;
    errors += !r.error.empty();
  }
  return std::to_string(found) + "/" + std::to_string(records.size()) + " plans, " + std::to_string(success) +
         " succeeded" + (errors ? ", " + std::to_string(errors) + " failed with an error" : "");
}

void load_goal_sets(std::vector<GoalSet>& sets, Team& team) {
  for (GoalSet& set : sets) {
    set.records = parse_records(team.broadcast(team.is_root() ? read_progress_text(set.progress) : ""), set.progress);
    std::vector<bool> have(static_cast<std::size_t>(std::max(0, set.count)), false);
    for (const GoalRecord& r : set.records) {
      if (r.index < 0 || r.index >= set.count || have[r.index] || r.round != set.round || r.phase != set.phase ||
          r.planner != set.planner)
        throw std::runtime_error(set.progress.string() + ": holds goal " + std::to_string(r.index) +
                                 " of another phase or beyond the " + std::to_string(set.count) +
                                 " goals the configuration asks for; remove it to redo the phase");
      have[r.index] = true;
    }
    std::sort(set.records.begin(), set.records.end(),
              [](const GoalRecord& a, const GoalRecord& b) { return a.index < b.index; });
  }
}

void run_goal_pool(std::vector<GoalSet>& sets, const std::string& label,
                   const std::function<GoalRecord(std::size_t, int)>& run, Team& team,
                   const ExperimentObserver& observer, const std::function<std::string(std::size_t)>& detail) {
  std::vector<std::pair<std::size_t, int>> jobs;  // (set, goal index) still to run
  int done = 0, total = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    std::vector<bool> have(static_cast<std::size_t>(std::max(0, sets[i].count)), false);
    for (const GoalRecord& r : sets[i].records) have[r.index] = true;
    for (int k = 0; k < sets[i].count; ++k)
      if (!have[k]) jobs.emplace_back(i, k);
    done += static_cast<int>(sets[i].records.size());
    total += sets[i].count;
  }
  const bool root = team.is_root();
  if (root && observer.begin_phase) observer.begin_phase(label, total);
  auto insert = [](GoalSet& set, GoalRecord record) {
    auto at = std::lower_bound(set.records.begin(), set.records.end(), record.index,
                               [](const GoalRecord& r, int index) { return r.index < index; });
    set.records.insert(at, std::move(record));
  };
  // Every member keeps the records as they travelled (JSON), so all hold the same bits.
  const std::vector<std::string> results = share_jobs(
      team, static_cast<int>(jobs.size()),
      [&](int j) {
        GoalSet& set = sets[jobs[j].first];
        GoalRecord r = run(jobs[j].first, jobs[j].second);
        r.round = set.round;
        r.phase = set.phase;
        r.planner = set.planner;
        r.index = jobs[j].second;
        return to_json(r).dump();
      },
      [&](int j, const std::string& bytes) {  // the root, as each goal finishes
        GoalSet& set = sets[jobs[j].first];
        insert(set, record_from_json(nlohmann::json::parse(bytes)));
        save_records(set.progress, set.records);
        ++done;
        if (observer.advance) observer.advance(done, (detail ? detail(jobs[j].first) : "") + summary_of(set.records));
      });
  if (!root)
    for (std::size_t j = 0; j < jobs.size(); ++j)
      insert(sets[jobs[j].first], record_from_json(nlohmann::json::parse(results[j])));
  if (root && observer.end_phase) observer.end_phase();
}

}  // namespace decant::planning
