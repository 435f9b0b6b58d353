// LoadSweepGrid and SweepPoints.
#include "apps/sweep_grid.h"

#include <cstdio>
#include <filesystem>

#include "common/input_error.h"
#include "common/yaml_reader.h"

namespace alight::apps {

namespace {
constexpr int kMaxPoints = 100000;
}

SweepGrid LoadSweepGrid(const std::string& path) {
  std::string text, why;
  if (!common::ReadYamlFile(path, &text, &why)) throw common::InputError(path + ": " + why);
  common::YamlReader r(path);
  const YAML::Node root = r.Parse(text);
  r.RequireMap(root, "", {"command", "args", "grid", "out"});
  SweepGrid g;
  g.source = path;
  const YAML::Node command = r.Required(root, "", "command");
  g.command = r.String(command, "command");
  if (g.command != "train" && g.command != "eval") r.Fail(command, "command", g.command, "must be train or eval");
  if (const YAML::Node args = root["args"]) {
    if (!args.IsSequence()) r.Fail(args, "args", common::Describe(args), "must be a list of arguments");
    for (size_t i = 0; i < args.size(); ++i) g.args.push_back(r.String(args[i], "args[" + std::to_string(i) + "]"));
  }
  const YAML::Node grid = r.Required(root, "", "grid");
  if (!grid.IsMap() || grid.size() == 0)
    r.Fail(grid, "grid", common::Describe(grid), "must map options to value lists");
  long long points = 1;
  for (const auto& kv : grid) {
    const std::string option = kv.first.as<std::string>();
    const std::string key = "grid." + option;
    if (option.rfind("--", 0) != 0) r.Fail(kv.first, key, option, "must be an option of alight " + g.command);
    if (option == "--out" || option == "--report")
      r.Fail(kv.first, key, option, "is set by the sweep (each point writes into out/point_NNN)");
    if (!kv.second.IsSequence() || kv.second.size() == 0)
      r.Fail(kv.second, key, common::Describe(kv.second), "must be a non-empty list of values");
    std::vector<std::string> values;
    for (size_t i = 0; i < kv.second.size(); ++i)
      values.push_back(r.String(kv.second[i], key + "[" + std::to_string(i) + "]"));
    points *= static_cast<long long>(values.size());
    if (points > kMaxPoints) r.Fail(kv.second, key, common::Describe(kv.second), "makes more than 100000 points");
    g.axes.emplace_back(option, std::move(values));
  }
  g.out = r.String(r.Required(root, "", "out"), "out");
  return g;
}

std::vector<SweepPoint> SweepPoints(const SweepGrid& g) {
  size_t count = 1;
  for (const auto& axis : g.axes) count *= axis.second.size();
  std::vector<SweepPoint> points(count);
  for (size_t p = 0; p < count; ++p) {
    SweepPoint& pt = points[p];
    pt.index = static_cast<int>(p);
    char name[32];
    std::snprintf(name, sizeof name, "point_%03zu", p);
    pt.dir = (std::filesystem::path(g.out) / name).string();
    pt.args.push_back(g.command);
    pt.args.insert(pt.args.end(), g.args.begin(), g.args.end());
    size_t rest = p;
    std::vector<std::string> values(g.axes.size());
    for (size_t a = g.axes.size(); a-- > 0;) {  // the last axis varies fastest
      const auto& [option, list] = g.axes[a];
      values[a] = list[rest % list.size()];
      rest /= list.size();
    }
    for (size_t a = 0; a < g.axes.size(); ++a) {
      const std::string& option = g.axes[a].first;
      const auto space = option.find(' ');
      if (space == std::string::npos) {
        pt.args.push_back(option);
        pt.args.push_back(values[a]);
      } else {  // "--set KEY": --set KEY=VALUE
        pt.args.push_back(option.substr(0, space));
        pt.args.push_back(option.substr(space + 1) + "=" + values[a]);
      }
    }
    pt.values = values;
    if (g.command == "train") {
      pt.args.insert(pt.args.end(), {"--out", pt.dir});
    } else {
      pt.args.insert(pt.args.end(), {"--report", (std::filesystem::path(pt.dir) / "report.json").string()});
    }
  }
  return points;
}

}  // namespace alight::apps
