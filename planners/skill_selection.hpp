// Planning: which skills a configuration plans with: `skills` merges into the defaults,
// "enabled": false drops one, `skills_only` keeps just the named ones.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "planners/skill_models.hpp"

namespace decant::planning {

// The value of skills.<name>.enabled: true keeps the skill, false drops it; anything else
// throws std::invalid_argument naming source and field.
bool skill_enabled(const nlohmann::json& value, const std::string& source, const std::string& field);

// `skills_only`: a JSON array of skill names; keeps exactly those (in the configured order).
// A name that is not configured, or not a string, throws naming source and field.
void keep_only_skills(const nlohmann::json& names, std::vector<SkillConfig>& skills, const std::string& source);

// Adds {"enabled": false} to the JSON `skills` object for every default skill missing from
// `skills`, so that the written configuration parses back to the same skill set.
void mark_dropped_defaults(nlohmann::json& skills_object, const std::vector<SkillConfig>& skills);

}  // namespace decant::planning
