// Planning: goal records as JSON, and the experiment's progress files (rewritten
// atomically after every goal, so an interrupted run resumes from the last whole goal).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planners/experiment.hpp"

namespace decant::planning {

nlohmann::json to_json(const HighLevelState& s);
HighLevelState state_from_json(const nlohmann::json& j);
nlohmann::json to_json(const GoalRecord& record);
GoalRecord record_from_json(const nlohmann::json& j);

// An absent file is an empty list; a malformed one is an error naming the file.
std::vector<GoalRecord> load_records(const std::filesystem::path& path);
// The same in two steps (one process reads, every process parses): the file's text ("" if
// absent), and the records in a progress file's text (`path` names it in errors).
std::string read_progress_text(const std::filesystem::path& path);
std::vector<GoalRecord> parse_records(const std::string& text, const std::filesystem::path& path);
void save_records(const std::filesystem::path& path, const std::vector<GoalRecord>& records);

}  // namespace decant::planning
