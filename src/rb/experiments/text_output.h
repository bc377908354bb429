#pragma once
// Text outputs (CSV, SVG) go through writeAtomically like every other output.

#include <string>

namespace rb {

/// Writes `text` to `path` atomically; InputError naming the path on failure.
void writeTextAtomically(const std::string& path, const std::string& text);

}  // namespace rb
