#include "rb/scene/formats/json_positions.h"

#include <set>

namespace rb {

namespace {

class Scanner {
public:
    Scanner(const std::string& t, std::map<std::string, size_t>& values, std::map<std::string, size_t>& keys,
            std::vector<std::string>& dups)
        : m_t(t), m_values(values), m_keys(keys), m_dups(dups) {}

    void run() {
        skipSpace();
        value("", 0);
    }

private:
    void skipSpace() {
        while (m_i < m_t.size()) {
            const char c = m_t[m_i];
            if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
                ++m_i;
            } else if (c == '/' && m_i + 1 < m_t.size() && m_t[m_i + 1] == '/') {
                while (m_i < m_t.size() && m_t[m_i] != '\n') ++m_i;
            } else if (c == '/' && m_i + 1 < m_t.size() && m_t[m_i + 1] == '*') {
                const size_t e = m_t.find("*/", m_i + 2);
                m_i = e == std::string::npos ? m_t.size() : e + 2;
            } else {
                break;
            }
        }
    }

    // Decodes the simple escapes; \uXXXX is kept verbatim (keys with those are
    // only located approximately, which affects messages, not parsing).
    std::string string() {
        std::string s;
        ++m_i;   // opening quote
        while (m_i < m_t.size() && m_t[m_i] != '"') {
            if (m_t[m_i] == '\\' && m_i + 1 < m_t.size()) {
                const char e = m_t[m_i + 1];
                const char* map = "\"\\/bfnrt";
                const char* out = "\"\\/\b\f\n\r\t";
                const char* p = std::char_traits<char>::find(map, 8, e);
                if (p) s += out[p - map]; else s.append(m_t, m_i, 2);
                m_i += 2;
            } else {
                s += m_t[m_i++];
            }
        }
        ++m_i;   // closing quote
        return s;
    }

    void value(const std::string& ptr, int depth) {
        if (m_i >= m_t.size()) return;
        if (depth > JsonPositions::kMaxDepth) {
            // JsonDoc refuses such text first (tooDeep); should it get here,
            // move on past the value so that the caller's loop ends.
            ++m_i;
            return;
        }
        m_values[ptr] = m_i;
        const char c = m_t[m_i];
        if (c == '{') {
            ++m_i;
            std::set<std::string> seen;
            for (;;) {
                skipSpace();
                if (m_i >= m_t.size() || m_t[m_i] == '}') break;
                if (m_t[m_i] == ',') { ++m_i; continue; }
                const size_t keyPos = m_i;
                const std::string key = string();
                const std::string child = ptr + JsonPositions::escape(key);
                if (!seen.insert(key).second) m_dups.push_back(child);
                m_keys[child] = keyPos;
                skipSpace();
                if (m_i < m_t.size() && m_t[m_i] == ':') ++m_i;
                skipSpace();
                value(child, depth + 1);
            }
            ++m_i;
        } else if (c == '[') {
            ++m_i;
            size_t index = 0;
            for (;;) {
                skipSpace();
                if (m_i >= m_t.size() || m_t[m_i] == ']') break;
                if (m_t[m_i] == ',') { ++m_i; continue; }
                value(ptr + "/" + std::to_string(index++), depth + 1);
            }
            ++m_i;
        } else if (c == '"') {
            string();
        } else {
            while (m_i < m_t.size() && m_t[m_i] != ',' && m_t[m_i] != '}' && m_t[m_i] != ']' && m_t[m_i] != ' ' &&
                   m_t[m_i] != '\n' && m_t[m_i] != '\r' && m_t[m_i] != '\t' && m_t[m_i] != '/')
                ++m_i;
        }
    }

    const std::string& m_t;
    size_t m_i = 0;
    std::map<std::string, size_t>& m_values;
    std::map<std::string, size_t>& m_keys;
    std::vector<std::string>& m_dups;
};

}  // namespace

JsonPositions::JsonPositions(const std::string& text) : m_text(text), m_lines(m_text) {
    Scanner(m_text, m_values, m_keys, m_duplicates).run();
}

std::optional<TextPos> JsonPositions::value(const std::string& pointer) const {
    auto it = m_values.find(pointer);
    if (it == m_values.end()) return std::nullopt;
    return m_lines.at(it->second);
}

std::optional<TextPos> JsonPositions::key(const std::string& pointer) const {
    auto it = m_keys.find(pointer);
    if (it == m_keys.end()) return std::nullopt;
    return m_lines.at(it->second);
}

size_t JsonPositions::tooDeep(const std::string& t) {
    int depth = 0;
    for (size_t i = 0; i < t.size(); ++i) {
        const char c = t[i];
        if (c == '"') {
            for (++i; i < t.size() && t[i] != '"'; ++i)
                if (t[i] == '\\') ++i;
        } else if (c == '/' && i + 1 < t.size() && t[i + 1] == '/') {
            while (i < t.size() && t[i] != '\n') ++i;
        } else if (c == '/' && i + 1 < t.size() && t[i + 1] == '*') {
            const size_t e = t.find("*/", i + 2);
            i = e == std::string::npos ? t.size() : e + 1;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxDepth) return i;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return std::string::npos;
}

std::string JsonPositions::escape(const std::string& key) {
    std::string s = "/";
    for (char c : key) {
        if (c == '~') s += "~0";
        else if (c == '/') s += "~1";
        else s += c;
    }
    return s;
}

}  // namespace rb
