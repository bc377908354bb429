#include "rb/scene/formats/json_reader.h"

#include "rb/core/text.h"

#include <cmath>

namespace rb {

JsonDoc::JsonDoc(std::string path, std::string text)
    : m_path(std::move(path)), m_text(std::move(text)), m_positions("") {
    // Before nlohmann: its parser and the scanner recurse once per level.
    if (const size_t at = JsonPositions::tooDeep(m_text); at != std::string::npos) {
        const TextPos p = textPosAt(m_text, at);
        throw InputError(FileLoc{m_path, p.line, p.col},
                         "invalid JSON: nested deeper than " + std::to_string(JsonPositions::kMaxDepth) + " levels");
    }
    try {
        m_root = nlohmann::json::parse(m_text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
    } catch (const nlohmann::json::parse_error& e) {
        // nlohmann reports the byte count read so far; the offending byte is the last one.
        const TextPos p = textPosAt(m_text, e.byte > 0 ? e.byte - 1 : 0);
        std::string what = e.what();
        // Drop "[json.exception.parse_error.101] parse error at line 1, column 2: ".
        const size_t at = what.find(": ", what.find("parse error"));
        if (at != std::string::npos) what = what.substr(at + 2);
        throw InputError(FileLoc{m_path, p.line, p.col}, "invalid JSON: " + what);
    } catch (const nlohmann::json::exception& e) {
        std::string what = e.what();
        const size_t at = what.find("] ");
        if (at != std::string::npos) what = what.substr(at + 2);
        throw InputError(FileLoc{m_path}, "invalid JSON: " + what);
    }
    m_positions = JsonPositions(m_text);
    if (!m_positions.duplicateKeys().empty()) {
        const std::string& d = m_positions.duplicateKeys().front();
        fail(d, "duplicate key", /*atKey=*/true);
    }
}

FileLoc JsonDoc::loc(const std::string& pointer, bool atKey) const {
    std::optional<TextPos> p = atKey ? m_positions.key(pointer) : m_positions.value(pointer);
    if (!p && !atKey) p = m_positions.key(pointer);
    // A missing key has no position of its own: point at the enclosing value.
    std::string up = pointer;
    while (!p && !up.empty()) {
        up = up.substr(0, up.rfind('/'));
        p = m_positions.value(up);
    }
    if (!p) return FileLoc{m_path};
    return FileLoc{m_path, p->line, p->col};
}

void JsonDoc::fail(const std::string& pointer, const std::string& what, bool atKey) const {
    throw InputError(loc(pointer, atKey), (pointer.empty() ? std::string("/") : pointer) + ": " + what);
}

std::string describeJson(const nlohmann::json& v) {
    if (v.is_object()) return "an object";
    if (v.is_array()) return "an array";
    std::string s = v.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
}

double checkedNumber(const JsonDoc& doc, const std::string& pointer, const nlohmann::json& v, NumRange r) {
    if (!v.is_number()) {
        // JSON has no NaN/Infinity literals; people write them as strings.
        doc.fail(pointer, "expected a number, got " + describeJson(v));
    }
    const double x = v.get<double>();
    if (!std::isfinite(x)) doc.fail(pointer, describeJson(v) + " is not a finite number");
    const std::string s = describeJson(v);
    // Every number becomes a float: 1e39 would be infinite there, and abort an
    // internal check or give inf pixels.
    if (std::fabs(x) > double(std::numeric_limits<float>::max()))
        doc.fail(pointer, s + " is beyond the float range (about 3.4e38)");
    if (r.loOpen ? !(x > r.lo) : !(x >= r.lo)) {
        if (r.lo == 0) doc.fail(pointer, s + (r.loOpen ? " must be positive" : " is negative"));
        doc.fail(pointer, s + " is below " + (r.loOpen ? "or equal to " : "") + formatNumber(r.lo));
    }
    if (r.hiOpen ? !(x < r.hi) : !(x <= r.hi))
        doc.fail(pointer, s + " is above " + (r.hiOpen ? "or equal to " : "") + formatNumber(r.hi));
    return x;
}

JsonObject::JsonObject(const JsonDoc& doc, const nlohmann::json& value, std::string pointer)
    : m_doc(doc), m_json(value), m_ptr(std::move(pointer)) {
    if (!value.is_object()) m_doc.fail(m_ptr, "expected an object, got " + describeJson(value));
}

const nlohmann::json* JsonObject::get(const std::string& key) {
    m_known.push_back(key);
    auto it = m_json.find(key);
    return it == m_json.end() ? nullptr : &*it;
}

const nlohmann::json& JsonObject::require(const std::string& key) {
    const nlohmann::json* v = get(key);
    if (!v) m_doc.fail(m_ptr, "missing required key \"" + key + "\"");
    return *v;
}

float JsonObject::number(const std::string& key, std::optional<float> def, NumRange range) {
    const nlohmann::json* v = def ? get(key) : &require(key);
    if (!v) return *def;
    return float(checkedNumber(m_doc, pointerOf(key), *v, range));
}

int64_t JsonObject::integer(const std::string& key, std::optional<int64_t> def, int64_t lo, int64_t hi) {
    const nlohmann::json* v = def ? get(key) : &require(key);
    if (!v) return *def;
    const double x = checkedNumber(m_doc, pointerOf(key), *v, {double(lo), double(hi)});
    if (x != std::floor(x)) fail(key, describeJson(*v) + " is not an integer");
    return int64_t(x);
}

bool JsonObject::boolean(const std::string& key, bool def) {
    const nlohmann::json* v = get(key);
    if (!v) return def;
    if (!v->is_boolean()) fail(key, "expected true or false, got " + describeJson(*v));
    return v->get<bool>();
}

std::string JsonObject::string(const std::string& key, std::optional<std::string> def) {
    const nlohmann::json* v = def ? get(key) : &require(key);
    if (!v) return *def;
    if (!v->is_string()) fail(key, "expected a string, got " + describeJson(*v));
    return v->get<std::string>();
}

Rgb JsonObject::color(const std::string& key, std::optional<Rgb> def, float maxValue) {
    const nlohmann::json* v = def ? get(key) : &require(key);
    if (!v) return *def;
    const NumRange r{0, double(maxValue), false, false};
    const std::string ptr = pointerOf(key);
    if (v->is_array()) {
        if (v->size() != 3) fail(key, "expected a number or [r, g, b], got an array of " + std::to_string(v->size()));
        Rgb c;
        for (int i = 0; i < 3; ++i) c[i] = float(checkedNumber(m_doc, ptr + "/" + std::to_string(i), (*v)[size_t(i)], r));
        return c;
    }
    if (!v->is_number()) fail(key, "expected a number or [r, g, b], got " + describeJson(*v));
    return Rgb(float(checkedNumber(m_doc, ptr, *v, r)));
}

Vec3 JsonObject::vec3(const std::string& key, std::optional<Vec3> def) {
    const nlohmann::json* v = def ? get(key) : &require(key);
    if (!v) return *def;
    if (!v->is_array() || v->size() != 3) fail(key, "expected [x, y, z], got " + describeJson(*v));
    Vec3 p;
    for (int i = 0; i < 3; ++i) p[i] = float(checkedNumber(m_doc, pointerOf(key) + "/" + std::to_string(i), (*v)[size_t(i)], {}));
    return p;
}

JsonObject JsonObject::object(const std::string& key) { return JsonObject(m_doc, require(key), pointerOf(key)); }

void JsonObject::finish() const {
    for (auto it = m_json.begin(); it != m_json.end(); ++it) {
        bool known = false;
        for (const std::string& k : m_known) known |= k == it.key();
        if (known) continue;
        std::string valid;
        std::set<std::string> seen;
        for (const std::string& k : m_known)
            if (seen.insert(k).second) valid += (valid.empty() ? "" : ", ") + k;
        m_doc.fail(pointerOf(it.key()), "unknown key \"" + it.key() + "\" (valid keys: " + valid + ")", /*atKey=*/true);
    }
}

}  // namespace rb
