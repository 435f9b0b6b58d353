// OpenCV's predefined ArUco dictionaries by name ("DICT_4X4_50", ...): the one table the renderer
// (which draws the marker) and the tracker (which detects it) share.
#pragma once

#include <string>
#include <string_view>

#include <opencv2/aruco.hpp>

namespace alight::render {

/// The predefined dictionary called `name`; nullptr for any other name.
cv::Ptr<cv::aruco::Dictionary> FindArucoDictionary(std::string_view name);
/// Every known name, comma-separated, for messages.
std::string ArucoDictionaryNames();

}  // namespace alight::render
