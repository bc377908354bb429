#pragma once
// Whole-file reads for the scene parsers.

#include <optional>
#include <string>

namespace rb {

/// The file's bytes; nullopt when it does not exist or cannot be read.
std::optional<std::string> readWholeFile(const std::string& path);

/// Line (1-based) and column (1-based, in bytes) of byte offset `offset` in `text`.
struct TextPos {
    int line = 1;
    int col = 1;
};
TextPos textPosAt(const std::string& text, size_t offset);

}  // namespace rb
