// YamlReader: strict reads of YAML nodes that fail with "FILE:LINE: key.path (value) rule".
// Shared by every YAML format: vehicle, scenario and calibration config files.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

namespace alight::common {

/// [bytes] the largest YAML text read (scenario and vehicle files are a few KiB).
inline constexpr std::size_t kMaxYamlBytes = 1 << 20;
/// [nodes] the most nodes a YAML document may expand to, counting each use of an alias.
inline constexpr int kMaxYamlNodes = 50000;

/// Reads a YAML file of at most kMaxYamlBytes into *text; false with *why ("is not a regular file",
/// "is larger than 1 MiB") when it cannot, so the caller can name the key that led to it.
bool ReadYamlFile(const std::string& path, std::string* text, std::string* why);

class YamlReader {
 public:
  /// Where a key came from: "FILE:LINE", and for a value drawn from a distribution, what it was
  /// drawn from ("uniform [1, 2]"). Filled by the scenario sampler; paths as in messages.
  struct Origin {
    std::string where;
    std::string drawn_from;
  };

  /// `source` names the file in every message.
  explicit YamlReader(std::string source) : source_(std::move(source)) {}
  /// Messages name the origin of each path (its nearest parent's when absent) instead of `source`.
  YamlReader(std::string source, const std::map<std::string, Origin>* origins)
      : source_(std::move(source)), origins_(origins) {}

  /// Parses text; a syntax error becomes an InputError with the line yaml-cpp reports, and so does
  /// text over kMaxYamlBytes.
  YAML::Node Parse(const std::string& text) const;

  /// Throws common::InputError "SOURCE:LINE: path (value) rule" at the node's line.
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& path, const std::string& value,
                         const std::string& rule) const;
  /// The same at the line remembered for `path` (or its nearest parent), for checks after reading.
  [[noreturn]] void FailAt(const std::string& path, const std::string& value, const std::string& rule) const;

  /// Requires a mapping and rejects keys outside `allowed`.
  void RequireMap(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> allowed);
  /// The child `key` of a map, failing with "is required" if it is missing.
  YAML::Node Required(const YAML::Node& map, const std::string& path, const std::string& key);

  double Number(const YAML::Node& node, const std::string& path);
  int Integer(const YAML::Node& node, const std::string& path);
  std::string String(const YAML::Node& node, const std::string& path);
  Eigen::Vector3d Vector3(const YAML::Node& node, const std::string& path);

  /// Reads `map[key]` into `*value` if present (keeping the default otherwise).
  void OptionalNumber(const YAML::Node& map, const std::string& prefix, const std::string& key, double* value);

  const std::string& source() const { return source_; }

 private:
  static std::string Join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }
  void Remember(const std::string& path, const YAML::Node& node);
  // "FILE:LINE: path (value[, drawn from D]) rule" for a path, or "" when no origin is known.
  std::string FromOrigins(const std::string& path, const std::string& value, const std::string& rule) const;
  std::string source_;
  const std::map<std::string, Origin>* origins_ = nullptr;
  std::map<std::string, int> lines_;  // path -> 1-based line
};

/// A node's text for messages: the scalar, or a short description of a map/sequence.
std::string Describe(const YAML::Node& node);

}  // namespace alight::common
