// Spec loading (extends, merge, origins), distribution checks and sampling.
#include "scenarios/scenario_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>
#include <set>

#include "common/csv.h"
#include "common/input_error.h"
#include "common/seeds.h"
#include "engine/flight_log.h"

namespace alight::scenarios {
namespace {

namespace fs = std::filesystem;
constexpr int kMaxExtendsDepth = 16;
constexpr int kMaxNesting = 64;
constexpr size_t kMaxChoiceOptions = 256;

std::string Child(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string Index(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string Where(const std::string& file, const YAML::Node& n) {
  return n.Mark().line >= 0 ? file + ":" + std::to_string(n.Mark().line + 1) : file;
}

// Records FILE:LINE for every path of a tree. Aliases make shared (even cyclic) nodes, so depth and
// the number of nodes visited are both capped: a tree that expands past them is rejected.
void RecordOrigins(const YAML::Node& n, const std::string& path, const std::string& file,
                   std::map<std::string, common::YamlReader::Origin>* out, int depth = 0, int* visited = nullptr) {
  int count = 0;
  if (visited == nullptr) visited = &count;
  const std::string name = path.empty() ? "document" : path;
  if (depth > kMaxNesting)
    throw common::InputError(Where(file, n) + ": " + name + " (nested deeper than 64) is too deep");
  if (++*visited > common::kMaxYamlNodes)
    throw common::InputError(Where(file, n) + ": " + name + " (more than " + std::to_string(common::kMaxYamlNodes) +
                             " nodes, aliases expanded) is too large");
  (*out)[path] = {Where(file, n), ""};
  if (n.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        throw common::InputError(Where(file, kv.first) + ": " + name + " (a non-scalar key) keys must be plain names");
      // yaml-cpp keeps both of a repeated key, and readers would see one or the other.
      const std::string child = Child(path, kv.first.Scalar());
      if (!keys.insert(kv.first.Scalar()).second)
        throw common::InputError(Where(file, kv.first) + ": " + child + " (" + common::Describe(kv.second) +
                                 ") is given twice");
      RecordOrigins(kv.second, child, file, out, depth + 1, visited);
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) RecordOrigins(n[i], Index(path, i), file, out, depth + 1, visited);
  }
}

// The base's keys that an extending file's map at `path` makes void. A scenario gives one of several
// alternatives (a field of view or intrinsics; one marker or a layout; a carrier type and its blocks),
// and a file that gives another over its parent's means to switch, not to give both
// (docs/scenario-format.md, "Extends").
std::vector<std::string> Superseded(const std::string& path, const YAML::Node& base, const YAML::Node& over) {
  const std::string own = path.substr(path.rfind('.') + 1);
  std::vector<std::string> drop;
  if (path == "camera") {
    if (over["intrinsics"]) drop.push_back("fov_deg");
    if (over["fov_deg"]) drop.push_back("intrinsics");
  } else if (own == "pad") {
    if (over["marker"]) drop = {"dictionary", "markers"};
    if (over["markers"]) drop.push_back("marker");  // a dictionary alone stays ambiguous: refused
  } else if (path == "carrier") {
    const YAML::Node was = base["type"], now = over["type"];
    if (was && now && was.IsScalar() && now.IsScalar() && was.Scalar() != now.Scalar())
      drop = {"deck", "position", "yaw_deg", "velocity", "truck", "boat"};  // the pad stays
  }
  return drop;
}

// Deep merge: maps merge key by key, anything else in `over` replaces `base`, and `over`'s choice of an
// alternative drops the base's others (Superseded). `gone` collects the base's paths that were
// replaced or dropped, so that their origins can go too.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over, const std::string& path,
                 std::vector<std::string>* gone) {
  if (!base.IsMap() || !over.IsMap() || IsDistribution(over)) {
    if (base.IsMap() || base.IsSequence()) gone->push_back(path);
    return YAML::Clone(over);
  }
  const std::vector<std::string> drop = Superseded(path, base, over);
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : base) {
    const std::string key = kv.first.Scalar();
    if (std::find(drop.begin(), drop.end(), key) != drop.end())
      gone->push_back(Child(path, key));
    else
      out[key] = YAML::Clone(kv.second);
  }
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    const bool superseded = std::find(drop.begin(), drop.end(), key) != drop.end();
    // A superseded key the file gives anew replaces the base's whole (the base loop dropped it).
    out[key] = base[key] && !superseded ? Merge(base[key], kv.second, Child(path, key), gone) : YAML::Clone(kv.second);
  }
  return out;
}

struct Loaded {
  YAML::Node tree;
  std::map<std::string, common::YamlReader::Origin> origins;
};

Loaded LoadWithExtends(const std::string& text, const std::string& source, const std::string& base_dir,
                       std::set<std::string>* chain) {
  common::YamlReader reader(source);
  YAML::Node doc = reader.Parse(text);
  if (!doc.IsDefined() || doc.IsNull()) throw common::InputError(source + ": the scenario file is empty");
  if (!doc.IsMap()) reader.Fail(doc, "document", common::Describe(doc), "must be a map of keys");
  Loaded mine;
  RecordOrigins(doc, "", source, &mine.origins);
  const YAML::Node ext = doc["extends"];
  if (!ext) {
    mine.tree = doc;
    return mine;
  }
  if (!ext.IsScalar()) reader.Fail(ext, "extends", common::Describe(ext), "must be a file name");
  const fs::path parent_path = fs::path(base_dir) / ext.Scalar();
  const std::string parent = parent_path.lexically_normal().string();
  if (chain->count(parent) || chain->size() >= kMaxExtendsDepth)
    reader.Fail(ext, "extends", ext.Scalar(), "makes a cycle of extends (or more than 16 levels)");
  std::string text_of_parent, why;
  if (!common::ReadYamlFile(parent, &text_of_parent, &why))
    reader.Fail(ext, "extends", ext.Scalar(), "cannot be opened (" + parent + " " + why + ")");
  chain->insert(parent);
  Loaded base = LoadWithExtends(text_of_parent, parent, parent_path.parent_path().string(), chain);
  YAML::Node child = YAML::Clone(doc);
  child.remove("extends");
  Loaded merged;
  std::vector<std::string> gone;
  merged.tree = Merge(base.tree, child, "", &gone);
  // Origins: the base's, less those of what was replaced or dropped, then this file's on top.
  merged.origins = base.origins;
  for (const std::string& g : gone)
    for (auto it = merged.origins.lower_bound(g); it != merged.origins.end() && it->first.rfind(g, 0) == 0;)
      it = (it->first.size() == g.size() || it->first[g.size()] == '.' || it->first[g.size()] == '[')
               ? merged.origins.erase(it)
               : std::next(it);
  for (const auto& [path, origin] : mine.origins)
    if (path != "extends" && path.rfind("extends.", 0) != 0) merged.origins[path] = origin;
  return merged;
}

std::string Text(double v) {
  std::string s;
  engine::AppendNumber(&s, v);
  return s;
}

// Reads the two numbers of a distribution's range.
std::pair<double, double> Pair(const YAML::Node& n, const std::string& what, const std::string& where,
                               const std::string& path) {
  double a = 0, b = 0;
  if (!n.IsSequence() || n.size() != 2 || !n[0].IsScalar() || !n[1].IsScalar() ||
      !common::ParseDouble(n[0].Scalar(), &a) || !common::ParseDouble(n[1].Scalar(), &b) || !std::isfinite(a) ||
      !std::isfinite(b))
    throw common::InputError(where + ": " + path + " (" + common::Describe(n) + ") " + what +
                             " needs [a, b] of two finite numbers");
  return {a, b};
}

class Sampler {
 public:
  Sampler(const ScenarioSpec& spec, std::uint64_t seed, std::uint64_t episode, SampleMode mode, int pick,
          double difficulty)
      : spec_(spec),
        rng_(common::StreamSeed(seed, episode, common::Stream::kSample)),
        mode_(mode),
        pick_(pick),
        difficulty_(std::clamp(difficulty, 0.0, 1.0)) {}

  YAML::Node Draw(const YAML::Node& n, const std::string& path, ConcreteScenario* out, int depth = 0) {
    if (depth > kMaxNesting) throw common::InputError(WhereOf(path) + ": " + path + " is nested too deeply");
    if (IsDistribution(n)) {
      std::string from;
      YAML::Node v = DrawDistribution(n, path, &from);
      // A choice may yield a map or list that holds further distributions.
      YAML::Node drawn = Draw(v, path, out, depth + 1);
      if (!(drawn.IsMap() || drawn.IsSequence())) out->origins[path] = {WhereOf(path), from};
      return drawn;
    }
    if (n.IsMap()) {
      YAML::Node m(YAML::NodeType::Map);
      for (const auto& kv : n) m[kv.first.Scalar()] = Draw(kv.second, Child(path, kv.first.Scalar()), out, depth + 1);
      return m;
    }
    if (n.IsSequence()) {
      YAML::Node s(YAML::NodeType::Sequence);
      bool scalars = true;
      for (size_t i = 0; i < n.size(); ++i) {
        YAML::Node e = Draw(n[i], Index(path, i), out, depth + 1);
        scalars = scalars && e.IsScalar();
        s.push_back(e);
      }
      if (scalars) s.SetStyle(YAML::EmitterStyle::Flow);
      return s;
    }
    return YAML::Clone(n);
  }

 private:
  std::string WhereOf(const std::string& path) const {
    std::string p = path;
    while (true) {
      if (auto it = spec_.origins.find(p); it != spec_.origins.end()) return it->second.where;
      if (p.empty()) return spec_.source;
      const size_t cut = p.find_last_of(".[");
      p = cut == std::string::npos ? "" : p.substr(0, cut);
    }
  }

  YAML::Node DrawDistribution(const YAML::Node& n, const std::string& path, std::string* from) {
    const std::string where = WhereOf(path);
    auto fail = [&](const std::string& value, const std::string& rule) {
      throw common::InputError(where + ": " + path + " (" + value + ") " + rule);
    };
    std::string kind;
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      if (k == "uniform" || k == "normal" || k == "log_uniform" || k == "choice") {
        if (!kind.empty()) fail(kind + " and " + k, "a distribution has one kind");
        kind = k;
      }
    }
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      const bool ok =
          k == kind || k == "easy" || (kind == "normal" && k == "clip") || (kind == "choice" && k == "weights");
      if (!ok)
        fail(k, "is not a key of a " + kind + " distribution" +
                    (kind == "normal"   ? " (known: normal, clip, easy)"
                     : kind == "choice" ? " (known: choice, weights, easy)"
                                        : " (known: " + kind + ", easy)"));
    }
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    if (kind == "uniform" || kind == "log_uniform") {
      auto [a, b] = Pair(n[kind], kind, where, path);
      *from = kind + " [" + Text(a) + ", " + Text(b) + "]";
      if (!(a < b)) fail(*from, "needs low < high");
      if (!std::isfinite(b - a)) fail(*from, "needs high - low to be a finite number");
      if (kind == "log_uniform" && !(a > 0)) fail(*from, "needs 0 < low");
      if (n["easy"]) {
        // The curriculum's start: [a0, b0] at difficulty 0, widening linearly to [a, b] at 1.
        const auto [a0, b0] = Pair(n["easy"], "easy", where, path + ".easy");
        if (!(a0 <= b0)) fail("easy [" + Text(a0) + ", " + Text(b0) + "]", "needs low <= high");
        if (kind == "log_uniform" && !(a0 > 0)) fail("easy [" + Text(a0) + ", " + Text(b0) + "]", "needs 0 < low");
        if (difficulty_ < 1.0 && mode_ == SampleMode::kRandom) {
          a = a0 + difficulty_ * (a - a0);
          b = b0 + difficulty_ * (b - b0);
          *from += " at difficulty " + Text(difficulty_);
        }
      }
      const double u = mode_ == SampleMode::kLow    ? 0.0
                       : mode_ == SampleMode::kHigh ? 1.0
                       : mode_ == SampleMode::kPick ? 0.5
                                                    : unit(rng_);
      const double v = kind == "uniform" ? a + (b - a) * u : std::exp(std::log(a) + (std::log(b) - std::log(a)) * u);
      return YAML::Node(Text(std::clamp(v, std::min(a, b), std::max(a, b))));
    }
    if (kind == "normal") {
      auto [mean, sd] = Pair(n["normal"], "normal", where, path);
      *from = "normal [" + Text(mean) + ", " + Text(sd) + "]";
      if (!(sd > 0)) fail(*from, "needs std > 0");
      if (n["easy"]) {
        // The curriculum's start: [mean0, std0] at difficulty 0, moving linearly to [mean, std] at 1.
        const auto [m0, sd0] = Pair(n["easy"], "easy", where, path + ".easy");
        if (!(sd0 >= 0)) fail("easy [" + Text(m0) + ", " + Text(sd0) + "]", "needs std >= 0");
        if (difficulty_ < 1.0 && mode_ == SampleMode::kRandom) {
          mean = m0 + difficulty_ * (mean - m0);
          sd = sd0 + difficulty_ * (sd - sd0);
          *from += " at difficulty " + Text(difficulty_);
        }
      }
      double lo = -INFINITY, hi = INFINITY;
      if (n["clip"]) {
        std::tie(lo, hi) = Pair(n["clip"], "clip", where, path);
        *from += " clip [" + Text(lo) + ", " + Text(hi) + "]";
        if (!(lo < hi)) fail(*from, "needs clip low < high");
      }
      double v = mean;
      if (mode_ == SampleMode::kLow) v = std::isfinite(lo) ? lo : mean - 3 * sd;
      if (mode_ == SampleMode::kHigh) v = std::isfinite(hi) ? hi : mean + 3 * sd;
      if (mode_ == SampleMode::kRandom) v = mean + sd * std::normal_distribution<double>(0.0, 1.0)(rng_);
      return YAML::Node(Text(std::clamp(v, lo, hi)));
    }
    // choice
    const YAML::Node options = n["choice"];
    // `check` parses the scenario once per option, so their number is bounded.
    if (!options.IsSequence() || options.size() == 0)
      fail(common::Describe(options), "choice needs a non-empty list of options");
    if (options.size() > kMaxChoiceOptions)
      fail(common::Describe(options), "choice has more than " + std::to_string(kMaxChoiceOptions) + " options");
    std::vector<double> weights(options.size(), 1.0);
    if (const YAML::Node w = n["weights"]) {
      if (!w.IsSequence() || w.size() != options.size())
        fail(common::Describe(w), "weights needs one number per option (" + std::to_string(options.size()) + ")");
      double total = 0;
      for (size_t i = 0; i < w.size(); ++i) {
        if (!w[i].IsScalar() || !common::ParseDouble(w[i].Scalar(), &weights[i]) || !(weights[i] >= 0) ||
            !std::isfinite(weights[i]))
          fail(common::Describe(w[i]), "weights must be finite numbers >= 0");
        total += weights[i];
      }
      if (!(total > 0)) fail("all 0", "weights need a positive sum");
      if (!std::isfinite(total)) fail(common::Describe(w), "weights need a finite sum");
    }
    *from = "choice of " + std::to_string(options.size());
    if (const YAML::Node e = n["easy"]) {
      // The curriculum's start: only the first `easy` options at difficulty 0; one more joins at each
      // equal step of difficulty, all of them at 1.
      double k = 0;
      if (!e.IsScalar() || !common::ParseDouble(e.Scalar(), &k) || k != std::floor(k) || k < 1 ||
          k > static_cast<double>(options.size()))
        fail(common::Describe(e),
             "easy needs a whole number of options in [1, " + std::to_string(options.size()) + "]");
      if (!(std::accumulate(weights.begin(), weights.begin() + static_cast<std::ptrdiff_t>(k), 0.0) > 0))
        fail(common::Describe(e), "easy needs a positive weight among its first options");
      if (difficulty_ < 1.0 && mode_ == SampleMode::kRandom) {
        const double extra = std::floor(difficulty_ * (static_cast<double>(options.size()) - k) + 1e-9);
        const size_t eligible = static_cast<size_t>(k + extra);
        for (size_t j = eligible; j < weights.size(); ++j) weights[j] = 0.0;
        *from += " (the first " + std::to_string(eligible) + " at difficulty " + Text(difficulty_) + ")";
      }
    }
    size_t i = 0;
    if (mode_ == SampleMode::kHigh) i = options.size() - 1;
    if (mode_ == SampleMode::kPick) i = static_cast<size_t>(pick_) % options.size();
    if (mode_ == SampleMode::kRandom) i = std::discrete_distribution<size_t>(weights.begin(), weights.end())(rng_);
    return options[i];
  }

  const ScenarioSpec& spec_;
  std::mt19937_64 rng_;
  SampleMode mode_;
  int pick_;
  double difficulty_;
};

}  // namespace

bool IsDistribution(const YAML::Node& n) {
  if (!n.IsMap()) return false;
  for (const char* k : {"uniform", "normal", "log_uniform", "choice"})
    if (n[k]) return true;
  return false;
}

ScenarioSpec ParseScenarioSpec(const std::string& text, const std::string& source, const std::string& base_dir) {
  std::set<std::string> chain = {fs::path(source).lexically_normal().string()};
  Loaded loaded = LoadWithExtends(text, source, base_dir, &chain);
  ScenarioSpec spec;
  spec.source = source;
  spec.tree = loaded.tree;
  spec.origins = std::move(loaded.origins);
  if (const YAML::Node s = spec.tree["seed"]) {
    double v = -1;
    if (!s.IsScalar() || !common::ParseDouble(s.Scalar(), &v) || v < 0 || v != std::floor(v) || v > 9.0e15)
      throw common::InputError(spec.origins["seed"].where + ": seed (" + common::Describe(s) +
                               ") must be an integer in [0, 9e15]");
    spec.seed = static_cast<std::uint64_t>(v);
  }
  return spec;
}

ScenarioSpec LoadScenarioSpec(const std::string& path) {
  std::string text, why;
  if (!common::ReadYamlFile(path, &text, &why))
    throw common::InputError(path + ": cannot open the scenario file (it " + why + ")");
  return ParseScenarioSpec(text, path, fs::path(path).parent_path().string());
}

ConcreteScenario Sample(const ScenarioSpec& spec, std::uint64_t seed, std::uint64_t episode, SampleMode mode, int pick,
                        double difficulty) {
  ConcreteScenario c;
  c.source = spec.source;
  c.seed = seed;
  c.episode = episode;
  c.origins = spec.origins;
  Sampler sampler(spec, seed, episode, mode, pick, difficulty);
  c.tree = sampler.Draw(spec.tree, "", &c);
  return c;
}

namespace {

// What `e << node` does, except that a scalar holding a carriage return is double-quoted: yaml-cpp
// writes it plain, and a plain "\r" reads back as a line break (the text would not round-trip).
void EmitNode(YAML::Emitter& e, const YAML::Node& n) {
  if (const std::string& tag = n.Tag(); !tag.empty() && tag != "?" && tag != "!") e << YAML::VerbatimTag(tag);
  if (n.IsMap() || n.IsSequence()) {
    if (n.Style() == YAML::EmitterStyle::Flow) e << YAML::Flow;
    e << (n.IsMap() ? YAML::BeginMap : YAML::BeginSeq);
    if (n.IsMap()) {
      for (const auto& kv : n) {
        e << YAML::Key;
        EmitNode(e, kv.first);
        e << YAML::Value;
        EmitNode(e, kv.second);
      }
    } else {
      for (const auto& item : n) EmitNode(e, item);
    }
    e << (n.IsMap() ? YAML::EndMap : YAML::EndSeq);
  } else if (n.IsScalar()) {
    if (n.Scalar().find('\r') != std::string::npos) e << YAML::DoubleQuoted;
    e << n.Scalar();
  } else {
    e << YAML::Null;
  }
}

}  // namespace

std::string EmitConcrete(const ConcreteScenario& c) {
  YAML::Node out = YAML::Clone(c.tree);
  out["seed"] = std::to_string(c.seed);
  out["episode"] = std::to_string(c.episode);
  YAML::Emitter e;
  EmitNode(e, out);
  return std::string("# Concrete scenario drawn from ") + c.source + " (seed " + std::to_string(c.seed) + ", episode " +
         std::to_string(c.episode) + "); `alight` loads it as it is.\n" + e.c_str() + "\n";
}

}  // namespace alight::scenarios
