// One libFuzzer program per target: RB_FUZZ_TARGET names it at compile time.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const rb::fuzz::Target* target = rb::fuzz::findTarget(RB_FUZZ_TARGET);
    target->run(data, size);
    return 0;
}
