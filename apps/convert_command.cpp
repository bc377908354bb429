#include "commands.h"

#include "rb/core/atomic_file.h"
#include "rb/core/error.h"

#include <fstream>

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
    writeAtomically(output, [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.close();
        if (!out) throw InputError(FileLoc{output}, "could not write the scene");
    });
    return 0;
}

}  // namespace rb::cli
