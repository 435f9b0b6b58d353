// Ceres' own log (glog) routed into alight's messages: while a CeresLogCapture lives, what Ceres logs
// is counted and kept instead of printed, so that the fit reports it in one line of its own.
#pragma once

#include <memory>
#include <string>

namespace alight::calibration {

class CeresLogCapture {
 public:
  /// Silences glog's own output for the process (once: glog initialised with no log files and no
  /// stderr below FATAL) and starts capturing.
  CeresLogCapture();
  ~CeresLogCapture();
  CeresLogCapture(const CeresLogCapture&) = delete;
  CeresLogCapture& operator=(const CeresLogCapture&) = delete;

  /// "" when Ceres said nothing; else one line: "Ceres logged 3 messages (2 warnings, 1 error), the
  /// first: covariance_impl.cc:772: Error: Covariance matrix is near rank deficient ...".
  std::string Summary() const;

 private:
  struct Sink;
  std::unique_ptr<Sink> sink_;
};

}  // namespace alight::calibration
