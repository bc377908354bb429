#pragma once
// Small text helpers for messages.

#include <string>
#include <vector>

namespace rb {

/// "a, b, c": the lists of valid names in error messages and help.
inline std::string joined(const std::vector<std::string>& items, const std::string& separator = ", ") {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : separator) + s;
    return out;
}

}  // namespace rb
