#pragma once
// Outputs appear whole or not at all: write to a temporary file beside the
// target, then rename it over the target.

#include <functional>
#include <string>

namespace rb {

/// Calls write(tmpPath) and renames tmpPath to path on success. Throws
/// InputError naming `path` if the folder is not writable or the rename fails;
/// on any exception the temporary file is removed.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tmpPath)>& write);

}  // namespace rb
