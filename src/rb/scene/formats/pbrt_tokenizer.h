#pragma once
// Tokens of the pbrt-v4 scene format, as pbrt-v4's Tokenizer (src/pbrt/parser.cpp)
// splits them: quoted strings (escapes decoded; a newline or the end of the
// file inside one is an error), the brackets [ and ], # comments to the end
// of the line (dropped), and words separated by blanks, quotes or brackets.
// A word that starts like a number (digit, sign or '.') is a Number when it
// parses whole as one; "nan" and "inf" stay Identifiers, so a number where
// one is expected is always finite as a double (the parser checks floats).

#include "rb/core/error.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rb {

struct PbrtToken {
    enum class Kind { Identifier, Number, String, OpenBracket, CloseBracket };
    Kind kind = Kind::Identifier;
    std::string text;     ///< the word, or the string without its quotes, escapes decoded
    double number = 0;    ///< Number only
    FileLoc loc;          ///< file:line:col of the token's first character
};

/// Streams the tokens of one file. `label` names the file in locations.
/// Throws InputError for an unterminated string or a bad escape.
class PbrtTokenizer {
public:
    PbrtTokenizer(std::string label, std::string text);
    /// The next token, or nullopt at the end of the file.
    std::optional<PbrtToken> next();
    const std::string& label() const { return m_label; }

private:
    char get();
    FileLoc here() const { return FileLoc{m_label, m_line, m_col}; }

    std::string m_label;
    std::string m_text;
    size_t m_pos = 0;
    int m_line = 1, m_col = 1;
};

/// A short description of a token for messages: "\"foo\"", "[", "end of file".
std::string describeToken(const std::optional<PbrtToken>& t);

/// The tokens of a file and of the files it Includes: a stack of tokenizers,
/// the innermost file on top, with one token of look-ahead.
class PbrtTokenStream {
public:
    void push(std::string label, std::string text) { m_files.emplace_back(std::move(label), std::move(text)); }
    /// The next token, going on with the including file at the end of an
    /// included one; nullopt at the end of the outermost file.
    std::optional<PbrtToken> next();
    const std::optional<PbrtToken>& peek();
    size_t depth() const { return m_files.size(); }

private:
    std::vector<PbrtTokenizer> m_files;
    std::optional<PbrtToken> m_peek;
};

/// The file a scene names (Include, Import, plymesh), or nullopt when it is
/// not a regular file; `lookedFor` is the path tried, for messages. pbrt-v4's
/// ResolveFilename(): relative to the main scene file's directory, also in
/// included files (SetSearchDirectory() is called once, in src/pbrt/util/file.cpp).
std::optional<std::string> findPbrtFile(const std::filesystem::path& searchDir, const std::string& name,
                                        std::string& lookedFor);

}  // namespace rb
