#include "cli_util.h"

#include "rb/core/error.h"

#include <cmath>
#include <cstdio>

namespace rb::cli {

void SceneFlags::add(CLI::App& app) {
    app.add_option("scene", scene, "Built-in name (cornell, cornell-glossy, furnace[:albedo=A,emission=E]), "
                                   "a .json scene or an .obj file")
        ->required();
    app.add_option("--resolution", resolution, "Image size WxH, overriding the camera's");
    app.add_option("--patches", patches, "Subdivide uniformly to about N patches");
    app.add_option("--max-edge", maxEdge, "Subdivide until no patch edge is longer than this (scene units)");
}

void requireFinite(const std::string& flag, double value, double lo) {
    if (!std::isfinite(value) || value < lo) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g", value);
        throw InputError(flag + ": " + buf + " is not a finite number >= " + std::to_string(int(lo)));
    }
}

LoadOptions SceneFlags::loadOptions() const {
    LoadOptions o;
    if (patches < 0) throw InputError("--patches: must be >= 0, got " + std::to_string(patches));
    requireFinite("--max-edge", maxEdge, 0);
    o.targetPatches = patches;
    o.maxPatchEdge = float(maxEdge);
    if (!resolution.empty()) {
        int w = 0, h = 0;
        char extra = 0;
        if (std::sscanf(resolution.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0 || w > 16384 ||
            h > 16384)
            throw InputError("--resolution: \"" + resolution + "\" is not WxH with 1 <= W, H <= 16384");
        o.width = w;
        o.height = h;
    }
    return o;
}

}  // namespace rb::cli
