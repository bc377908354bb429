#pragma once
// The scene readers as fuzz targets: each takes arbitrary bytes and must
// either return a scene or throw InputError; anything else (a crash, an
// abort, a hang, another exception) is a bug. The same functions serve the
// libFuzzer programs (fuzz/CMakeLists.txt, RB_FUZZ=ON with clang) and the
// corpus replay test that runs in the normal suite.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rb::fuzz {

struct Target {
    std::string name;   ///< also the corpus folder: fuzz/corpus/<name>/
    void (*run)(const uint8_t* data, size_t size);
};

const std::vector<Target>& targets();
const Target* findTarget(const std::string& name);

}  // namespace rb::fuzz
