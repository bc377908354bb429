#include "rb/scene/formats/text_file.h"

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace rb {

std::optional<std::string> readWholeFile(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) return std::nullopt;
    return ss.str();
}

TextPos textPosAt(const std::string& text, size_t offset) { return LineIndex(text).at(offset); }

LineIndex::LineIndex(const std::string& text) : m_starts{0}, m_size(text.size()) {
    for (size_t i = 0; i < text.size(); ++i)
        if (text[i] == '\n') m_starts.push_back(i + 1);
}

TextPos LineIndex::at(size_t offset) const {
    offset = std::min(offset, m_size);
    // The last line start at or before offset.
    const auto it = std::upper_bound(m_starts.begin(), m_starts.end(), offset) - 1;
    return {int(it - m_starts.begin()) + 1, int(offset - *it) + 1};
}

}  // namespace rb
