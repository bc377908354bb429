#pragma once
// Whole-file reads for the scene parsers.

#include <optional>
#include <string>
#include <vector>

namespace rb {

/// The file's bytes; nullopt when it does not exist or cannot be read.
std::optional<std::string> readWholeFile(const std::string& path);

/// Line (1-based) and column (1-based, in bytes) of byte offset `offset` in `text`.
struct TextPos {
    int line = 1;
    int col = 1;
};
TextPos textPosAt(const std::string& text, size_t offset);

/// The same for many offsets of one text: the line starts, found once, then a
/// binary search per offset. (A scan per lookup made loading quadratic in
/// the number of materials: 32k took 11.8 s.)
class LineIndex {
public:
    LineIndex() = default;
    explicit LineIndex(const std::string& text);
    TextPos at(size_t offset) const;

private:
    std::vector<size_t> m_starts;  ///< byte offset of each line's first byte
    size_t m_size = 0;
};

}  // namespace rb
