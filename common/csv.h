// Small text helpers for the CSV files alight reads (command scripts, flight logs).
#pragma once

#include <string>
#include <vector>

namespace alight::common {

/// `s` without leading and trailing blanks (space, tab, CR).
std::string Trim(const std::string& s);
/// Splits one CSV line at commas, trimming blanks around each field.
std::vector<std::string> SplitCsvLine(const std::string& line);
/// Parses a whole field as one double (a leading '+' allowed); false otherwise.
bool ParseDouble(const std::string& text, double* value);

}  // namespace alight::common
