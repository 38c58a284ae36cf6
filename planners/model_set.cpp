#include "planners/model_set.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

#include "engine/atomic_file.hpp"
#include "planners/diagnostics.hpp"

namespace decant::planning {

namespace fs = std::filesystem;
using nlohmann::json;

ModelSet::ModelSet(const ExperimentConfig& config, const plugin::PluginRegistry& registry)
    : config_(config), registry_(registry) {
  for (const SkillConfig& s : config.skills) {
    registry.skill(s.name);  // throws, listing the known skills, if it is not loaded
    registry.model_type(s.model);
    if (!s.initial_model.empty()) registry.model_type(s.initial_model);
    slots_.push_back({s, nullptr, nullptr, "", ""});
  }
  registry.model_type(config.mde_model);
}

plugin::ModelInstance ModelSet::create(const std::string& type, const std::string& skill,
                                       const std::string& options) const {
  const plugin::Skill& s = registry_.skill(skill);
  return registry_.model_type(type).create(skill, static_cast<std::uint32_t>(s.num_params()), options);
}

ModelSet::Slot& ModelSet::slot(const std::string& skill) {
  for (Slot& s : slots_)
    if (s.config.name == skill) return s;
  throw std::invalid_argument("no models are configured for skill '" + skill + "'");
}

const ModelSet::Slot& ModelSet::slot(const std::string& skill) const {
  return const_cast<ModelSet*>(this)->slot(skill);
}

void ModelSet::use_initial_models() {
  for (Slot& s : slots_) {
    const bool learned = registry_.model_type(s.config.model).needs_fit();
    const std::string& type = learned && !s.config.initial_model.empty() ? s.config.initial_model : s.config.model;
    if (learned && s.config.initial_model.empty())
      throw std::invalid_argument("skill '" + s.config.name + "': model '" + s.config.model +
                                  "' needs data and no initial_model is configured");
    s.effect = std::make_shared<plugin::ModelInstance>(
        create(type, s.config.name, type == s.config.model ? s.config.model_options : "{}"));
    s.deviation.reset();
  }
}

void ModelSet::fit_effect_models(const std::map<std::string, std::vector<Transition>>& data, std::uint64_t seed,
                                 const fs::path& dir, int round) {
  for (Slot& s : slots_) {
    if (!registry_.model_type(s.config.model).needs_fit()) continue;
    auto it = data.find(s.config.name);
    if (it == data.end() || it->second.size() < 2) continue;  // keep the initial model
    plugin::Transitions rows;
    rows.num_params = static_cast<std::uint32_t>(registry_.skill(s.config.name).num_params());
    for (const Transition& t : it->second) rows.add(t.s, t.params, t.s_next);
    auto model = std::make_shared<plugin::ModelInstance>(create(s.config.model, s.config.name, s.config.model_options));
    model->fit(rows, seed);
    fs::create_directories(dir / ("round_" + std::to_string(round)));
    s.effect_file = "round_" + std::to_string(round) + "/" + s.config.name + "." + s.config.model + ".model";
    model->save((dir / s.effect_file).string());
    s.effect = model;
  }
}

HighLevelState ModelSet::predict(const std::string& skill, const Transition& t) const {
  return slot(skill).effect->predict(t.s, t.params);
}

double ModelSet::deviation_of(const std::string& skill, const Transition& t) const {
  return plugin::deviation(t.s_next, predict(skill, t));
}

MdeValidation ModelSet::fit_mde(const std::string& skill, const std::vector<Transition>& train,
                                const std::vector<Transition>& validation, std::uint64_t seed, const fs::path& dir,
                                int round) {
  Slot& s = slot(skill);
  MdeValidation v;
  v.skill = skill;
  v.model = s.effect->type().name();
  v.train = static_cast<int>(train.size());
  v.validation = static_cast<int>(validation.size());
  if (train.size() < 2) return v;  // too little data: no precondition can be learned
  plugin::Transitions rows;
  rows.num_params = static_cast<std::uint32_t>(registry_.skill(skill).num_params());
  for (const Transition& t : train) rows.add(t.s, t.params, t.s_next, deviation_of(skill, t));
  auto mde = std::make_shared<plugin::ModelInstance>(create(config_.mde_model, skill, config_.mde_options));
  mde->fit(rows, seed);
  fs::create_directories(dir / ("round_" + std::to_string(round)));
  s.deviation_file = "round_" + std::to_string(round) + "/" + skill + "." + v.model + "." + config_.mde_model + ".model";
  mde->save((dir / s.deviation_file).string());
  s.deviation = mde;
  int inside = 0;
  for (const Transition& t : validation) {
    const double d = deviation_of(skill, t);
    const plugin::Deviation p = mde->predict_deviation(t.s, t.params);
    v.mean_absolute_error += std::abs(p.mean - d);
    v.mean_deviation += d;
    inside += std::abs(p.mean - d) <= p.std;
    v.held_out.push_back({d, p.mean, p.std});
  }
  if (!validation.empty()) {
    v.mean_absolute_error /= validation.size();
    v.mean_deviation /= validation.size();
    v.within_one_sigma = static_cast<double>(inside) / validation.size();
    v.coverage_beta1 = coverage(v.held_out, 1.0);
    v.coverage_beta2 = coverage(v.held_out, 2.0);
  }
  return v;
}

std::vector<SkillEntry> ModelSet::entries(bool with_deviation_estimators) const {
  std::vector<SkillEntry> out;
  for (const Slot& s : slots_) {
    if (!s.effect) continue;
    SkillModel m{s.effect, with_deviation_estimators ? s.deviation : nullptr, s.effect->type().cost()};
    out.push_back({registry_.skill(s.config.name), {m}, s.config.beta, s.config.d_max});
  }
  return out;
}

void ModelSet::write_manifest(const fs::path& path, int round) const {
  json skills = json::object();
  for (const Slot& s : slots_)
    skills[s.config.name] = {{"model", s.effect->type().name()},
                             {"model_file", s.effect_file},
                             {"model_options", json::parse(s.config.model_options)},
                             {"deviation_estimator", s.deviation ? config_.mde_model : ""},
                             {"deviation_file", s.deviation_file},
                             {"beta", s.config.beta},
                             {"d_max", s.config.d_max}};
  write_file_atomically(path.string(), json{{"round", round}, {"skills", skills}}.dump(2) + "\n");
}

void ModelSet::load_manifest(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot open (is this an experiment's output folder?)");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(path.string() + ": not valid JSON: " + e.what());
  }
  const fs::path dir = path.parent_path();
  for (Slot& s : slots_) {
    if (!root["skills"].contains(s.config.name)) continue;
    const json& j = root["skills"][s.config.name];
    const std::string model = j.at("model").get<std::string>(), file = j.at("model_file").get<std::string>();
    const bool is_learned = model == s.config.model;
    s.effect = std::make_shared<plugin::ModelInstance>(
        create(model, s.config.name, is_learned ? s.config.model_options : "{}"));
    if (!file.empty()) s.effect->load((dir / file).string());
    s.effect_file = file;
    const std::string mde = j.at("deviation_estimator").get<std::string>();
    const std::string mde_file = j.at("deviation_file").get<std::string>();
    s.deviation.reset();
    if (!mde.empty()) {
      s.deviation = std::make_shared<plugin::ModelInstance>(create(mde, s.config.name, config_.mde_options));
      s.deviation->load((dir / mde_file).string());
    }
    s.deviation_file = mde_file;
  }
}

}  // namespace decant::planning
