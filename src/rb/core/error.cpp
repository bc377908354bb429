#include "rb/core/error.h"

namespace rb {

std::string FileLoc::str() const {
    // Built with append(): GCC 12 flags `s += ":" + to_string(n)` with a false -Wrestrict.
    std::string s = file;
    if (line > 0) {
        s.append(1, ':').append(std::to_string(line));
        if (col > 0) s.append(1, ':').append(std::to_string(col));
    }
    return s;
}

static std::string formatMessage(const FileLoc& loc, const std::string& message) {
    std::string where = loc.str();
    return where.empty() ? "error: " + message : where + ": error: " + message;
}

InputError::InputError(FileLoc loc, const std::string& message)
    : std::runtime_error(formatMessage(loc, message)), m_loc(std::move(loc)), m_message(message) {}

InputError::InputError(const std::string& message)
    : std::runtime_error(formatMessage({}, message)), m_message(message) {}

}  // namespace rb
