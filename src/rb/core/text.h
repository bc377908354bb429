#pragma once
// Small text helpers for messages.

#include <cstdio>
#include <string>
#include <vector>

namespace rb {

/// "a, b, c": the lists of valid names in error messages and help.
inline std::string joined(const std::vector<std::string>& items, const std::string& separator = ", ") {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : separator) + s;
    return out;
}

/// A number as messages show it: "0.04", "1e-05", "18" (%g).
inline std::string formatNumber(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

}  // namespace rb
