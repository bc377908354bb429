#pragma once
// Checked access to a parsed JSON scene: every read names the JSON pointer of
// the value and, through JsonPositions, its line and column; keys that were
// never read are errors that list the valid ones (docs/scene-format.md).

#include "rb/core/error.h"
#include "rb/core/rgb.h"
#include "rb/core/vec.h"
#include "rb/scene/formats/json_positions.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace rb {

/// A parsed JSON file with positions. Syntax errors throw InputError at line:col.
class JsonDoc {
public:
    JsonDoc(std::string path, std::string text);
    const nlohmann::json& root() const { return m_root; }
    const std::string& path() const { return m_path; }
    /// Location of the value at `pointer` (the key's when atKey).
    FileLoc loc(const std::string& pointer, bool atKey = false) const;
    /// Throws InputError "file:line:col: error: <pointer>: <what>".
    [[noreturn]] void fail(const std::string& pointer, const std::string& what, bool atKey = false) const;

private:
    std::string m_path;
    std::string m_text;
    nlohmann::json m_root;
    JsonPositions m_positions;
};

/// Allowed range of a number; messages say "is negative", "is above 1", ...
struct NumRange {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool loOpen = false, hiOpen = false;
    static NumRange nonNegative() { return {0, std::numeric_limits<double>::infinity(), false, false}; }
    static NumRange positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
    static NumRange unit() { return {0, 1, false, false}; }
};

/// One JSON object being read; call finish() after reading every key it may have.
class JsonObject {
public:
    JsonObject(const JsonDoc& doc, const nlohmann::json& value, std::string pointer);

    const std::string& pointer() const { return m_ptr; }
    std::string pointerOf(const std::string& key) const { return m_ptr + JsonPositions::escape(key); }
    const JsonDoc& doc() const { return m_doc; }
    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        m_doc.fail(pointerOf(key), what);
    }

    bool has(const std::string& key) const { return m_json.contains(key); }
    /// Marks `key` valid; nullptr when absent.
    const nlohmann::json* get(const std::string& key);
    /// Marks `key` valid; fails when absent.
    const nlohmann::json& require(const std::string& key);

    float number(const std::string& key, std::optional<float> def, NumRange range = {});
    int64_t integer(const std::string& key, std::optional<int64_t> def, int64_t lo, int64_t hi);
    bool boolean(const std::string& key, bool def);
    std::string string(const std::string& key, std::optional<std::string> def);
    /// A number (grey) or [r, g, b], each finite, >= 0 and <= maxValue.
    Rgb color(const std::string& key, std::optional<Rgb> def, float maxValue = INFINITY);
    /// [x, y, z], finite.
    Vec3 vec3(const std::string& key, std::optional<Vec3> def);
    /// A nested object (required).
    JsonObject object(const std::string& key);
    /// Fails on the first key that no get/require call named, listing the valid keys.
    void finish() const;

private:
    const JsonDoc& m_doc;
    const nlohmann::json& m_json;
    std::string m_ptr;
    std::vector<std::string> m_known;
};

/// Short text of a value for messages: 1.3, "nan", [1,2], {...}.
std::string describeJson(const nlohmann::json& v);
/// The number in `v` (pointer names it in messages), finite and in range.
double checkedNumber(const JsonDoc& doc, const std::string& pointer, const nlohmann::json& v, NumRange range);

}  // namespace rb
