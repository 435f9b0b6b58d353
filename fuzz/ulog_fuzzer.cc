// libFuzzer target for the PX4 ULog reader: the bytes are a ULog file, parsed and converted to
// FlightData and summarised. Bad input must end as common::InputError with a one-line message;
// anything else escaping (or a sanitizer report, hang) is a finding. See scripts/fuzz --target ulog.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/input_error.h"
#include "logs/log_info.h"
#include "logs/ulog.h"
#include "logs/ulog_flight_data.h"

namespace {

namespace c = alight::logs;

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "ulog_fuzzer: %s\n", what.c_str());
  std::abort();
}

void CheckOneLine(const std::string& message) {
  if (message.find_first_of("\n\r") != std::string::npos) Finding("a message spans lines: " + message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  c::Ulog log;
  try {
    log = c::ParseUlog(data, size, "fuzz.ulg");
  } catch (const alight::common::InputError& e) {
    CheckOneLine(e.what());
    return 0;
  }
  for (const std::string& w : log.warnings) CheckOneLine(w);
  // Every accessor on every topic, as the tools use them.
  for (const c::UlogTopic& t : log.topics) {
    for (const size_t o : t.offsets)
      if (!t.bytes || o + t.sample_size > t.bytes->size()) Finding("a sample lies outside the file: " + t.name);
    const auto stamps = t.Timestamps();
    if (!stamps.empty() && stamps.size() != t.size()) Finding("timestamps do not match the samples: " + t.name);
    for (const c::UlogField& f : t.fields) {
      if (f.offset + c::UlogTypeSize(f.type) > t.sample_size) Finding("a field lies outside its sample: " + t.name);
      if (t.size()) (void)t.Value(t.size() - 1, f);
    }
  }
  for (const auto& [k, v] : log.info) (void)log.InfoString(k), (void)v.AsDouble(), (void)v.AsInt();
  try {
    const c::FlightData d = c::FlightDataFromUlog(log);
    d.CheckConsistent();
  } catch (const alight::common::InputError& e) {
    CheckOneLine(e.what());
  }
  (void)c::FormatLogSummary(c::SummariseUlog(log));
  return 0;
}
