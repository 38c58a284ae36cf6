#include "planners/experiment.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>

#include "engine/atomic_file.hpp"
#include "engine/csv.hpp"
#include "engine/input_limits.hpp"
#include "engine/output_lock.hpp"
#include "engine/plugin/scene_info.hpp"
#include "engine/simulation.hpp"
#include "planners/diagnostics.hpp"
#include "planners/figure.hpp"
#include "planners/model_set.hpp"
#include "planners/records.hpp"

namespace decant::planning {

using nlohmann::json;
namespace fs = std::filesystem;

ExperimentConfig default_experiment_config() {
  ExperimentConfig c;
  c.skills = {
      {"move_pourer", "kinematic_move_pourer", "", "{}", 1.0, 0.08},
      {"pour", "random_forest", "pour_prior", R"({"trees":100,"max_depth":20})", 1.0, 0.3},
  };
  c.mde_options = R"({"nu":2.5,"restarts":2})";
  return c;
}

// --- Configuration ------------------------------------------------------------------

namespace {

class ConfigReader {
 public:
  ConfigReader(const json& object, std::string path, const std::string& source)
      : object_(object), path_(std::move(path)), source_(source) {
    if (!object_.is_object()) fail(path_.empty() ? "(top level)" : path_, "expected an object");
  }
  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw std::invalid_argument(source_ + ": " + field + ": " + why);
  }
  std::string at(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  const json* find(const char* key) {
    seen_.insert(key);
    auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  // A finite number in [lo, hi].
  void number(const char* key, double& out, double lo, double hi) {
    if (const json* v = find(key)) {
      if (!v->is_number()) fail(at(key), "expected a number");
      out = v->get<double>();
      check_range(at(key), out, lo, hi);
    }
  }
  // An integer in [lo, hi], read at full width (4294967297 is out of range, not 1).
  void integer(const char* key, int& out, int lo, int hi) {
    if (const json* v = find(key)) {
      if (!v->is_number_integer()) fail(at(key), "expected an integer");
      const bool too_large = v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(hi);
      const std::int64_t wide = too_large ? std::int64_t{hi} + 1 : v->get<std::int64_t>();
      if (wide < lo || wide > hi)
        fail(at(key), "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + " (got " + v->dump() + ")");
      out = static_cast<int>(wide);
    }
  }
  void seed(const char* key, std::uint64_t& out) {
    if (const json* v = find(key)) {
      if (!v->is_number_unsigned()) fail(at(key), "expected a non-negative integer");
      out = v->get<std::uint64_t>();
    }
  }
  void text(const char* key, std::string& out) {
    if (const json* v = find(key)) {
      if (!v->is_string()) fail(at(key), "expected a string");
      out = v->get<std::string>();
    }
  }
  void object_text(const char* key, std::string& out) {
    if (const json* v = find(key)) {
      if (!v->is_object()) fail(at(key), "expected a JSON object of model options");
      out = v->dump();
    }
  }
  // [a, b], both in [lo, hi]; a range (a <= b) unless `ordered` is false.
  void pair(const char* key, double& a, double& b, double lo, double hi, bool ordered = true) {
    if (const json* v = find(key)) {
      if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number())
        fail(at(key), "expected [a, b]");
      a = (*v)[0].get<double>();
      b = (*v)[1].get<double>();
      check_range(at(key) + "[0]", a, lo, hi);
      check_range(at(key) + "[1]", b, lo, hi);
      if (ordered && a > b) fail(at(key), "expected [a, b] with a <= b");
    }
  }
  void check_range(const std::string& field, double value, double lo, double hi) const {
    if (!(lo <= value && value <= hi)) {
      std::ostringstream msg;
      msg << "must be in [" << lo << ", " << hi << "] (got " << value << ")";
      fail(field, msg.str());
    }
  }
  void finish() const {
    for (auto it = object_.begin(); it != object_.end(); ++it)
      if (!seen_.count(it.key())) fail(at(it.key().c_str()), "unknown key");
  }

 private:
  const json& object_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> seen_;
};

}  // namespace

// Every number is checked against the range it is meant for before any work, so that a
// bad value fails at once, not after minutes of collection (README, "Input limits").
ExperimentConfig parse_experiment_config(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    throw std::invalid_argument(source + ": not valid JSON: " + e.what());
  }
  constexpr int kMaxGoals = 100'000;
  ExperimentConfig c = default_experiment_config();
  ConfigReader r(root, "", source);
  r.text("scene", c.scene);
  if (c.scene.empty()) r.fail("scene", "must name a scene file");
  r.integer("rounds", c.rounds, 1, kMaxRounds);
  r.seed("seed", c.seed);
  r.integer("threads", c.threads, 1, limits::kThreads);
  r.integer("collect_f", c.collect_f, 0, kMaxGoals);
  r.integer("collect_mde", c.collect_mde, 2, kMaxGoals);
  r.number("validation_fraction", c.validation_fraction, 0, 1);
  if (c.validation_fraction >= 1) r.fail("validation_fraction", "must be in [0, 1)");
  r.integer("test_goals", c.test_goals, 0, kMaxGoals);
  r.text("mde_model", c.mde_model);
  r.object_text("mde_options", c.mde_options);
  if (const json* skills = r.find("skills")) {
    if (!skills->is_object()) r.fail("skills", "expected an object of skills");
    for (auto it = skills->begin(); it != skills->end(); ++it) {
      auto found = std::find_if(c.skills.begin(), c.skills.end(), [&](const SkillConfig& s) { return s.name == it.key(); });
      if (found == c.skills.end()) {
        c.skills.push_back({it.key(), "", "", "{}", 1.0, 0.1});
        found = c.skills.end() - 1;
      }
      ConfigReader sr(*it, "skills." + it.key(), source);
      sr.text("model", found->model);
      sr.text("initial_model", found->initial_model);
      sr.object_text("model_options", found->model_options);
      sr.number("beta", found->beta, 0, 100);
      sr.number("d_max", found->d_max, 0, 1e6);
      if (!(found->d_max > 0)) sr.fail(sr.at("d_max"), "must be positive");
      sr.finish();
      if (found->model.empty()) r.fail("skills." + it.key() + ".model", "is required");
    }
  }
  if (const json* p = r.find("planner")) {
    ConfigReader pr(*p, "planner", source);
    PlannerSettings& s = c.planner;
    pr.number("weight", s.weight, 0, 1000);
    pr.integer("samples_per_skill", s.samples_per_skill, 1, 100'000);
    pr.integer("max_expansions", s.max_expansions, 1, 10'000'000);
    pr.integer("max_depth", s.max_depth, 1, 1000);
    pr.number("timeout_seconds", s.timeout_seconds, 0, 7 * 86400.0);
    if (!(s.timeout_seconds > 0)) pr.fail(pr.at("timeout_seconds"), "must be positive");
    pr.number("duplicate_distance", s.duplicate_distance, 0, 10);
    // Every expansion keeps samples_per_skill children per skill: bound the search's memory.
    if (static_cast<double>(s.samples_per_skill) * s.max_expansions > 1e7)
      pr.fail("planner", "samples_per_skill x max_expansions must be at most 10 million edges per plan");
    pr.finish();
  }
  if (const json* t = r.find("tasks")) {
    ConfigReader tr(*t, "tasks", source);
    tr.pair("box_x", c.regions.x_min, c.regions.x_max, -100, 100);
    tr.pair("box_z", c.regions.z_min, c.regions.z_max, -100, 100);
    tr.pair("water_share", c.regions.share_min, c.regions.share_max, 0, 1);
    tr.number("box_tolerance", c.box_limits.tolerance, 0, 10);
    tr.number("water_tolerance", c.water_limits.tolerance, 0, 1);
    if (!(c.box_limits.tolerance > 0)) tr.fail(tr.at("box_tolerance"), "must be positive");
    if (!(c.water_limits.tolerance > 0)) tr.fail(tr.at("water_tolerance"), "must be positive");
    double spill = c.box_limits.max_spill;
    tr.number("max_spill", spill, 0, 1);
    c.box_limits.max_spill = c.water_limits.max_spill = spill;
    tr.pair("pour_point", c.pour_point.x, c.pour_point.z, -100, 100, false);
    tr.finish();
  }
  if (const json* e = r.find("execution")) {
    ConfigReader er(*e, "execution", source);
    er.integer("settle_steps", c.execution.settle_steps, 0, 100'000);
    er.finish();
  }
  if (const json* p = r.find("plugins")) {
    if (!p->is_array()) r.fail("plugins", "expected an array of paths");
    for (const json& v : *p) {
      if (!v.is_string()) r.fail("plugins", "expected an array of paths");
      c.plugins.push_back(v.get<std::string>());
    }
  }
  r.finish();
  return c;
}

ExperimentConfig load_experiment_config(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path, input_file_limit(limits::kJsonFileBytes), "an experiment configuration");
  } catch (const InputFileError& e) {
    throw std::invalid_argument(e.what());
  }
  return parse_experiment_config(text, path);
}

std::string experiment_config_to_json(const ExperimentConfig& c) {
  json skills = json::object();
  for (const SkillConfig& s : c.skills)
    skills[s.name] = {{"model", s.model},
                      {"initial_model", s.initial_model},
                      {"model_options", json::parse(s.model_options)},
                      {"beta", s.beta},
                      {"d_max", s.d_max}};
  const json root = {
      {"scene", c.scene},
      {"rounds", c.rounds},
      {"seed", c.seed},
      {"threads", c.threads},
      {"collect_f", c.collect_f},
      {"collect_mde", c.collect_mde},
      {"validation_fraction", c.validation_fraction},
      {"test_goals", c.test_goals},
      {"mde_model", c.mde_model},
      {"mde_options", json::parse(c.mde_options)},
      {"skills", skills},
      {"planner",
       {{"weight", c.planner.weight},
        {"samples_per_skill", c.planner.samples_per_skill},
        {"max_expansions", c.planner.max_expansions},
        {"max_depth", c.planner.max_depth},
        {"timeout_seconds", c.planner.timeout_seconds},
        {"duplicate_distance", c.planner.duplicate_distance}}},
      {"tasks",
       {{"box_x", {c.regions.x_min, c.regions.x_max}},
        {"box_z", {c.regions.z_min, c.regions.z_max}},
        {"water_share", {c.regions.share_min, c.regions.share_max}},
        {"box_tolerance", c.box_limits.tolerance},
        {"water_tolerance", c.water_limits.tolerance},
        {"max_spill", c.box_limits.max_spill},
        {"pour_point", {c.pour_point.x, c.pour_point.z}}}},
      {"execution", {{"settle_steps", c.execution.settle_steps}}},
      {"plugins", c.plugins},
  };
  return root.dump(2) + "\n";
}

// --- Summaries ------------------------------------------------------------------------

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::vector<SummaryRow> summarise(const std::vector<GoalRecord>& records) {
  std::map<std::tuple<int, std::string, std::string>, std::vector<const GoalRecord*>> groups;
  for (const GoalRecord& r : records)
    if (r.phase == "test") groups[{r.round, task_kind_name(r.task), r.planner}].push_back(&r);
  std::vector<SummaryRow> rows;
  for (const auto& [key, group] : groups) {
    SummaryRow row;
    row.round = std::get<0>(key);
    row.task = std::get<1>(key);
    row.planner = std::get<2>(key);
    std::vector<double> times;
    double spill = 0;
    for (const GoalRecord* r : group) {
      ++row.goals;
      times.push_back(r->plan.seconds);
      if (!r->plan.found) continue;
      ++row.plans_found;
      row.successes += r->execution.success;
      spill += planning::spilled(r->execution.final_state);
    }
    row.plan_found_rate = row.goals ? static_cast<double>(row.plans_found) / row.goals : 0;
    row.success_given_plan = row.plans_found ? static_cast<double>(row.successes) / row.plans_found : 0;
    row.mean_spill = row.plans_found ? spill / row.plans_found : 0;
    row.median_plan_seconds = median(times);
    row.mean_plan_seconds = times.empty() ? 0 : std::accumulate(times.begin(), times.end(), 0.0) / times.size();
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

std::string format_summary(const std::vector<SummaryRow>& rows) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-5s %-16s %-8s %6s %6s %9s %9s %14s %8s %10s\n", "round", "task", "planner",
                "goals", "plans", "found %", "success", "success|plan %", "spill %", "plan s (med)");
  out << line;
  for (const SummaryRow& r : rows) {
    std::snprintf(line, sizeof line, "%-5d %-16s %-8s %6d %6d %9.1f %9d %14.1f %8.2f %10.3f\n", r.round,
                  r.task.c_str(), r.planner.c_str(), r.goals, r.plans_found, 100 * r.plan_found_rate, r.successes,
                  100 * r.success_given_plan, 100 * r.mean_spill, r.median_plan_seconds);
    out << line;
  }
  return out.str();
}

// --- The protocol -----------------------------------------------------------------------

namespace {

std::uint64_t derive_seed(std::uint64_t seed, std::initializer_list<std::uint64_t> parts) {
  std::uint64_t z = seed;
  for (std::uint64_t p : parts) {
    z += 0x9e3779b97f4a7c15ull * (p + 1);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
  }
  return z;
}

std::uint64_t phase_code(const std::string& phase) {
  return phase == "collect_f" ? 1 : phase == "collect_mde" ? 2 : 3;
}

class Runner {
 public:
  Runner(const ExperimentConfig& config, const std::string& out_dir, const plugin::PluginRegistry& registry,
         const ExperimentObserver& observer)
      : config_(config),
        dir_(out_dir),
        registry_(registry),
        observer_(observer),
        sim_(load_scene_file(config.scene), config.threads),
        scene_(plugin::make_scene_info(sim_.model())),
        models_(config, registry) {}

  ExperimentResults run() {
    const auto t0 = std::chrono::steady_clock::now();
    prepare_directory();
    // Every goal starts from the same settled state: water at rest in the pourer.
    for (int k = 0; k < 100; ++k) sim_.step();
    start_state_ = sim_.state();
    start_ = sim_.high_level_state();
    log("start state: " + describe(start_));

    ExperimentResults results;
    for (int round = 1; round <= config_.rounds; ++round) {
      log("round " + std::to_string(round));
      if (round == 1) {
        models_.use_initial_models();
        append(results.records, collect(round, "collect_f", config_.collect_f, false));
        models_.fit_effect_models(learning_data(results.records), config_.seed + round, dir_ / "models", round);
      }
      // D_MDE: planned with the updated models; from round 2 on with the last MDEs.
      auto mde_records = collect(round, "collect_mde", config_.collect_mde, round > 1);
      append(results.records, mde_records);
      if (round > 1)
        models_.fit_effect_models(learning_data(results.records), config_.seed + round, dir_ / "models", round);
      fit_mdes(round, results);
      for (TaskKind task : {TaskKind::BoxAtLocation, TaskKind::WaterInBox}) {
        append(results.records, evaluate(round, task, "ours", true));
        append(results.records, evaluate(round, task, "control", false));
      }
      results.summary = summarise(results.records);
      write_results(results);
      write_figure4(results.summary, round, (dir_ / "figure4.png").string());
      write_diagnostics({round, &results.records, &results.validation, &scene_, start_,
                         [&](const Transition& t) { return models_.predict(t.skill, t); }, skill_d_max("move_pourer"),
                         config_.regions},
                        dir_);
    }
    results.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log("done in " + std::to_string(results.seconds) + " s");
    return results;
  }

 private:
  void prepare_directory() {
    // One writer per folder: a second run on it fails here (OutputFolderError, naming the
    // holder's PID) before it duplicates any work; a killed run's lock is taken over.
    lock_.emplace(dir_.string());
    fs::create_directories(dir_ / "datasets");
    fs::create_directories(dir_ / "models");
    fs::create_directories(dir_ / "progress");
    log_.open(dir_ / "log.txt", std::ios::app);
    const std::string config_json = experiment_config_to_json(config_);
    const fs::path config_path = dir_ / "config.json";
    if (fs::exists(config_path)) {
      std::ifstream in(config_path);
      std::stringstream text;
      text << in.rdbuf();
      // The thread count cannot change results (the engine is bitwise the same on any),
      // so a resumed run may use another one; every other setting must match.
      json previous = json::parse(text.str(), nullptr, false), current = json::parse(config_json);
      const json previous_threads = previous.is_object() ? previous["threads"] : json();
      if (previous.is_object()) previous.erase("threads");
      current.erase("threads");
      if (previous != current)
        throw std::invalid_argument((dir_ / "config.json").string() +
                                    ": this directory holds an experiment with other settings; use another --out");
      log("resuming in " + dir_.string());
      if (previous_threads != json(config_.threads))
        log("threads: " + previous_threads.dump() + " in config.json, " + std::to_string(config_.threads) +
            " now (results do not depend on it)");
    } else {
      write_file_atomically(config_path.string(), config_json);
    }
  }

  void log(const std::string& line) {
    if (log_) log_ << line << "\n" << std::flush;
    if (observer_.message) observer_.message(line);
  }

  double skill_d_max(const std::string& skill) const {
    for (const SkillConfig& s : config_.skills)
      if (s.name == skill) return s.d_max;
    return 0;
  }

  static std::string describe(const HighLevelState& s) {
    char text[160];
    std::snprintf(text, sizeof text, "x %.3f z %.3f theta %.3f w_cc %.3f w_tc %.3f", s.x, s.z, s.theta, s.w_cc,
                  s.w_tc);
    return text;
  }

  static void append(std::vector<GoalRecord>& to, const std::vector<GoalRecord>& from) {
    to.insert(to.end(), from.begin(), from.end());
  }

  std::unique_ptr<Task> task_for(TaskKind kind, std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    return sample_task(kind, config_.regions, config_.pour_point,
                       kind == TaskKind::BoxAtLocation ? config_.box_limits : config_.water_limits, rng);
  }

  // Plans one goal and, if a plan was found, executes it from the settled start state.
  GoalRecord run_goal(int round, const std::string& phase, const std::string& planner_name, int index,
                      TaskKind kind, std::uint64_t goal_seed, std::uint64_t plan_seed, bool preconditions) {
    const std::unique_ptr<Task> task = task_for(kind, goal_seed);
    GoalRecord record;
    record.round = round;
    record.phase = phase;
    record.planner = planner_name;
    record.index = index;
    record.task = kind;
    for (int k = 0; k < task->goal_size(); ++k) record.goal.push_back(task->goal_value(k));
    PlannerSettings settings = config_.planner;
    settings.use_preconditions = preconditions;
    settings.seed = plan_seed;
    record.plan = plan(*task, start_, models_.entries(preconditions), scene_, settings);
    if (record.plan.found) {
      sim_.set_state(start_state_);
      record.execution = execute_plan(sim_, registry_, record.plan.steps, *task, scene_, config_.execution);
      record.executed = true;
    }
    return record;
  }

  // Runs the goals of one phase, keeping each finished goal on disk (resumable).
  template <class Goal>
  std::vector<GoalRecord> run_phase(const std::string& label, const fs::path& progress_file, int count, Goal&& goal) {
    std::vector<GoalRecord> records = load_records(progress_file);
    if (static_cast<int>(records.size()) > count)
      throw std::runtime_error(progress_file.string() + ": holds more goals than the configuration asks for");
    if (!records.empty()) log(label + ": resuming after " + std::to_string(records.size()) + " goals");
    if (observer_.begin_phase) observer_.begin_phase(label, count);
    for (int k = static_cast<int>(records.size()); k < count; ++k) {
      records.push_back(goal(k));
      save_records(progress_file, records);
      if (observer_.advance) observer_.advance(k + 1, summary_of(records));
    }
    if (observer_.end_phase) observer_.end_phase();
    log(label + ": " + summary_of(records));
    return records;
  }

  static std::string summary_of(const std::vector<GoalRecord>& records) {
    int found = 0, success = 0;
    for (const GoalRecord& r : records) {
      found += r.plan.found;
      success += r.executed && r.execution.success;
    }
    return std::to_string(found) + "/" + std::to_string(records.size()) + " plans, " + std::to_string(success) +
           " succeeded";
  }

  std::vector<GoalRecord> collect(int round, const std::string& phase, int count, bool preconditions) {
    const fs::path progress = dir_ / "progress" / ("round_" + std::to_string(round) + "_" + phase + ".json");
    auto records = run_phase("round " + std::to_string(round) + " " + phase, progress, count, [&](int k) {
      // D_f teaches the Pour model: WaterInBox goals. D_MDE alternates the two tasks.
      const TaskKind kind = phase == "collect_f" || k % 2 ? TaskKind::WaterInBox : TaskKind::BoxAtLocation;
      const std::uint64_t seed = derive_seed(config_.seed, {static_cast<std::uint64_t>(round), phase_code(phase),
                                                            static_cast<std::uint64_t>(k)});
      return run_goal(round, phase, preconditions ? "ours" : "prior-models", k, kind, seed, seed + 1, preconditions);
    });
    write_dataset(dir_ / "datasets" / ("round_" + std::to_string(round) + "_" + phase), records);
    return records;
  }

  std::vector<GoalRecord> evaluate(int round, TaskKind task, const std::string& planner, bool preconditions) {
    const std::string name = "round_" + std::to_string(round) + "_test_" + task_kind_name(task) + "_" + planner;
    const std::uint64_t task_code = task == TaskKind::BoxAtLocation ? 1 : 2;
    return run_phase("round " + std::to_string(round) + " test " + task_kind_name(task) + " (" + planner + ")",
                     dir_ / "progress" / (name + ".json"), config_.test_goals, [&](int k) {
                       // The same goals and planner seeds for "ours" and "control", every round.
                       const std::uint64_t seed =
                           derive_seed(config_.seed, {phase_code("test"), task_code, static_cast<std::uint64_t>(k)});
                       return run_goal(round, "test", planner, k, task, seed, seed + 1, preconditions);
                     });
  }

  // Every executed transition so far, by skill.
  std::map<std::string, std::vector<Transition>> learning_data(const std::vector<GoalRecord>& records) const {
    std::map<std::string, std::vector<Transition>> by_skill;
    for (const GoalRecord& r : records)
      if (r.phase != "test")
        for (const Transition& t : r.execution.transitions) by_skill[t.skill].push_back(t);
    return by_skill;
  }

  void fit_mdes(int round, ExperimentResults& results) {
    // The transitions of this round's D_MDE (and earlier rounds'), split once per round.
    std::map<std::string, std::vector<Transition>> by_skill;
    for (const GoalRecord& r : results.records)
      if (r.phase == "collect_mde")
        for (const Transition& t : r.execution.transitions) by_skill[t.skill].push_back(t);
    for (auto& [skill, transitions] : by_skill) {
      std::mt19937_64 rng(derive_seed(config_.seed, {static_cast<std::uint64_t>(round), 7}));
      std::shuffle(transitions.begin(), transitions.end(), rng);
      const std::size_t held_out = static_cast<std::size_t>(std::ceil(config_.validation_fraction * transitions.size()));
      std::vector<Transition> validation(transitions.begin(), transitions.begin() + held_out);
      std::vector<Transition> train(transitions.begin() + held_out, transitions.end());
      MdeValidation v = models_.fit_mde(skill, train, validation, derive_seed(config_.seed, {static_cast<std::uint64_t>(round), 8}),
                                        dir_ / "models", round);
      v.round = round;
      log("MDE " + skill + " (" + v.model + "): " + std::to_string(v.train) + " train, " +
          std::to_string(v.validation) + " validation, MAE " + std::to_string(v.mean_absolute_error) +
          ", within 1 sigma " + std::to_string(v.within_one_sigma) + ", below mu + sigma " +
          std::to_string(v.coverage_beta1) + ", below mu + 2 sigma " + std::to_string(v.coverage_beta2));
      results.validation.push_back(v);
      write_transitions_csv(dir_ / "datasets" / ("round_" + std::to_string(round) + "_mde_train_" + skill + ".csv"),
                            skill, train, &models_);
      write_transitions_csv(
          dir_ / "datasets" / ("round_" + std::to_string(round) + "_mde_validation_" + skill + ".csv"), skill,
          validation, &models_);
    }
    models_.write_manifest(dir_ / "models" / "manifest.json", round);
  }

  void write_dataset(const fs::path& stem, const std::vector<GoalRecord>& records) {
    std::map<std::string, std::vector<Transition>> by_skill;
    for (const GoalRecord& r : records)
      for (const Transition& t : r.execution.transitions) by_skill[t.skill].push_back(t);
    for (const auto& [skill, transitions] : by_skill)
      write_transitions_csv(stem.string() + "_" + skill + ".csv", skill, transitions, nullptr);
  }

  void write_transitions_csv(const fs::path& path, const std::string& skill, const std::vector<Transition>& rows,
                             const ModelSet* deviations) {
    const plugin::Skill& s = registry_.skill(skill);
    CsvTable table;
    table.columns = {"x", "z", "theta", "w_cc", "w_tc"};
    for (const auto& p : s.params()) table.columns.push_back(p.name);
    for (const char* c : {"x_next", "z_next", "theta_next", "w_cc_next", "w_tc_next", "steps"})
      table.columns.push_back(c);
    if (deviations) table.columns.push_back("deviation");
    for (const Transition& t : rows) {
      std::vector<double> row{t.s.x, t.s.z, t.s.theta, t.s.w_cc, t.s.w_tc};
      row.insert(row.end(), t.params.begin(), t.params.end());
      for (double v : {t.s_next.x, t.s_next.z, t.s_next.theta, t.s_next.w_cc, t.s_next.w_tc}) row.push_back(v);
      row.push_back(t.steps);
      if (deviations) row.push_back(deviations->deviation_of(skill, t));
      table.rows.push_back(row);
    }
    write_csv(path.string(), table);
  }

  void write_results(const ExperimentResults& results) {
    const std::vector<std::string> columns{"round",      "task",      "planner",
                                           "goals",      "plans_found", "plan_found_rate",
                                           "successes",  "success_given_plan", "mean_spill",
                                           "median_plan_seconds", "mean_plan_seconds"};
    json rows = json::array();
    std::ostringstream text;  // results.csv: the same rows, one line each
    for (std::size_t c = 0; c < columns.size(); ++c) text << (c ? "," : "") << columns[c];
    text << "\n";
    for (const SummaryRow& r : results.summary) {
      const json row = {{"round", r.round},
                        {"task", r.task},
                        {"planner", r.planner},
                        {"goals", r.goals},
                        {"plans_found", r.plans_found},
                        {"plan_found_rate", r.plan_found_rate},
                        {"successes", r.successes},
                        {"success_given_plan", r.success_given_plan},
                        {"mean_spill", r.mean_spill},
                        {"median_plan_seconds", r.median_plan_seconds},
                        {"mean_plan_seconds", r.mean_plan_seconds}};
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const json& v = row.at(columns[c]);
        text << (c ? "," : "") << (v.is_string() ? v.get<std::string>() : v.dump());
      }
      text << "\n";
      rows.push_back(row);
    }
    json validation = json::array();
    for (const MdeValidation& v : results.validation)
      validation.push_back({{"round", v.round},
                            {"skill", v.skill},
                            {"model", v.model},
                            {"train", v.train},
                            {"validation", v.validation},
                            {"mean_absolute_error", v.mean_absolute_error},
                            {"within_one_sigma", v.within_one_sigma},
                            {"coverage_beta1", v.coverage_beta1},
                            {"coverage_beta2", v.coverage_beta2},
                            {"mean_deviation", v.mean_deviation}});
    const json root = {{"summary", rows}, {"mde_validation", validation}, {"start_state", start_.as_array()}};
    write_file_atomically((dir_ / "results.json").string(), root.dump(2) + "\n");
    write_file_atomically((dir_ / "results.csv").string(), text.str());
    write_file_atomically((dir_ / "mde_validation.json").string(), validation.dump(2) + "\n");
  }

  const ExperimentConfig& config_;
  fs::path dir_;
  const plugin::PluginRegistry& registry_;
  const ExperimentObserver& observer_;
  Simulation sim_;
  decant_scene_info scene_;
  ModelSet models_;
  State start_state_;
  HighLevelState start_;
  std::ofstream log_;
  std::optional<OutputLock> lock_;
};

}  // namespace

ExperimentResults run_experiment(const ExperimentConfig& config, const std::string& out_dir,
                                 const plugin::PluginRegistry& registry, const ExperimentObserver& observer) {
  Runner runner(config, out_dir, registry, observer);
  return runner.run();
}

}  // namespace decant::planning
