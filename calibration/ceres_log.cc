// glog capture for the fit.
#include "calibration/ceres_log.h"

#include <mutex>

#include <glog/logging.h>

namespace alight::calibration {
namespace {

/// [characters] of the first message kept for the summary line
constexpr size_t kMaxMessage = 300;

// glog prints everything to stderr until InitGoogleLogging, and to files after it: initialise it once
// with neither (no file for any severity, stderr for FATAL only). The captures' sinks still see all.
void SilenceGlog() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("alight");
    FLAGS_logtostderr = false;
    FLAGS_alsologtostderr = false;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
    for (int severity = google::GLOG_INFO; severity < google::GLOG_FATAL; ++severity)
      google::SetLogDestination(severity, "");
  });
}

}  // namespace

struct CeresLogCapture::Sink : google::LogSink {
  void send(google::LogSeverity severity, const char*, const char* base_filename, int line,
            const google::LogMessageTime&, const char* message, size_t message_len) override {
    const std::lock_guard<std::mutex> lock(mutex);
    ++count[severity == google::GLOG_INFO ? 0 : severity == google::GLOG_WARNING ? 1 : 2];
    if (first.empty()) {
      first = std::string(base_filename) + ":" + std::to_string(line) + ": " +
              std::string(message, std::min(message_len, kMaxMessage));
      if (message_len > kMaxMessage) first += "...";
    }
  }
  mutable std::mutex mutex;
  long long count[3] = {0, 0, 0};  // info, warning, error and above
  std::string first;
};

CeresLogCapture::CeresLogCapture() : sink_(std::make_unique<Sink>()) {
  SilenceGlog();
  google::AddLogSink(sink_.get());
}

CeresLogCapture::~CeresLogCapture() { google::RemoveLogSink(sink_.get()); }

std::string CeresLogCapture::Summary() const {
  const std::lock_guard<std::mutex> lock(sink_->mutex);
  const long long* c = sink_->count;
  const long long total = c[0] + c[1] + c[2];
  if (total == 0) return "";
  std::string kinds;
  auto add = [&](long long n, const char* one, const char* many) {
    if (n > 0) kinds += (kinds.empty() ? "" : ", ") + std::to_string(n) + " " + (n == 1 ? one : many);
  };
  add(c[0], "note", "notes");
  add(c[1], "warning", "warnings");
  add(c[2], "error", "errors");
  return "Ceres logged " + std::to_string(total) + (total == 1 ? " message" : " messages") + " (" + kinds +
         "), the first: " + sink_->first;
}

}  // namespace alight::calibration
