// PX4 ULog reader tests: the shared samples against pyulog's printed output, damaged files, crafted
// headers; the conversion to FlightData (frames); `alight log info`; fuzz regressions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "common/input_error.h"
#include "logs/log_info.h"
#include "logs/ulog.h"
#include "logs/ulog_bench.h"
#include "logs/ulog_events.h"
#include "logs/ulog_flight_data.h"

namespace c = alight::logs;
namespace fs = std::filesystem;

namespace {

const std::string kDir = std::string(ALIGHT_SHARED_DATA_DIR) + "/px4-ulog";
const char* const kSamples[] = {"sample", "sample_appended_multiple", "sample_log_small",
                                "sample_logging_tagged_and_default_params", "sample_px4_events"};

bool HaveData() { return fs::exists(kDir + "/sample.ulg"); }
#define REQUIRE_SHARED_DATA()                                                \
  if (!HaveData()) {                                                         \
    WARN("shared data " << kDir << " is absent: ULog sample tests skipped"); \
    return;                                                                  \
  }

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<std::uint8_t> Bytes(const std::string& path) { return c::ReadFileBytes(path); }

std::string Hms(double seconds) {
  long s = static_cast<long>(seconds);
  char b[64];
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return b;
}

// Python's repr() of a str (ASCII escapes; other bytes pass through as UTF-8).
std::string PyRepr(const std::string& s) {
  const bool dq = s.find('\'') != std::string::npos && s.find('"') == std::string::npos;
  const char q = dq ? '"' : '\'';
  std::string out(1, q);
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == q || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n')
      out += "\\n";
    else if (ch == '\r')
      out += "\\r";
    else if (ch == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", u);
      out += b;
    } else
      out += ch;
  }
  return out + q;
}

std::string PyStr(const c::UlogValue& v) {
  if (v.IsString()) return v.bytes;
  if (v.type == "float" || v.type == "double") {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v.AsDouble());
    return b;
  }
  return std::to_string(v.AsInt());
}

// pyulog's ulog_info output.
std::vector<std::string> PyulogInfo(const c::Ulog& u, bool verbose) {
  std::vector<std::string> out;
  char b[512];
  if (u.corrupt) out.push_back("Warning: file has data corruption(s)");
  out.push_back("Logging start time: " + Hms(u.start_timestamp / 1e6) +
                ", duration: " + Hms((u.last_timestamp - u.start_timestamp) / 1e6));
  if (u.dropouts.empty()) {
    out.push_back("No Dropouts");
  } else {
    long sum = 0, max = 0;
    for (const auto& d : u.dropouts) {
      sum += d.duration_ms;
      max = std::max<long>(max, d.duration_ms);
    }
    std::snprintf(b, sizeof b, "Dropouts: count: %zu, total duration: %.1f s, max: %ld ms, mean: %ld ms",
                  u.dropouts.size(), sum / 1000.0, max,
                  static_cast<long>(sum / static_cast<double>(u.dropouts.size())));
    out.push_back(b);
  }
  out.push_back("Info Messages:");
  for (const auto& [k, v] : u.info)
    if (k.rfind("perf_", 0) != 0 || verbose) out.push_back(" " + k + ": " + PyStr(v));
  if (!u.info_multiple.empty()) {
    if (verbose) {
      out.push_back("Info Multiple Messages:");
      for (const auto& [k, lists] : u.info_multiple) {
        std::string s = " " + k + ": [";
        for (size_t i = 0; i < lists.size(); ++i) {
          s += i ? ", [" : "[";
          for (size_t j = 0; j < lists[i].size(); ++j) s += (j ? ", " : "") + PyRepr(lists[i][j].bytes);
          s += "]";
        }
        // A value with line breaks prints them escaped, so the whole entry is one line.
        out.push_back(s + "]");
      }
    } else {
      std::string s = "Info Multiple Messages: ";
      bool first = true;
      for (const auto& [k, lists] : u.info_multiple) {
        s += (first ? "[" : ", [") + k + ": " + std::to_string(lists.size()) + "]";
        first = false;
      }
      out.push_back(s);
    }
  }
  out.push_back("");
  std::snprintf(b, sizeof b, "%-41s %s, %s", "Name (multi id, message size in bytes)", "number of data points",
                "total bytes");
  out.push_back(b);
  std::vector<const c::UlogTopic*> topics;
  for (const auto& t : u.topics)
    if (t.size() > 0) topics.push_back(&t);
  std::stable_sort(topics.begin(), topics.end(),
                   [](auto* a, auto* b) { return a->name != b->name ? a->name < b->name : a->multi_id < b->multi_id; });
  std::stable_sort(topics.begin(), topics.end(), [](auto* a, auto* b) {
    return a->name + std::to_string(a->multi_id) < b->name + std::to_string(b->multi_id);
  });
  for (const c::UlogTopic* t : topics) {
    const std::string id = t->name + " (" + std::to_string(t->multi_id) + ", " + std::to_string(t->sample_size) + ")";
    std::snprintf(b, sizeof b, " %-40s %7zu %10zu", id.c_str(), t->size(), t->size() * t->sample_size);
    out.push_back(b);
  }
  return out;
}

void RequireSameLines(const std::vector<std::string>& got, const std::vector<std::string>& want) {
  for (size_t i = 0; i < std::min(got.size(), want.size()); ++i) {
    INFO("line " << i + 1);
    REQUIRE(got[i] == want[i]);
  }
  REQUIRE(got.size() == want.size());
}

std::vector<std::uint8_t> Header(int version = 1) {
  std::vector<std::uint8_t> h = {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35, static_cast<std::uint8_t>(version)};
  for (int i = 0; i < 8; ++i) h.push_back(i == 1 ? 0x10 : 0);  // start timestamp 4096 us
  return h;
}

void Append(std::vector<std::uint8_t>* b, char type, const std::vector<std::uint8_t>& payload) {
  b->push_back(payload.size() & 0xff);
  b->push_back(payload.size() >> 8);
  b->push_back(static_cast<std::uint8_t>(type));
  b->insert(b->end(), payload.begin(), payload.end());
}

std::vector<std::uint8_t> Str(const std::string& s) { return {s.begin(), s.end()}; }

// An info-like payload: [prefix byte] key length, "type name", value bytes.
std::vector<std::uint8_t> Kv(const std::string& key, const std::string& value, int prefix = -1) {
  std::string s;
  if (prefix >= 0) s += static_cast<char>(prefix);
  s += static_cast<char>(key.size());
  return Str(s + key + value);
}

std::vector<std::uint8_t> FlagBits(std::uint8_t incompat0, std::uint8_t incompat_other = 0, int which = 0) {
  std::vector<std::uint8_t> p(40, 0);
  p[8] = incompat0;
  if (which) p[8 + which] = incompat_other;
  return p;
}

c::Ulog Parse(const std::vector<std::uint8_t>& b) { return c::ParseUlog(b.data(), b.size(), "crafted.ulg"); }

}  // namespace

TEST_CASE("ulog: logged messages of every sample match pyulog's", "[ulog]") {
  REQUIRE_SHARED_DATA();
  // pyulog decodes PX4 events with the definitions the log embeds; sample_logging_tagged_and_default_params
  // embeds none (pyulog downloaded PX4's), so the ones embedded in sample_px4_events (same PX4
  // generation) stand in for them here (docs/ulog.md).
  const std::optional<c::UlogEventDefinitions> fallback =
      c::UlogEventDefinitions::FromLog(c::ReadUlogFile(kDir + "/sample_px4_events.ulg"));
  REQUIRE(fallback);
  for (const char* name : kSamples) {
    INFO(name);
    const c::Ulog u = c::ReadUlogFile(kDir + "/" + name + ".ulg");
    std::vector<std::string> got;
    for (const c::UlogMessage& m : c::UlogMessages(u, &*fallback))
      got.push_back(Hms(m.timestamp / 1e6) + " " + m.level + ": " + m.message);
    RequireSameLines(got, ReadLines(kDir + "/" + name + "_messages.txt"));
  }
}

TEST_CASE("ulog events: definitions, formatting and the pyulog listing", "[ulog]") {
  REQUIRE_SHARED_DATA();
  const c::Ulog u = c::ReadUlogFile(kDir + "/sample_px4_events.ulg");
  const std::optional<c::UlogEventDefinitions> defs = c::UlogEventDefinitions::FromLog(u);
  REQUIRE(defs);
  CHECK(defs->size() > 100);
  const std::vector<c::UlogEvent> events = c::DecodeUlogEvents(u, &*defs);
  REQUIRE(events.size() == u.Find("event")->size());
  size_t health = 0;
  for (const c::UlogEvent& e : events) health += e.group == "health";
  CHECK(health > 0);  // decoded but not listed (pyulog lists only the default group)
  // Without definitions every event is unknown, as in pyulog.
  CHECK(c::DecodeUlogEvents(u, nullptr).at(0).message.rfind("[Unknown event with ID ", 0) == 0);
  // A log without embedded definitions has none of its own.
  CHECK_FALSE(
      c::UlogEventDefinitions::FromLog(c::ReadUlogFile(kDir + "/sample_logging_tagged_and_default_params.ulg")));

  // libevents' formatting on crafted definitions (version 2 layout: ids as object keys).
  const std::string json = R"({"version": 2, "components": {"1": {"namespace": "px4",
    "enums": {"reason_t": {"type": "uint8_t", "entries": {"3": {"name": "x", "description": "internal command"}}},
              "bits_t": {"type": "uint16_t", "is_bitfield": true,
                         "entries": {"1": {"name": "a", "description": "A"},
                                     "4": {"name": "c", "description": "C\u00e9"}}}},
    "event_groups": {"default": {"events": {
      "10": {"name": "e1", "message": "Armed by {1}, alt {2:.2m}, h {3m_v}, {4} \\{5} <param>P_X</param>",
             "arguments": [{"type": "reason_t"}, {"type": "float"}, {"type": "int32_t"}, {"type": "px4::bits_t"}]},
      "11": {"name": "e2",
             "message": " x <profile name=\"dev\">dev</profile><profile name=\"normal\">user</profile> {1} {2} ",
             "arguments": [{"type": "float"}, {"type": "uint8_t"}]}}}}}}})";
  const c::UlogEventDefinitions d = c::UlogEventDefinitions::FromJson(json, "crafted.json");
  CHECK(d.size() == 2);
  std::vector<std::uint8_t> args = {3, 0, 0, 0x20, 0x40, 0xeb, 0x01, 0, 0, 0x07, 0x00};  // 3, 2.5f, 491, 0b111
  std::string group;
  CHECK(d.Format((1u << 24) | 10, args.data(), args.size(), &group) ==
        "Armed by internal command, alt 2.50 m, h 491 m, A|(unknown: 7)|C\xc3\xa9 {5} P_X");
  CHECK(group == "default");
  const std::vector<std::uint8_t> args2 = {0xcd, 0xcc, 0xcc, 0x3d, 9};  // 0.1f, 9
  CHECK(d.Format((1u << 24) | 11, args2.data(), args2.size()) == "x dev 0.10000000149011612 9");
  CHECK_FALSE(d.Format(12, args.data(), args.size()));
  REQUIRE_THROWS_WITH(c::UlogEventDefinitions::FromJson("{\"version\": 0}", "crafted.json"),
                      Catch::Contains("crafted.json: events JSON: version (0) must be 1 or more"));
  REQUIRE_THROWS_WITH(c::UlogEventDefinitions::FromXz("not xz", "crafted.ulg"), Catch::Contains("do not decompress"));
}

TEST_CASE("ulog: info, topics and dropouts match pyulog's ulog_info", "[ulog]") {
  REQUIRE_SHARED_DATA();
  for (const auto& [name, verbose] : {std::pair{"sample", false}, std::pair{"sample_appended_multiple", true}}) {
    INFO(name);
    const c::Ulog u = c::ReadUlogFile(kDir + "/" + name + ".ulg");
    RequireSameLines(PyulogInfo(u, verbose), ReadLines(kDir + "/" + std::string(name) + "_info.txt"));
  }
}

TEST_CASE("ulog: parameters, defaults and flags", "[ulog]") {
  REQUIRE_SHARED_DATA();
  // 'P' messages in each sample (initial + changed) and 'Q' messages, counted from the files.
  const std::pair<const char*, size_t> kParams[] = {{"sample", 499},
                                                    {"sample_appended_multiple", 750},
                                                    {"sample_log_small", 980},
                                                    {"sample_logging_tagged_and_default_params", 696},
                                                    {"sample_px4_events", 875}};
  for (const auto& [name, count] : kParams) {
    INFO(name);
    const c::Ulog u = c::ReadUlogFile(kDir + "/" + name + ".ulg");
    CHECK(u.parameters.size() + u.parameter_changes.size() == count);
    CHECK(u.warnings.empty());
    CHECK_FALSE(u.corrupt);
    CHECK_FALSE(u.truncated);
    for (const auto& [k, v] : u.parameters) CHECK((v.type == "int32_t" || v.type == "float"));
  }
  const c::Ulog tagged = c::ReadUlogFile(kDir + "/sample_logging_tagged_and_default_params.ulg");
  CHECK(tagged.default_parameters.size() == 44);
  CHECK(tagged.compat_flags[0] == 1);  // DEFAULT_PARAMETERS
  CHECK(tagged.default_parameters[0].name == "BAT1_N_CELLS");
  CHECK(tagged.default_parameters[0].default_types == 1);
  CHECK(tagged.default_parameters[0].value.AsInt() == 0);
  size_t tagged_strings = 0;
  for (const auto& m : tagged.logged)
    if (m.tag) {
      ++tagged_strings;
      CHECK(*m.tag == 1);
      CHECK(m.message == "tagged message test");
    }
  CHECK(tagged_strings == 3);
  const c::Ulog appended = c::ReadUlogFile(kDir + "/sample_appended_multiple.ulg");
  CHECK((appended.incompat_flags[0] & 1) == 1);
  CHECK(appended.appended_offsets == std::vector<std::uint64_t>{434369, 451825, 469281});
  REQUIRE(appended.info_multiple.count("hardfault_plain") == 1);
  CHECK(appended.info_multiple.at("hardfault_plain").size() == 3);
  const c::Ulog sample = c::ReadUlogFile(kDir + "/sample.ulg");
  CHECK(sample.version == 0);
  CHECK(sample.dropouts.size() == 4);
  REQUIRE(sample.Parameter("MC_ROLL_P"));
  const c::Ulog events = c::ReadUlogFile(kDir + "/sample_px4_events.ulg");
  CHECK(events.sync_count == 62);
}

TEST_CASE("ulog: topic fields, nested types and sample counts", "[ulog]") {
  REQUIRE_SHARED_DATA();
  const c::Ulog u = c::ReadUlogFile(kDir + "/sample.ulg");
  const c::UlogTopic* sc = u.Find("sensor_combined");
  REQUIRE(sc);
  CHECK(sc->size() == 17070);
  CHECK(sc->sample_size == 72);
  REQUIRE(sc->fields.size() > 0);
  CHECK(sc->fields[0].name == "timestamp");
  CHECK(sc->Find("accelerometer_m_s2[2]"));
  const auto t = sc->Timestamps();
  REQUIRE(t.size() == sc->size());
  CHECK(std::is_sorted(t.begin(), t.end()));
  CHECK(t.front() >= u.start_timestamp);
  CHECK(t.back() <= u.last_timestamp);
  // At rest before takeoff the accelerometer reads about -g along FRD z.
  const auto az = sc->Values("accelerometer_m_s2[2]");
  CHECK(az[0] == Approx(-9.8).margin(0.5));
  const c::UlogTopic* att = u.Find("vehicle_attitude");
  REQUIRE(att);
  CHECK(att->size() == 6461);
  CHECK(att->Find("q[3]"));
  CHECK_THROWS_AS(att->Values("no_such_field"), std::out_of_range);

  // Nested types: esc_status holds esc_report[8] in the newer logs.
  const c::Ulog e = c::ReadUlogFile(kDir + "/sample_px4_events.ulg");
  const c::UlogTopic* esc = e.Find("esc_status");
  REQUIRE(esc);
  CHECK(esc->Find("esc[0].esc_rpm"));
  CHECK(esc->Find("esc[7].esc_rpm"));
  for (const auto& topic : e.topics) {
    INFO(topic.name);
    CHECK(topic.timestamp_field == 0);
    for (size_t k = 1; k < topic.fields.size(); ++k) CHECK(topic.fields[k].offset > topic.fields[k - 1].offset);
  }
  const c::Ulog a = c::ReadUlogFile(kDir + "/sample_appended_multiple.ulg");
  REQUIRE(a.Find("actuator_outputs", 1));
  CHECK(a.Find("actuator_outputs", 1)->size() == 96);
}

TEST_CASE("ulog: a file truncated anywhere reads what is complete", "[ulog]") {
  REQUIRE_SHARED_DATA();
  const std::vector<std::uint8_t> whole = Bytes(kDir + "/sample_log_small.ulg");
  const c::Ulog full = c::ParseUlog(whole.data(), whole.size(), "full");
  const fs::path tmp = fs::temp_directory_path() / "alight_test_ulog_truncated.ulg";
  for (size_t cut : {size_t{17}, size_t{20}, size_t{1000}, whole.size() / 3, whole.size() / 2 + 1, whole.size() - 1}) {
    INFO("cut at " << cut);
    {
      std::ofstream out(tmp, std::ios::binary);
      out.write(reinterpret_cast<const char*>(whole.data()), static_cast<std::streamsize>(cut));
    }
    const c::Ulog u = c::ReadUlogFile(tmp.string());
    CHECK(u.truncated);
    REQUIRE_FALSE(u.warnings.empty());
    CHECK(u.warnings[0].find("truncated") != std::string::npos);
    CHECK(u.warnings[0].find(tmp.string()) == 0);
    size_t samples = 0, full_samples = 0;
    for (const auto& t : u.topics) samples += t.size();
    for (const auto& t : full.topics) full_samples += t.size();
    CHECK(samples <= full_samples);
    if (cut > whole.size() / 2) CHECK(samples > full_samples / 3);
    for (const auto& t : u.topics) {
      const c::UlogTopic* f = full.Find(t.name, t.multi_id);
      REQUIRE(f);
      REQUIRE(t.size() <= f->size());
      for (size_t i = 0; i < t.size(); i += 97) CHECK(std::memcmp(t.Sample(i), f->Sample(i), t.sample_size) == 0);
    }
  }
  fs::remove(tmp);
}

TEST_CASE("ulog: unknown incompatible flag bits are refused", "[ulog]") {
  auto b = Header();
  Append(&b, 'B', FlagBits(0x02));
  REQUIRE_THROWS_WITH(Parse(b), Catch::Contains("crafted.ulg: byte 27: incompat_flags[0] (0x02)") &&
                                    Catch::Contains("unknown incompatible bits"));
  b = Header();
  Append(&b, 'B', FlagBits(0x01, 0x80, 5));
  REQUIRE_THROWS_WITH(Parse(b), Catch::Contains("incompat_flags[5] (0x80)"));
  b = Header();
  Append(&b, 'B', FlagBits(0x01));  // DATA_APPENDED alone is fine, with no offsets
  CHECK_NOTHROW(Parse(b));
  b = Header();
  Append(&b, 'B', std::vector<std::uint8_t>(12, 0));
  REQUIRE_THROWS_WITH(Parse(b), Catch::Contains("flag bits message size (12) must be at least 40"));
}

TEST_CASE("ulog: not a ULog file, bad magic, short header", "[ulog]") {
  const std::vector<std::uint8_t> gif = Str("GIF89a\x01\x02 and more bytes");
  REQUIRE_THROWS_AS(Parse(gif), alight::common::InputError);
  REQUIRE_THROWS_WITH(Parse(gif), Catch::Contains("crafted.ulg: byte 0: magic (47 49 46 38 39 61 01)") &&
                                      Catch::Contains("not a ULog file"));
  REQUIRE_THROWS_WITH(Parse({}), Catch::Contains("magic (empty file)"));
  auto h = Header();
  h.resize(12);
  REQUIRE_THROWS_WITH(Parse(h), Catch::Contains("header (12 bytes) must be 16 bytes"));
  REQUIRE_THROWS_WITH(c::ReadUlogFile("/nonexistent/x.ulg"), Catch::Contains("/nonexistent/x.ulg: cannot open"));
}

TEST_CASE("ulog: crafted definitions: nesting, padding, arrays, version 0", "[ulog]") {
  auto b = Header(0);
  Append(&b, 'F', Str("vec:float x;float y;uint8_t[3] _padding0;"));
  Append(&b, 'F', Str("pose:uint64_t timestamp;vec[2] v;uint8_t flag;uint8_t[7] _padding0;"));
  Append(&b, 'I', Kv("char[3] who", "abc"));
  Append(&b, 'P', Kv("float GAIN_P_X", std::string("\x00\x00\x80\x3f", 4)));
  Append(&b, 'M', Kv("char[2] mm", "ab", 0));
  Append(&b, 'M', Kv("char[2] mm", "cd", 1));
  Append(&b, 'A', Str(std::string("\x00\x05\x00pose", 7)));
  // pose: timestamp 8 + v[0].x,y 8 + v[0] padding 3 + v[1] 11 + flag 1 = 31 bytes, trailing padding 7.
  std::vector<std::uint8_t> sample(2 + 31 + 7, 0);  // msg id 5, then the sample with its trailing padding
  sample[0] = 5;
  sample[2] = 0x20;  // timestamp 32 us
  Append(&b, 'D', sample);
  sample.resize(2 + 31);
  sample[3] = 0x01;  // 288 us
  Append(&b, 'D', sample);
  Append(&b, 'L', Str(std::string("6\x40\0\0\0\0\0\0\0hello", 14)));
  Append(&b, 'O', {100, 0});
  Append(&b, 'P', Kv("float GAIN_P_X", std::string("\x00\x00\x00\x40", 4)));
  Append(&b, 'R', {5, 0});
  Append(&b, 'D', sample);  // after the removal: not counted
  const c::Ulog u = Parse(b);
  CHECK(u.version == 0);
  CHECK(u.start_timestamp == 4096);
  REQUIRE(u.topics.size() == 1);
  const c::UlogTopic& t = u.topics[0];
  CHECK(t.sample_size == 31);
  CHECK(t.padded_size == 38);
  std::vector<std::string> names;
  for (const auto& f : t.fields) names.push_back(f.name);
  CHECK(names == std::vector<std::string>{"timestamp", "v[0].x", "v[0].y", "v[0]._padding0[0]", "v[0]._padding0[1]",
                                          "v[0]._padding0[2]", "v[1].x", "v[1].y", "v[1]._padding0[0]",
                                          "v[1]._padding0[1]", "v[1]._padding0[2]", "flag"});
  CHECK(t.size() == 2);
  CHECK(t.Timestamps() == std::vector<std::uint64_t>{32, 288});
  CHECK(u.last_timestamp == 4096);  // data timestamps before the header's
  CHECK(u.InfoString("who") == "abc");
  REQUIRE(u.Parameter("GAIN_P_X"));
  CHECK(*u.Parameter("GAIN_P_X") == 1.0);
  REQUIRE(u.parameter_changes.size() == 1);
  CHECK(u.parameter_changes[0].value.AsDouble() == 2.0);
  REQUIRE(u.info_multiple.at("mm").size() == 1);
  CHECK(u.info_multiple.at("mm")[0].size() == 2);
  REQUIRE(u.logged.size() == 1);
  CHECK(u.logged[0].message == "hello");
  CHECK(u.logged[0].timestamp == 64);
  REQUIRE(u.dropouts.size() == 1);
  CHECK(u.dropouts[0].duration_ms == 100);
  CHECK(u.corrupt);  // the sample after the removal
}

TEST_CASE("ulog: bad definitions throw one-line errors naming file and offset", "[ulog]") {
  auto b = Header();
  Append(&b, 'F', Str("t:uint64_t timestamp;float[x] f;"));
  REQUIRE_THROWS_WITH(Parse(b), Catch::Contains("crafted.ulg: byte 16: format 't' field type (float[x])"));
  b = Header();
  Append(&b, 'F', Str("t:uint64_t timestamp;u inner;"));
  Append(&b, 'A', Str(std::string("\0\1\0t", 4)));
  REQUIRE_THROWS_WITH(Parse(b), Catch::Contains("type 'u' (in subscription) has no format message"));
  b = Header();
  Append(&b, 'F', Str("t:t self;"));
  Append(&b, 'A', Str(std::string("\0\1\0t", 4)));
  REQUIRE_THROWS_WITH(Parse(b), Catch::Contains("nests deeper than"));
  b = Header();
  Append(&b, 'F', Str("t:double[9000] big;"));
  Append(&b, 'A', Str(std::string("\0\1\0t", 4)));
  REQUIRE_THROWS_WITH(Parse(b), Catch::Contains("than a message can carry (65535)"));
}

TEST_CASE("ulog flight data: NED/FRD to W/B with known vectors", "[ulog]") {
  using Eigen::Vector3d;
  CHECK(c::NedToW({1, 2, 3}).isApprox(Vector3d(2, 1, -3)));
  CHECK(c::FrdToB({1, 2, 3}).isApprox(Vector3d(1, -2, -3)));
  // Level, nose north: the nose (B X) points north (W Y), B Z up.
  const Eigen::Quaterniond level = c::NedFrdToWB(Eigen::Quaterniond::Identity());
  CHECK((level * Vector3d::UnitX()).isApprox(Vector3d::UnitY()));
  CHECK((level * Vector3d::UnitZ()).isApprox(Vector3d::UnitZ()));
  // PX4 yaw +90 deg (nose east): B X points east (W X).
  const Eigen::Quaterniond east = c::NedFrdToWB(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ())));
  CHECK((east * Vector3d::UnitX()).isApprox(Vector3d::UnitX()));
  // PX4 roll +30 deg (right wing down): the left wing (B Y) rises.
  const Eigen::Quaterniond roll = c::NedFrdToWB(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 6, Vector3d::UnitX())));
  CHECK((roll * Vector3d::UnitY()).z() == Approx(0.5));
  // In general: rotating in PX4's frames and converting equals converting and rotating in ours.
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.2).normalized();
  const Vector3d v(0.4, -1.2, 2.5);
  CHECK(c::NedToW(q * v).isApprox(c::NedFrdToWB(q) * c::FrdToB(v)));
  CHECK(c::NedFrdToWB(q).w() >= 0);
}

TEST_CASE("ulog flight data: sample_px4_events in alight's frames", "[ulog]") {
  REQUIRE_SHARED_DATA();
  const c::Ulog u = c::ReadUlogFile(kDir + "/sample_px4_events.ulg");
  std::vector<std::string> notes;
  const c::FlightData d = c::FlightDataFromUlog(u, {}, &notes);
  REQUIRE_NOTHROW(d.CheckConsistent());
  CHECK(d.size() == u.Find("sensor_combined")->size());
  CHECK(d.rotors == 4);
  CHECK(d.command_kind == c::CommandKind::kNormalised);
  REQUIRE(d.command.size() == d.size());
  REQUIRE(d.rpm.size() == d.size());
  REQUIRE(d.armed.size() == d.size());
  REQUIRE(d.acc_B.size() == d.size());
  REQUIRE(d.p_W.size() == d.size());
  REQUIRE(d.q_WB.size() == d.size());
  REQUIRE(d.battery_v.size() == d.size());
  // Before arming: at rest, level, specific force +g along +Z_B, on the ground.
  size_t armed_at = 0;
  while (armed_at < d.size() && !d.armed[armed_at]) ++armed_at;
  REQUIRE(armed_at > 100);
  REQUIRE(armed_at < d.size());
  for (size_t i = 100; i < armed_at; i += 50) {
    INFO("t " << d.t[i]);
    CHECK(d.acc_B[i].z() == Approx(9.8).margin(0.4));
    CHECK(std::abs(d.acc_B[i].x()) < 0.5);
    CHECK(std::abs(d.acc_B[i].y()) < 0.5);
    if (d.q_WB[i].coeffs().allFinite()) CHECK((d.q_WB[i] * Eigen::Vector3d::UnitZ()).z() > 0.99);
    if (std::isfinite(d.p_W[i].z())) CHECK(std::abs(d.p_W[i].z()) < 0.5);
  }
  // Takeoff climbs (Z up) to about the takeoff altitude, 2.5 m set, ~2.2 m held.
  double z_max = -1e9;
  for (const auto& p : d.p_W)
    if (std::isfinite(p.z())) z_max = std::max(z_max, p.z());
  CHECK(z_max > 1.8);
  CHECK(z_max < 3.0);
  // Motors spin when armed; battery voltage is plausible.
  double rpm_max = 0, cmd_max = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    if (d.rpm[i].allFinite()) rpm_max = std::max(rpm_max, d.rpm[i].maxCoeff());
    if (d.command[i].allFinite()) cmd_max = std::max(cmd_max, d.command[i].maxCoeff());
  }
  CHECK(rpm_max > 1000);
  CHECK(cmd_max > 0.2);
  CHECK(cmd_max <= 1.0);
  CHECK(d.battery_v[d.size() / 2] > 10);
  CHECK(std::find(notes.begin(), notes.end(), "rotors: 4 (from CA_ROTOR_COUNT)") != notes.end());
}

TEST_CASE("ulog flight data: every sample converts - PWM outputs map to [0, 1]", "[ulog]") {
  REQUIRE_SHARED_DATA();
  for (const char* name : kSamples) {
    INFO(name);
    const c::Ulog u = c::ReadUlogFile(kDir + "/" + name + ".ulg");
    std::vector<std::string> notes;
    const c::FlightData d = c::FlightDataFromUlog(u, {}, &notes);
    CHECK_NOTHROW(d.CheckConsistent());
    CHECK(d.size() > 1000);
    REQUIRE(d.command.size() == d.size());
    for (const auto& cmd : d.command)
      for (int k = 0; k < cmd.size(); ++k)
        if (std::isfinite(cmd[k])) {
          CHECK(cmd[k] >= -0.5);  // (below-minimum disarmed PWM maps a little under 0)
          CHECK(cmd[k] <= 1.05);
        }
  }
  const c::Ulog u = c::ReadUlogFile(kDir + "/sample.ulg");
  std::vector<std::string> notes;
  c::FlightDataFromUlog(u, {}, &notes);
  CHECK(std::find(notes.begin(), notes.end(),
                  "command: actuator_outputs PWM mapped to [0, 1] with 1075..1950 us (PWM_MIN/MAX)") != notes.end());
  c::UlogConversionOptions six;
  six.rotors = 6;
  CHECK(c::FlightDataFromUlog(u, six).rotors == 6);
}

namespace {

// Runs `alight ARGS`, returning the exit code and stdout+stderr.
int RunAlight(const std::string& args, std::string* output) {
  const fs::path out = fs::temp_directory_path() / "alight_test_ulog_cli.txt";
  const std::string cmd = std::string(ALIGHT_BINARY) + " " + args + " > " + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  *output = ss.str();
  fs::remove(out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("alight log info: ULog, CSV and bad files", "[ulog][cli]") {
  std::string out;
  const fs::path csv = fs::temp_directory_path() / "alight_test_ulog_log.csv";
  {
    std::ofstream f(csv);
    f << "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,roll,pitch,yaw,p,q,r,rpm_1,rpm_2,rpm_cmd_1,rpm_cmd_2\n";
    for (int i = 0; i <= 100; ++i) f << i * 0.01 << ",0,0,10,0,0,0,1,0,0,0,0,0,0,0,0,0,5000,5000,5000,5000\n";
  }
  REQUIRE(RunAlight("log info " + csv.string(), &out) == 0);
  CHECK_THAT(out, Catch::Contains("alight CSV flight log, 101 rows, duration 1.000 s, rate 100.0 Hz"));
  CHECK_THAT(out, Catch::Contains("rpm        yes    100.0 Hz  rpm_1..rpm_2"));
  CHECK_THAT(out, Catch::Contains("acc_B      no"));
  CHECK_THAT(out, Catch::Contains("motor lag (motor_gain): rpm against command"));
  {
    std::ofstream f(csv);
    f << "t,x\n0,1\nnope,2\n";
  }
  REQUIRE(RunAlight("log info " + csv.string(), &out) == 2);
  CHECK_THAT(out, Catch::Contains(csv.string() + ":3: column 't' (nope) must be a number"));
  const fs::path bad = fs::temp_directory_path() / "alight_test_ulog_bad.ulg";
  {
    std::ofstream f(bad, std::ios::binary);
    f << "GIF89a not a log";
  }
  REQUIRE(RunAlight("log info " + bad.string(), &out) == 2);
  CHECK_THAT(out, Catch::Contains("byte 0: magic (47 49 46 38 39 61 20)") && Catch::Contains("not a ULog file"));
  CHECK(std::count(out.begin(), out.end(), '\n') == 1);
  REQUIRE(RunAlight("log info", &out) == 2);
  REQUIRE(RunAlight("log --help", &out) == 0);
  CHECK_THAT(out, Catch::Contains("info"));
  fs::remove(csv);
  fs::remove(bad);
  if (!HaveData()) {
    WARN("shared data " << kDir << " is absent: `log info` on the samples skipped");
    return;
  }
  for (const char* name : kSamples) {
    INFO(name);
    REQUIRE(RunAlight("log info " + kDir + "/" + name + ".ulg", &out) == 0);
    CHECK_THAT(out, Catch::Contains("PX4 ULog version") && Catch::Contains("what calibration can use:") &&
                        Catch::Contains("sensor_combined") && Catch::Contains("fits:"));
  }
  REQUIRE(RunAlight("log info " + kDir + "/sample_px4_events.ulg", &out) == 0);
  CHECK_THAT(out, Catch::Contains("rpm        yes") && Catch::Contains("esc_status.esc[i].esc_rpm"));
  REQUIRE(RunAlight("log info " + kDir + "/sample.ulg", &out) == 0);
  CHECK_THAT(out, Catch::Contains("dropouts: 4") && Catch::Contains("rpm        no") &&
                      Catch::Contains("no rpm, so the fit has commands only"));
}

TEST_CASE("ulog bench: parse and byte-read speeds", "[ulog]") {
  REQUIRE_SHARED_DATA();
  const c::UlogBenchResult r = c::RunUlogBench({kDir + "/sample_log_small.ulg"});
  REQUIRE(r.files.size() == 1);
  CHECK(r.files[0].bytes == 921631);
  CHECK(r.files[0].samples > 10000);
  CHECK(r.files[0].read_mb_s > 0);
  CHECK(r.files[0].parse_mb_s > 0);
  CHECK(r.files[0].ratio == Approx(r.files[0].parse_mb_s / r.files[0].read_mb_s));
}

// Inputs the fuzzer (fuzz/ulog_fuzzer.cc) found, reduced to what matters.
TEST_CASE("ulog fuzz regressions", "[ulog][fuzz]") {
  SECTION("a warning quoting a key with a line break stays one line") {
    auto b = Header();
    const std::vector<std::uint8_t> p = {0x07, 'f', 'l', 'o', 'a', 't', '\n', 'X', 0, 0, 0, 0};  // 'P', key "float\nX"
    Append(&b, 'P', p);
    const c::Ulog u = Parse(b);
    REQUIRE(u.warnings.size() == 1);
    CHECK(u.warnings[0].find('\n') == std::string::npos);
    CHECK_THAT(u.warnings[0], Catch::Contains("key (float\\nX) must read TYPE NAME"));
  }
}
