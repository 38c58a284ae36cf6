// `decant plan` plans one goal (with or without model preconditions), executes the plan
// in the engine and prints the outcome; `decant experiment` runs the paper's protocol.
#include <climits>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "apps/cli.hpp"
#include "apps/commands.hpp"
#include "apps/experiment_figures.hpp"
#include "apps/input_errors.hpp"
#include "apps/output_paths.hpp"
#include "apps/plugin_options.hpp"
#include "engine/csv.hpp"
#include "engine/frames.hpp"
#include "engine/plugin/registry.hpp"
#include "engine/plugin/scene_info.hpp"
#include "engine/simulation.hpp"
#include "planners/experiment.hpp"
#include "planners/model_set.hpp"

namespace decant::cli {

namespace {

std::vector<double> parse_goal(const std::string& text) {
  std::vector<double> values;
  for (const std::string& part : split_names(text)) values.push_back(parse_number("--goal", part));
  return values;
}

std::string format_state(const HighLevelState& s) {
  char text[200];
  std::snprintf(text, sizeof text, "x %.3f m, z %.3f m, theta %.3f rad, w_cc %.1f%%, w_tc %.1f%%, spilled %.1f%%",
                s.x, s.z, s.theta, 100 * s.w_cc, 100 * s.w_tc, 100 * planning::spilled(s));
  return text;
}

void print_plan(const planning::PlanResult& result) {
  if (!result.found) {
    std::printf("no plan (%s) after %d expansions, %d edges, %d refused by model preconditions, %.3f s\n",
                result.reason.c_str(), result.expansions, result.generated, result.refused_by_preconditions,
                result.seconds);
    return;
  }
  std::printf("plan of %zu steps found in %.3f s (%d expansions, %d edges, %d refused by model preconditions):\n",
              result.steps.size(), result.seconds, result.expansions, result.generated,
              result.refused_by_preconditions);
  for (std::size_t k = 0; k < result.steps.size(); ++k) {
    const planning::PlanStep& s = result.steps[k];
    std::printf("  %zu. %s(", k + 1, s.skill.c_str());
    for (std::size_t p = 0; p < s.params.size(); ++p) std::printf("%s%.4f", p ? ", " : "", s.params[p]);
    std::printf(") with %s", s.model.c_str());
    if (std::isfinite(s.deviation_mean))
      std::printf(", MDE mu %.4f sigma %.4f", s.deviation_mean, s.deviation_std);
    std::printf("\n     predicted: %s\n", format_state(s.predicted).c_str());
  }
}

}  // namespace

int plan_command(int argc, char** argv) {
  return run_guarded("plan", [&] {
    std::string task_name, goal_text, models_dir, config_path, export_dir;
    std::vector<std::string> plugins;
    bool no_preconditions = false;
    long long seed = 0;
    int threads = 0;
    ArgParser args("plan", "Plans one goal with the registry's skills and models, prints the plan, executes it in\n"
                           "the engine and prints the outcome (judged on the measured state).");
    args.option("task", "NAME", "box-at-location or water-in-box", &task_name)
        .option("goal", "VALUES", "x,z for box-at-location (m); the share V for water-in-box (e.g. 0.3)", &goal_text)
        .option("models", "DIR", "an experiment's output folder: use its fitted models and MDEs", &models_dir)
        .flag("no-preconditions", "plan without model preconditions (the paper's control)", &no_preconditions)
        .option("config", "FILE", "experiment configuration (scene, skills, planner settings)", &config_path)
        .option("seed", "S", "seed of the parameter sampler (default 0)", &seed, 0, LLONG_MAX)
        .option("threads", "T", "engine threads (default: the configuration's)", &threads, 0, limits::kThreads)
        .option("export", "DIR", "write the execution's frames and measure.csv to DIR (locked while running)",
                &export_dir)
        .repeated("plugin", "PATH", kPluginOptionHelp, &plugins)
        .epilog("Without --models the prior models are used (the kinematic MovePourer model and the\n"
                "round-1 Pour model); they have no MDEs, so add --no-preconditions.\n"
                "Example: decant plan --task water-in-box --goal 0.3 --models results/");
    if (!args.parse(argc, argv)) return kExitOk;
    if (task_name.empty() || goal_text.empty()) throw UsageError("--task and --goal are required");
    planning::ExperimentConfig config =
        config_path.empty() ? planning::default_experiment_config() : planning::load_experiment_config(config_path);
    if (threads > 0) config.threads = threads;
    plugins.insert(plugins.begin(), config.plugins.begin(), config.plugins.end());
    const plugin::PluginRegistry registry = load_registry(plugins);
    const planning::TaskKind kind = planning::parse_task_kind(task_name);
    const auto task = planning::make_task(kind, parse_goal(goal_text), config.pour_point,
                                          kind == planning::TaskKind::BoxAtLocation ? config.box_limits
                                                                                    : config.water_limits);
    planning::ModelSet models(config, registry);
    models.use_initial_models();
    if (!models_dir.empty()) models.load_manifest(std::filesystem::path(models_dir) / "models" / "manifest.json");
    const bool preconditions = !no_preconditions;
    const auto entries = models.entries(preconditions);
    if (preconditions)
      for (const planning::SkillEntry& e : entries)
        if (!e.models.front().deviation)
          throw std::invalid_argument("skill '" + e.skill.name() + "' has no fitted MDE, so its model precondition "
                                      "is unknown: pass --models DIR (an experiment's output) or --no-preconditions");

    Simulation sim(load_scene_file(config.scene), config.threads);
    for (int k = 0; k < 100; ++k) sim.step();  // the experiment's settled start state
    const decant_scene_info scene = plugin::make_scene_info(sim.model());
    const HighLevelState start = sim.high_level_state();
    std::printf("task: %s\nstart: %s\n", task->describe().c_str(), format_state(start).c_str());
    planning::PlannerSettings settings = config.planner;
    settings.use_preconditions = preconditions;
    settings.seed = static_cast<std::uint64_t>(seed);
    const planning::PlanResult result = planning::plan(*task, start, entries, scene, settings);
    print_plan(result);
    if (!result.found) return kExitFailure;

    std::optional<OutputLock> lock;
    std::optional<FrameExporter> exporter;
    if (!export_dir.empty()) {
      lock.emplace(export_dir);
      exporter.emplace(export_dir, sim.model(), 1);
    }
    const auto observer = [&](const Simulation& s, const plugin::SkillStep&) {
      if (exporter) exporter->export_frame(s.state());
    };
    const planning::Execution run = planning::execute_plan(sim, registry, result.steps, *task, scene,
                                                           config.execution, observer);
    for (std::size_t k = 0; k < run.transitions.size(); ++k) {
      const planning::Transition& t = run.transitions[k];
      std::printf("executed %zu. %s: %u steps%s\n     measured: %s\n", k + 1, t.skill.c_str(), t.steps,
                  t.terminated ? "" : " (step limit)", format_state(t.s_next).c_str());
    }
    if (run.aborted) std::printf("aborted: %s\n", run.note.c_str());
    std::printf("outcome: %s\nfinal: %s\n", run.success ? "SUCCESS" : "FAILURE", format_state(run.final_state).c_str());
    return run.success ? kExitOk : kExitFailure;
  }, is_bad_input);
}

int experiment_command(int argc, char** argv) {
  return run_guarded("experiment", [&] {
    std::string config_path, out_dir = "experiment";
    std::vector<std::string> plugins;
    int rounds = 0, threads = 0;
    long long seed = 0;
    bool no_figures = false;
    ArgParser args("experiment",
                   "Runs the paper's protocol: plan and execute N_f goals with the prior models (D_f), fit the\n"
                   "Pour forest, plan and execute N_MDE goals (D_MDE, 10% held out), fit a GP MDE per skill,\n"
                   "then plan 50 test goals per task with model preconditions (\"ours\") and without\n"
                   "(\"control\"), execute every plan found, and print the Figure-4 table.");
    args.option("config", "FILE", "JSON overriding the defaults (see planners/README.md)", &config_path)
        .option("out", "DIR", "output folder (default: experiment; locked while running); re-running with it resumes",
                &out_dir)
        .option("rounds", "K", "rounds of data collection and refitting (default 1)", &rounds, 1,
                planning::kMaxRounds)
        .option("seed", "S", "seed of all randomness (default 0)", &seed, 0, LLONG_MAX)
        .option("threads", "T", "engine threads (default 2; may change on resume)", &threads, 1, limits::kThreads)
        .flag("no-figures", "skip rendering the Figure-5 filmstrips", &no_figures)
        .repeated("plugin", "PATH", kPluginOptionHelp, &plugins)
        .epilog("Outputs in DIR: config.json, log.txt, datasets/*.csv, models/ (manifest.json and model\n"
                "files), mde_validation.json, results.json, results.csv, figure4.png and\n"
                "figure5_accurate.png / figure5_inaccurate.png. Interrupt at any time: re-running\n"
                "with the same DIR and settings continues after the last finished goal.");
    if (!args.parse(argc, argv)) return kExitOk;
    planning::ExperimentConfig config =
        config_path.empty() ? planning::default_experiment_config() : planning::load_experiment_config(config_path);
    if (args.given("rounds")) config.rounds = rounds;
    if (args.given("seed")) config.seed = static_cast<std::uint64_t>(seed);
    if (args.given("threads")) config.threads = threads;
    plugins.insert(plugins.begin(), config.plugins.begin(), config.plugins.end());
    const plugin::PluginRegistry registry = load_registry(plugins);
    // Held to the end (Figure 5 is written after the protocol); a second writer gets exit 2.
    const OutputLock lock(out_dir);

    std::unique_ptr<Progress> progress;
    planning::ExperimentObserver observer;
    observer.begin_phase = [&](const std::string& phase, int total) {
      progress = std::make_unique<Progress>(phase, total, true);
    };
    observer.advance = [&](int done, const std::string& detail) { progress->update(done, detail); };
    observer.end_phase = [&] {
      progress->finish();
      progress.reset();
    };
    observer.message = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };

    const planning::ExperimentResults results = planning::run_experiment(config, out_dir, registry, observer);
    std::printf("\nFigure 4: planning with model preconditions (ours) and without (control)\n%s",
                planning::format_summary(results.summary).c_str());
    for (const planning::MdeValidation& v : results.validation)
      std::printf("MDE round %d %s (%s): %d train / %d held out, |mu - d| %.4f, d inside mu +- sigma %.0f%%\n",
                  v.round, v.skill.c_str(), v.model.c_str(), v.train, v.validation, v.mean_absolute_error,
                  100 * v.within_one_sigma);
    if (!no_figures) write_figure5(config, registry, results, out_dir);
    std::printf("experiment took %.0f s; outputs in %s\n", results.seconds, out_dir.c_str());
    return kExitOk;
  }, is_bad_input);
}

}  // namespace decant::cli
