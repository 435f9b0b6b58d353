// Strict YAML field reads with file:line messages.
#include "common/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "common/csv.h"
#include "common/input_error.h"

namespace alight::common {

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  return "a map";
}

bool ReadYamlFile(const std::string& path, std::string* text, std::string* why) {
  namespace fs = std::filesystem;
  // Only regular files: a device or FIFO (/dev/zero, /dev/stdin) would never end.
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    *why = fs::exists(path, ec) ? "is not a regular file" : "does not exist";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *why = "cannot be opened";
    return false;
  }
  // Read one byte past the limit rather than trusting the size a special file reports.
  text->assign(kMaxYamlBytes + 1, '\0');
  in.read(text->data(), static_cast<std::streamsize>(text->size()));
  text->resize(static_cast<std::size_t>(in.gcount()));
  if (text->size() > kMaxYamlBytes) {
    *why = "is larger than 1 MiB";
    return false;
  }
  if (in.bad()) {
    *why = "cannot be read";
    return false;
  }
  return true;
}

YAML::Node YamlReader::Parse(const std::string& text) const {
  if (text.size() > kMaxYamlBytes)
    throw common::InputError(source_ + ": document (" + std::to_string(text.size()) + " bytes) is larger than 1 MiB");
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const std::string where = e.mark.is_null() ? source_ : source_ + ":" + std::to_string(e.mark.line + 1);
    throw common::InputError(where + ": YAML syntax error: " + e.msg);
  }
}

std::string YamlReader::FromOrigins(const std::string& path, const std::string& value, const std::string& rule) const {
  if (origins_ == nullptr) return "";
  std::string p = path;
  while (!p.empty()) {
    if (auto it = origins_->find(p); it != origins_->end()) {
      const Origin& o = it->second;
      const bool exact = p == path && !o.drawn_from.empty();
      return o.where + ": " + path + " (" + value + (exact ? ", drawn from " + o.drawn_from : "") + ") " + rule;
    }
    const size_t cut = p.find_last_of(".[");
    p = cut == std::string::npos ? "" : p.substr(0, cut);
  }
  if (auto it = origins_->find(""); it != origins_->end())
    return it->second.where + ": " + path + " (" + value + ") " + rule;
  return "";
}

void YamlReader::Fail(const YAML::Node& at, const std::string& path, const std::string& value,
                      const std::string& rule) const {
  if (std::string m = FromOrigins(path, value, rule); !m.empty()) throw common::InputError(m);
  const int line = at.IsDefined() ? at.Mark().line + 1 : 0;
  const std::string where = line > 0 ? source_ + ":" + std::to_string(line) : source_;
  throw common::InputError(where + ": " + path + " (" + value + ") " + rule);
}

void YamlReader::FailAt(const std::string& path, const std::string& value, const std::string& rule) const {
  if (std::string m = FromOrigins(path, value, rule); !m.empty()) throw common::InputError(m);
  // Walk up "a.b[2].c" until a remembered path is found.
  std::string p = path;
  int line = 0;
  while (!p.empty()) {
    if (auto it = lines_.find(p); it != lines_.end()) {
      line = it->second;
      break;
    }
    const size_t cut = p.find_last_of(".[");
    p = cut == std::string::npos ? "" : p.substr(0, cut);
  }
  const std::string where = line > 0 ? source_ + ":" + std::to_string(line) : source_;
  throw common::InputError(where + ": " + path + " (" + value + ") " + rule);
}

void YamlReader::Remember(const std::string& path, const YAML::Node& node) {
  if (node.IsDefined() && node.Mark().line >= 0) lines_[path] = node.Mark().line + 1;
}

void YamlReader::RequireMap(const YAML::Node& node, const std::string& path,
                            std::initializer_list<const char*> allowed) {
  const std::string name = path.empty() ? "document" : path;
  if (!node.IsMap()) Fail(node, name, Describe(node), "must be a map of keys");
  Remember(path, node);
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      Fail(kv.first, Join(path, key), Describe(kv.second), "is not a known key (known: " + list + ")");
    }
  }
}

YAML::Node YamlReader::Required(const YAML::Node& map, const std::string& path, const std::string& key) {
  YAML::Node n = map[key];
  if (!n.IsDefined()) Fail(map, Join(path, key), "missing", "is required");
  Remember(Join(path, key), n);
  return n;
}

double YamlReader::Number(const YAML::Node& node, const std::string& path) {
  Remember(path, node);
  double v = 0.0;
  if (!node.IsScalar() || !common::ParseDouble(node.Scalar(), &v) || !std::isfinite(v))
    Fail(node, path, Describe(node), "must be a finite number");
  return v;
}

int YamlReader::Integer(const YAML::Node& node, const std::string& path) {
  const double v = Number(node, path);
  if (v != std::floor(v) || std::abs(v) > 1e9) Fail(node, path, Describe(node), "must be an integer");
  return static_cast<int>(v);
}

std::string YamlReader::String(const YAML::Node& node, const std::string& path) {
  Remember(path, node);
  if (!node.IsScalar()) Fail(node, path, Describe(node), "must be a string");
  return node.Scalar();
}

Eigen::Vector3d YamlReader::Vector3(const YAML::Node& node, const std::string& path) {
  Remember(path, node);
  if (!node.IsSequence() || node.size() != 3) Fail(node, path, Describe(node), "must be a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = Number(node[i], path + "[" + std::to_string(i) + "]");
  return v;
}

void YamlReader::OptionalNumber(const YAML::Node& map, const std::string& prefix, const std::string& key,
                                double* value) {
  if (YAML::Node n = map[key]; n.IsDefined()) *value = Number(n, Join(prefix, key));
}

}  // namespace alight::common
