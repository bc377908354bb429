#include "cli_util.h"

#include "rb/core/error.h"
#include "rb/scene/formats/scene_formats.h"
#include "rb/core/text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <unistd.h>

namespace rb::cli {

// Fail before rendering, not after an hour of it.
void checkOutputPath(const std::string& flag, const std::string& path, const std::string& extension) {
    namespace fs = std::filesystem;
    fs::path p(path);
    if (p.extension() != extension)
        throw InputError(FileLoc{path}, flag + ": the file name must end in " + extension);
    fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError(FileLoc{path}, flag + ": cannot write output: folder '" + dir.string() + "' does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
        throw InputError(FileLoc{path}, flag + ": cannot write output: folder '" + dir.string() + "' is not writable");
}


void requireFinite(const std::string& flag, double value, double lo) {
    if (!std::isfinite(value) || value < lo) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g", value);
        throw InputError(flag + ": " + buf + " is not a finite number >= " + std::to_string(int(lo)));
    }
}

std::string commandLineText(int argc, const char* const* argv) {
    std::string line;
    for (int i = 0; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool plain = !arg.empty() && arg.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                                 "0123456789_./:=,+-") == std::string::npos;
        std::string quoted = "'";
        for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
        line += (i ? " " : "") + (plain ? arg : quoted + "'");
    }
    return line;
}

LoadOptions SceneFlags::loadOptions() const {
    LoadOptions o;
    if (patches < 0) throw InputError("--patches: must be >= 0, got " + std::to_string(patches));
    requireFinite("--max-edge", maxEdge, 0);
    o.targetPatches = patches;
    o.maxPatchEdge = float(maxEdge);
    if (maxEdgeFraction >= 0 || std::isnan(maxEdgeFraction)) {
        if (!(maxEdgeFraction <= 1)) throw InputError("--max-edge-fraction: must be in [0, 1]");
        o.maxEdgeFraction = float(maxEdgeFraction);
    }
    if (!resolution.empty()) {
        // Digits only, each side parsed in full: sscanf's %d wrapped 4294967328 to 32.
        const size_t x = resolution.find('x');
        const auto side = [&](const std::string& text) {
            int v = 0;
            const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
            const bool ok = !text.empty() && ec == std::errc() && end == text.data() + text.size() && v >= 1 && v <= 16384;
            return ok ? v : 0;
        };
        const int w = x == std::string::npos ? 0 : side(resolution.substr(0, x));
        const int h = x == std::string::npos ? 0 : side(resolution.substr(x + 1));
        if (w == 0 || h == 0)
            throw InputError("--resolution: \"" + resolution + "\" is not WxH with 1 <= W, H <= 16384");
        o.width = w;
        o.height = h;
    }
    return o;
}

LoadOptions SceneFlags::loadOptionsFor(const Method& method) const {
    LoadOptions o = loadOptions();
    if (method.prepareScene) method.prepareScene(o, /*edgeFractionGiven=*/maxEdgeFraction >= 0);
    if (flagGiven(m_app, "--split-contacts")) o.splitContacts = splitContacts;
    return o;
}

std::unique_ptr<Scene> SceneFlags::load(const LoadOptions& options) const {
    auto loaded = loadScene(scene, options);
    printWarnings(loaded->warnings());
    return loaded;
}

void printWarnings(const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings) std::fprintf(stderr, "raybundle: %s\n", w.c_str());
}

ParameterSet ParameterFlags::given() const {
    ParameterSet set;
    for (const auto& [name, text] : m_text)
        if (flagGiven(m_app, "--" + name)) set.set(name, text, ParameterOrigin::commandLine());
    return set;
}

}  // namespace rb::cli
