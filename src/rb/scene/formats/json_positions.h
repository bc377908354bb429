#pragma once
// Where each value of a JSON text starts, by JSON pointer, so errors about a
// value (found after nlohmann::json has parsed the text) can name its line and
// column (docs/scene-format.md). The scanner runs only on text nlohmann already accepted
// (and tooDeep() let through),
// and understands the same // and /* */ comments.

#include "rb/scene/formats/text_file.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rb {

class JsonPositions {
public:
    explicit JsonPositions(const std::string& text);
    /// Start of the value at `pointer` ("" is the root, "/materials/2/reflectance").
    std::optional<TextPos> value(const std::string& pointer) const;
    /// Start of the key (its opening quote) of the member at `pointer`.
    std::optional<TextPos> key(const std::string& pointer) const;
    /// Pointers of members whose key repeats a key earlier in the same object.
    const std::vector<std::string>& duplicateKeys() const { return m_duplicates; }

    /// "/" + key with ~ and / escaped as in RFC 6901.
    static std::string escape(const std::string& key);

    /// No scene nests deeper than this: the parsers and the scanner recurse per level.
    static constexpr int kMaxDepth = 128;
    /// Byte offset of the first [ or { of `text` that opens level kMaxDepth + 1
    /// (outside strings and comments); npos if none. Runs on any text.
    static size_t tooDeep(const std::string& text);

private:
    std::map<std::string, size_t> m_values, m_keys;   // pointer -> byte offset
    std::vector<std::string> m_duplicates;
    std::string m_text;
    LineIndex m_lines;
};

}  // namespace rb
