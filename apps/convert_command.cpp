#include "commands.h"

#include "rb/core/atomic_file.h"

namespace rb::cli {

ConvertCommand::ConvertCommand(CLI::App& parent) {
    app = parent.add_subcommand("convert", "Write any scene raybundle reads as a JSON scene (docs/scene-format.md)");
    app->add_option("scene", scene, "built-in scene name or scene file (any format)")->required();
    app->add_option("output", output, "the JSON scene to write")->required();
}

int ConvertCommand::run() {
    checkOutputPath("output", output, ".json");
    std::vector<std::string> warnings;
    const std::string text = sceneAsJson(scene, warnings);
    printWarnings(warnings);
    writeTextAtomically(output, text);
    return 0;
}

}  // namespace rb::cli
