#include "commands.h"

#include "rb/scene/scene_info.h"

#include <cstdio>

namespace rb::cli {

InfoCommand::InfoCommand(CLI::App& parent) {
    app = parent.add_subcommand("info", "Print patches, triangles, bounds, materials and emitted power");
    sceneFlags.add(*app);
}

int InfoCommand::run() {
    // As modelled, like --patches: the render's log line names what a method refines to.
    auto scene = sceneFlags.load(sceneFlags.loadOptions());
    std::fputs(describeScene(*scene).c_str(), stdout);
    return 0;
}

}  // namespace rb::cli
