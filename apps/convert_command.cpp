#include "commands.h"

#include "rb/core/atomic_file.h"

namespace rb::cli {

int ConvertCommand::run() {
    checkOutputPath("output", output, ".json");
    std::vector<std::string> warnings;
    const std::string text = sceneAsJson(scene, warnings);
    printWarnings(warnings);
    writeTextAtomically(output, text);
    return 0;
}

}  // namespace rb::cli
