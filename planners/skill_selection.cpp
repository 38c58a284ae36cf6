#include "planners/skill_selection.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "planners/experiment.hpp"

namespace decant::planning {

bool skill_enabled(const nlohmann::json& value, const std::string& source, const std::string& field) {
  if (!value.is_boolean()) throw std::invalid_argument(source + ": " + field + ": expected true or false");
  return value.get<bool>();
}

void keep_only_skills(const nlohmann::json& names, std::vector<SkillConfig>& skills, const std::string& source) {
  const std::string field = source + ": skills_only: ";
  if (!names.is_array()) throw std::invalid_argument(field + "expected an array of skill names");
  std::set<std::string> keep;
  for (const nlohmann::json& name : names) {
    if (!name.is_string()) throw std::invalid_argument(field + "expected an array of skill names");
    const std::string n = name.get<std::string>();
    if (std::none_of(skills.begin(), skills.end(), [&](const SkillConfig& s) { return s.name == n; })) {
      std::string known;
      for (const SkillConfig& s : skills) known += (known.empty() ? "" : ", ") + s.name;
      throw std::invalid_argument(field + "'" + n + "' is not a configured skill (configured: " +
                                  (known.empty() ? "none" : known) + "; add it under \"skills\")");
    }
    keep.insert(n);
  }
  std::erase_if(skills, [&](const SkillConfig& s) { return !keep.count(s.name); });
}

void mark_dropped_defaults(nlohmann::json& skills_object, const std::vector<SkillConfig>& skills) {
  for (const SkillConfig& d : default_experiment_config().skills)
    if (std::none_of(skills.begin(), skills.end(), [&](const SkillConfig& s) { return s.name == d.name; }))
      skills_object[d.name] = {{"enabled", false}};
}

}  // namespace decant::planning
