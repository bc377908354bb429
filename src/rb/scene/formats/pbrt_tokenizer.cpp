#include "rb/scene/formats/pbrt_tokenizer.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <utility>

namespace rb {

PbrtTokenizer::PbrtTokenizer(std::string label, std::string text) : m_label(std::move(label)), m_text(std::move(text)) {}

char PbrtTokenizer::get() {
    const char c = m_text[m_pos++];
    if (c == '\n') {
        ++m_line;
        m_col = 1;
    } else {
        ++m_col;
    }
    return c;
}

namespace {

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// Word ends as in pbrt-v4: at a blank, a quote or a bracket (a '#' inside a
// word does not start a comment there either).
bool endsWord(char c) { return isBlank(c) || c == '"' || c == '[' || c == ']'; }

std::optional<double> wholeNumber(const std::string& s) {
    const char c = s[0];
    if (!((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.')) return std::nullopt;
    const char* b = s.data() + (c == '+' ? 1 : 0);
    const char* end = s.data() + s.size();
    // from_chars would take "-inf" and "-nan": no numbers in a scene.
    const char* digits = (b < end && *b == '-') ? b + 1 : b;
    if (digits < end && std::isalpha(static_cast<unsigned char>(*digits))) return std::nullopt;
    double v = 0;
    const auto [e, ec] = std::from_chars(b, end, v);
    if (e != end) return std::nullopt;
    // Beyond the range of a double: 1e-400 is 0, as a float parser reads
    // it; 1e400 a number all the same, which the parser reports as out of range.
    if (ec == std::errc::result_out_of_range)
        return s.find("e-") != std::string::npos || s.find("E-") != std::string::npos ? 0.0 : HUGE_VAL;
    if (ec != std::errc()) return std::nullopt;
    return v;
}

}  // namespace

std::optional<PbrtToken> PbrtTokenizer::next() {
    while (m_pos < m_text.size()) {
        const FileLoc start = here();
        const char c = get();
        if (isBlank(c)) continue;
        if (c == '#') {
            while (m_pos < m_text.size() && m_text[m_pos] != '\n' && m_text[m_pos] != '\r') get();
            continue;
        }
        PbrtToken t;
        t.loc = start;
        if (c == '[' || c == ']') {
            t.kind = c == '[' ? PbrtToken::Kind::OpenBracket : PbrtToken::Kind::CloseBracket;
            t.text = std::string(1, c);
            return t;
        }
        if (c == '"') {
            t.kind = PbrtToken::Kind::String;
            while (true) {
                if (m_pos >= m_text.size()) throw InputError(start, "unterminated string (end of file)");
                const char d = get();
                if (d == '"') break;
                if (d == '\n') throw InputError(start, "unterminated string (end of line)");
                if (d != '\\') {
                    t.text.push_back(d);
                    continue;
                }
                if (m_pos >= m_text.size()) throw InputError(start, "unterminated string (end of file)");
                const FileLoc escLoc = here();
                const char e = get();
                switch (e) {   // the escapes of pbrt-v4's decodeEscaped()
                case 'b': t.text.push_back('\b'); break;
                case 'f': t.text.push_back('\f'); break;
                case 'n': t.text.push_back('\n'); break;
                case 'r': t.text.push_back('\r'); break;
                case 't': t.text.push_back('\t'); break;
                case '\\': t.text.push_back('\\'); break;
                case '\'': t.text.push_back('\''); break;
                case '"': t.text.push_back('"'); break;
                default: throw InputError(escLoc, std::string("unknown escape \\") + e + " in a string");
                }
            }
            return t;
        }
        t.text.push_back(c);
        while (m_pos < m_text.size() && !endsWord(m_text[m_pos])) t.text.push_back(get());
        if (const auto v = wholeNumber(t.text)) {
            t.kind = PbrtToken::Kind::Number;
            t.number = *v;
        }
        return t;
    }
    return std::nullopt;
}

std::string describeToken(const std::optional<PbrtToken>& t) {
    if (!t) return "end of file";
    if (t->kind == PbrtToken::Kind::String) return "string \"" + t->text + "\"";
    return "\"" + t->text + "\"";
}

std::optional<PbrtToken> PbrtTokenStream::next() {
    if (m_peek) return std::exchange(m_peek, std::nullopt);
    while (!m_files.empty()) {
        if (auto t = m_files.back().next()) return t;
        m_files.pop_back();
    }
    return std::nullopt;
}

const std::optional<PbrtToken>& PbrtTokenStream::peek() {
    if (!m_peek) m_peek = next();
    return m_peek;
}

std::optional<std::string> findPbrtFile(const std::filesystem::path& searchDir, const std::string& name,
                                        std::string& lookedFor) {
    namespace fs = std::filesystem;
    const fs::path p(name);
    const fs::path full = p.is_absolute() || searchDir.empty() ? p : searchDir / p;
    lookedFor = full.string();
    std::error_code ec;
    if (name.empty() || !fs::is_regular_file(full, ec)) return std::nullopt;
    return lookedFor;
}

}  // namespace rb
