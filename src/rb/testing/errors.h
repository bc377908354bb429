#pragma once
// The message of the InputError a call throws, for tests that check what a
// user would read.

#include "rb/core/error.h"

#include <functional>
#include <string>

namespace rb::test {

/// what() of the InputError `f` throws; "" when it throws none.
inline std::string inputErrorMessage(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace rb::test
