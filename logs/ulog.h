// PX4 ULog reader (format versions 0 and 1): definitions, topics with their raw samples, info,
// parameters, logged strings, dropouts. Frames stay PX4's (NED/FRD); ulog_flight_data.h converts.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace alight::logs {

/// A ULog scalar type.
enum class UlogType : std::uint8_t {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat,
  kDouble,
  kBool,
  kChar
};

/// Size in bytes of one value of `type`.
int UlogTypeSize(UlogType type);
/// The ULog name of `type` ("uint64_t", "float", ...).
const char* UlogTypeName(UlogType type);

/// One flattened scalar field of a topic: nested types and arrays expanded, named as pyulog names
/// them ("accelerometer_m_s2[0]", "esc[2].esc_rpm").
struct UlogField {
  std::string name;
  UlogType type = UlogType::kUint8;
  std::uint32_t offset = 0;  ///< [bytes] from the start of a sample
};

/// One subscription (topic name, multi instance) and all its samples. The samples stay where they are
/// in the file's bytes (shared with the Ulog): a topic records where each one starts.
struct UlogTopic {
  std::string name;
  int multi_id = 0;
  int msg_id = 0;
  std::vector<UlogField> fields;  ///< flattened, trailing `_padding` fields removed
  std::uint32_t sample_size = 0;  ///< [bytes] of one sample (sum of the field sizes)
  std::uint32_t padded_size = 0;  ///< [bytes] with the trailing padding (the largest sample accepted)
  int timestamp_field = -1;       ///< index in fields of the top-level `timestamp`, -1 when absent
  std::vector<size_t> offsets;    ///< [bytes] where each sample starts in `bytes`
  std::shared_ptr<const std::vector<std::uint8_t>> bytes;  ///< the whole file

  /// Number of samples.
  size_t size() const { return offsets.size(); }
  /// The sample_size bytes of sample `i`.
  const std::uint8_t* Sample(size_t i) const { return bytes->data() + offsets[i]; }
  /// The field named `name`, or nullptr.
  const UlogField* Find(std::string_view name) const;
  /// Sample `i` of `field` converted to double (bool/char as 0/1 or the code).
  double Value(size_t i, const UlogField& field) const;
  /// Every sample of the field named `name` as double; throws std::out_of_range naming topic and field.
  std::vector<double> Values(std::string_view name) const;
  /// [us] the `timestamp` of every sample (empty when the topic has none).
  std::vector<std::uint64_t> Timestamps() const;
};

/// An info ('I'), multi-info ('M') or parameter ('P', 'Q') value: its ULog type and raw bytes.
struct UlogValue {
  std::string type;   ///< as declared: "char[12]", "int32_t", "float", "uint8_t[1169]", ...
  std::string bytes;  ///< the raw value bytes (little endian for numbers)

  /// True for char[N] (a string).
  bool IsString() const;
  /// True for a scalar number type (int*_t, uint*_t, float, double, bool, char).
  bool IsNumber() const;
  /// The number (NaN when not a number or the size does not match the type).
  double AsDouble() const;
  /// The integer value of an integer type (0 when not one).
  std::int64_t AsInt() const;
};

/// A logged string ('L'; with `tag` for a tagged string 'C').
struct UlogLogged {
  int level = 0;                ///< the logged level byte: '0' (emergency) .. '7' (debug)
  std::uint64_t timestamp = 0;  ///< [us]
  std::string message;
  std::optional<int> tag;  ///< set for tagged strings ('C')
};

/// A dropout ('O'): data lost by the logger.
struct UlogDropout {
  std::uint64_t timestamp = 0;  ///< [us] the last data timestamp before it
  int duration_ms = 0;          ///< [ms]
};

/// A parameter change in the data section ('P' after the definitions).
struct UlogParameterChange {
  std::uint64_t timestamp = 0;  ///< [us] the last data timestamp before it
  std::string name;
  UlogValue value;
};

/// A default parameter ('Q').
struct UlogDefaultParameter {
  std::string name;
  int default_types = 0;  ///< bit 0: system default, bit 1: current setup default
  UlogValue value;
};

/// A whole ULog file. Topics keep the order of their first subscription.
struct Ulog {
  std::string source;                 ///< the file name (for messages)
  int version = 0;                    ///< header version byte (0 or 1 known)
  std::uint64_t start_timestamp = 0;  ///< [us] header timestamp
  std::uint64_t last_timestamp = 0;   ///< [us] the largest data timestamp seen (start when none)
  std::uint8_t compat_flags[8] = {};
  std::uint8_t incompat_flags[8] = {};
  std::vector<std::uint64_t> appended_offsets;         ///< [bytes] DATA_APPENDED offsets (non-zero ones)
  std::map<std::string, UlogValue, std::less<>> info;  ///< 'I', key without the type
  std::map<std::string, std::vector<std::vector<UlogValue>>, std::less<>>
      info_multiple;                                         ///< 'M': lists of continued parts
  std::map<std::string, UlogValue, std::less<>> parameters;  ///< initial 'P'
  std::vector<UlogParameterChange> parameter_changes;        ///< 'P' in the data section
  std::vector<UlogDefaultParameter> default_parameters;      ///< 'Q'
  std::vector<UlogTopic> topics;
  std::vector<UlogLogged> logged;  ///< 'L' and 'C', in file order
  std::vector<UlogDropout> dropouts;
  int sync_count = 0;                 ///< 'S' messages
  bool corrupt = false;               ///< some message was skipped as corrupt
  bool truncated = false;             ///< the file ends inside a message
  std::vector<std::string> warnings;  ///< one line each: what was skipped or tolerated, with its offset

  /// The topic with this name and multi id, or nullptr.
  const UlogTopic* Find(std::string_view name, int multi_id = 0) const;
  /// The initial value of parameter `name`, if logged.
  std::optional<double> Parameter(std::string_view name) const;
  /// Info value `key` as a string (char[N]) or a number printed as an integer/decimal; "" when absent.
  std::string InfoString(std::string_view key) const;
};

/// Parses ULog bytes (kept, shared by the topics). `source` names the file in messages. Throws common::InputError
/// ("SOURCE: byte N: what (value) rule") for what cannot be a ULog: short header, bad magic, unknown
/// incompatible flag bits, malformed format definitions or subscriptions, impossible sizes. Damaged
/// or truncated messages after the definitions are skipped with a warning.
Ulog ParseUlog(std::vector<std::uint8_t> bytes, const std::string& source);
/// The same from a copy of `size` bytes at `data`.
Ulog ParseUlog(const std::uint8_t* data, size_t size, const std::string& source);
/// Reads and parses a ULog file; throws common::InputError when it cannot be read or parsed.
Ulog ReadUlogFile(const std::string& path);
/// Reads a whole file into memory; throws common::InputError naming the path when it cannot.
std::vector<std::uint8_t> ReadFileBytes(const std::string& path);

}  // namespace alight::logs
