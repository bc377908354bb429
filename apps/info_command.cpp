#include "commands.h"

#include "rb/image/image_io.h"
#include "rb/image/provenance.h"
#include "rb/scene/scene_info.h"

#include <cstdio>
#include <filesystem>

namespace rb::cli {

namespace {
/// An image raybundle wrote: its size and provenance (image/provenance.h).
int describeImage(const std::string& path) {
    ImageAttributes attributes;
    const Film image = readImage(path, &attributes);
    std::printf("image       %s %dx%d\n", path.c_str(), image.width(), image.height());
    const std::optional<Provenance> p = readProvenance(attributes, path);
    if (!p) {
        std::printf("provenance  none (not written by raybundle render or merge)\n");
        return 0;
    }
    std::printf("method      %s\nscene       %s (hash %s)\n", p->method.c_str(), p->scene.c_str(), p->sceneHash.c_str());
    std::printf("estimates   %lld in %zu chain%s, %lld iterations, %.3f s\n", (long long)p->estimates(),
                p->chains.size(), p->chains.size() == 1 ? "" : "s", (long long)p->iterations(), p->seconds);
    for (const ChainRecord& c : p->chains)
        std::printf("  chain     seed %llu rank %lld: %lld iterations, %lld estimates\n", (unsigned long long)c.seed,
                    (long long)c.rank, (long long)c.iterations, (long long)c.estimates);
    for (const std::string& part : p->parts) std::printf("  part      %s\n", part.c_str());
    std::printf("parameters  %s\nversion     %s\ncommand     %s\n", p->parameters.c_str(), p->version.c_str(),
                p->commandLine.c_str());
    return 0;
}
}  // namespace

int InfoCommand::run() {
    if (std::filesystem::path(sceneFlags.scene).extension() == ".exr") return describeImage(sceneFlags.scene);
    // As modelled, like --patches: the render's log line names what a method refines to.
    auto scene = sceneFlags.load(sceneFlags.loadOptions());
    std::fputs(describeScene(*scene).c_str(), stdout);
    return 0;
}

}  // namespace rb::cli
