#pragma once
// User-facing input errors. A mistake in a scene file, a flag or a path throws
// InputError (exit code 2 at the CLI); a bug in our own code trips RB_CHECK.

#include <stdexcept>
#include <string>

namespace rb {

/// Where in an input file something was found. line/col are 1-based; 0 = unknown.
struct FileLoc {
    std::string file;
    int line = 0;
    int col = 0;
    /// "file:line:col", "file:line" or "file", as much as is known.
    std::string str() const;
};

/// A user mistake: bad scene, missing file, bad number, unwritable output.
/// what() is the whole one-line message: "file:line:col: error: <field>: <problem>".
class InputError : public std::runtime_error {
public:
    InputError(FileLoc loc, const std::string& message);
    explicit InputError(const std::string& message);
    const FileLoc& loc() const { return m_loc; }
    /// The message without the location prefix.
    const std::string& message() const { return m_message; }

private:
    FileLoc m_loc;
    std::string m_message;
};

/// Exit code for any InputError reaching main().
inline constexpr int kInputErrorExitCode = 2;

}  // namespace rb
