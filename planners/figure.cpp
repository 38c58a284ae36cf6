#include "planners/figure.hpp"

namespace decant::planning {

plot::Figure figure4(const std::vector<Figure4Bar>& bars, const std::string& title, const std::string& subtitle) {
  const std::vector<std::string> tasks{"box-at-location", "water-in-box"}, planners{"ours", "control"};
  plot::Figure figure(1000, 560, title);
  figure.set_subtitle(subtitle);
  figure.set_shared_legend(true);
  for (int panel = 0; panel < 2; ++panel) {
    plot::Panel& p = figure.add_panel(panel == 0 ? "Plan found (%)" : "Success given a plan (%)");
    p.x.categories = {"BoxAtLocation", "WaterInBox"};
    p.y.min = 0;
    p.y.max = 100;
    p.y.tick_step = 25;
    for (std::size_t k = 0; k < planners.size(); ++k) {
      plot::Bars series{
          k == 0 ? "ours (model preconditions)" : "control", plot::colour(static_cast<int>(k)), {}, {}, {}, "%.0f"};
      for (const std::string& task : tasks) {
        double value = plot::kAuto, low = plot::kAuto, high = plot::kAuto;
        for (const Figure4Bar& b : bars)
          if (b.task == task && b.planner == planners[k]) {
            value = 100 * (panel == 0 ? b.plan_found : b.success_given_plan);
            low = 100 * (panel == 0 ? b.plan_found_low : b.success_low);
            high = 100 * (panel == 0 ? b.plan_found_high : b.success_high);
          }
        series.values.push_back(value);
        series.low.push_back(low);
        series.high.push_back(high);
      }
      p.bars.push_back(series);
    }
  }
  return figure;
}

void write_figure4(const std::vector<Figure4Bar>& bars, const std::string& title, const std::string& subtitle,
                   const std::string& path) {
  figure4(bars, title, subtitle).write_png(path);
}

void write_figure4(const std::vector<SummaryRow>& rows, int round, const std::string& path) {
  std::vector<Figure4Bar> bars;
  for (const SummaryRow& r : rows)
    if (r.round == round)
      bars.push_back({r.task, r.planner, r.plan_found_rate, plot::kAuto, plot::kAuto, r.success_given_plan, plot::kAuto,
                      plot::kAuto});
  write_figure4(bars, "Planning with and without model preconditions, round " + std::to_string(round), "", path);
}

}  // namespace decant::planning
