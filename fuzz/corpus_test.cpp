// Every input in fuzz/corpus/<target>/ through its target, in the normal
// build: the seeds, and each input that once crashed or hung a reader (kept
// under the name of what it found), stay answered by a scene or an InputError.
#include "fuzz_targets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

TEST(FuzzCorpus, EveryInputGivesASceneOrAnInputError) {
    const fs::path root = fs::path(RB_SOURCE_DIR) / "fuzz" / "corpus";
    size_t inputs = 0;
    for (const rb::fuzz::Target& t : rb::fuzz::targets()) {
        ASSERT_TRUE(fs::is_directory(root / t.name)) << "no corpus for " << t.name;
        for (const auto& e : fs::directory_iterator(root / t.name)) {
            std::ifstream in(e.path(), std::ios::binary);
            std::stringstream ss;
            ss << in.rdbuf();
            const std::string bytes = ss.str();
            SCOPED_TRACE(e.path().string());
            t.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());   // throws nothing else
            ++inputs;
        }
    }
    EXPECT_GT(inputs, 6u);
}
