#pragma once
// Internal invariants. A failed RB_CHECK is a bug in raybundle, never bad input:
// it prints where and aborts, so sanitizers and debuggers stop right there.

#include <cstdio>
#include <cstdlib>

#define RB_CHECK(cond)                                                              \
    do {                                                                            \
        if (!(cond)) {                                                              \
            std::fprintf(stderr, "%s:%d: internal check failed: %s\n", __FILE__,    \
                         __LINE__, #cond);                                          \
            std::abort();                                                           \
        }                                                                           \
    } while (0)
