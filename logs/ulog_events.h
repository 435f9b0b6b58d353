// PX4 events in a ULog: the libevents definitions PX4 embeds (`metadata_events`, xz-compressed JSON),
// the `event` topic decoded with them, and the log's messages listed as pyulog's ulog_messages lists them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "logs/ulog.h"

namespace alight::logs {

/// Event definitions (libevents' JSON, versions 1 and 2): each event's group, name, message and argument
/// types, and the enums the arguments use. Read-only once loaded.
class UlogEventDefinitions {
 public:
  /// Parses libevents JSON text; throws common::InputError ("SOURCE: events JSON: ...") when it is not.
  static UlogEventDefinitions FromJson(std::string_view json, const std::string& source);
  /// Decompresses xz data (liblzma) and parses the JSON in it; throws common::InputError.
  static UlogEventDefinitions FromXz(std::string_view xz, const std::string& source);
  /// The definitions a log embeds (multi-info `metadata_events`, first list, with a valid
  /// `metadata_events_sha256` info, as pyulog requires); nullopt when it has none. Throws
  /// common::InputError when the embedded data cannot be decompressed or parsed.
  static std::optional<UlogEventDefinitions> FromLog(const Ulog& log);

  /// Number of events defined.
  size_t size() const { return events_.size(); }
  /// The event's message with its arguments substituted (libevents' formatting: `{1}`, `{2:.1}`,
  /// units `m`, `m_v`, `m/s`, `m^2`, `C`, enum and bitfield names, `<param>`, `<a>`, `<profile>` for
  /// the "dev" profile, `\` escapes; trimmed), or nullopt when `id` is not defined.
  /// `group` (optional) receives the event's group ("default", "health", "arming_check", ...).
  std::optional<std::string> Format(std::uint32_t id, const std::uint8_t* args, size_t args_size,
                                    std::string* group = nullptr) const;

 private:
  struct Enum {
    int type = 0;  // index into the base types (uint8_t .. float)
    bool is_bitfield = false;
    std::vector<std::pair<std::uint64_t, std::string>> entries;  // value, description (JSON order)
  };
  struct Argument {
    int type = 0;         // base type index
    int enum_index = -1;  // into enums_, -1: a plain number
  };
  struct Event {
    std::uint32_t id = 0;  // component id << 24 | sub id
    std::string group, name, message;
    std::vector<Argument> arguments;
    bool valid = true;  // false when an argument's type is unknown (formatting fails)
  };

  std::string DisplayValue(const Argument& a, const std::uint8_t* p, int decimals) const;
  std::vector<Event> events_;  // sorted by id
  std::vector<Enum> enums_;
};

/// One decoded sample of the `event` topic.
struct UlogEvent {
  std::uint64_t timestamp = 0;  ///< [us]
  std::uint32_t id = 0;
  int log_level = 0;    ///< the internal level (log_levels >> 4): 0 emergency .. 7 debug, 8 protocol, 9 disabled
  std::string group;    ///< the definition's group ("" when unknown)
  std::string message;  ///< formatted, or "[Unknown event with ID N]"
};

/// The samples of topic `event` (multi id 0), decoded with `defs` (nullptr: every event unknown).
std::vector<UlogEvent> DecodeUlogEvents(const Ulog& log, const UlogEventDefinitions* defs);

/// One line of a log's message listing.
struct UlogMessage {
  std::uint64_t timestamp = 0;  ///< [us]
  std::string level;            ///< "EMERGENCY" .. "DEBUG" ("UNKNOWN" for a level byte out of range)
  std::string message;
  bool event = false;  ///< from the `event` topic rather than a logged string
};

/// The log's messages as pyulog's ulog_messages lists them: the untagged logged strings; for a PX4 log
/// (sys_name "PX4") also the events of log level below 8 in the "default" group (unknown ones as
/// "[Unknown event with ID N]"), strings ending in a tab dropped (PX4 logs their text as an event too),
/// all stably sorted by time with the events first. Events are decoded with the log's own definitions,
/// else with `fallback` (nullptr: none). Throws common::InputError when the embedded definitions are damaged.
std::vector<UlogMessage> UlogMessages(const Ulog& log, const UlogEventDefinitions* fallback = nullptr);

}  // namespace alight::logs
