#pragma once
// Entry point for every way a user names a scene: a built-in name
// ("cornell", "furnace", optionally with parameters as
// "furnace:albedo=0.5,emission=0.5") or a file in one of the formats of the
// format table (formats/scene_formats.h: JSON, OBJ, PLY, BPT, glTF, pbrt).
// Errors are InputError with file, line and field.

#include "rb/core/parameters.h"
#include "rb/scene/scene.h"
#include "rb/scene/scene_desc.h"
#include "rb/scene/scene_size.h"

#include <functional>
#include <memory>
#include <string>

namespace rb {

struct LoadOptions {
    /// Subdivide uniformly until there are about this many patches (0: as modelled).
    int targetPatches = 0;
    /// Subdivide until no patch edge is longer than this, in scene units (0: off).
    float maxPatchEdge = 0;
    /// When neither of the above nor the scene's own render hints ask for a
    /// tessellation, refine a scene modelled with fewer than a quarter of this
    /// many triangles to about this many patches (0: off). The ray-bundle method sets it: its radiance is constant
    /// per patch, so the 32 triangles of the Cornell box as modelled are too few.
    int minimumPatches = 0;
    /// Unless maxPatchEdge is given: no patch edge longer than this fraction of
    /// the scene's bounding diameter (0: off). Like minimumPatches, a setting
    /// of the ray-bundle method.
    float maxEdgeFraction = 0;
    /// Cut the patches that run under another object along its outline
    /// (contact_split.h), so that no patch mixes a buried part with a lit one.
    /// Off by default, like minimumPatches: the ray-bundle method turns it on,
    /// a point-sampling method never sees the buried parts.
    bool splitContacts = false;
    /// Override the camera's resolution (0: keep).
    int width = 0, height = 0;
    /// Called with the scene's size after the tessellation is planned and
    /// before anything is made: a non-empty answer (why it will not fit in
    /// memory, core/memory.h) is thrown as an InputError at the scene file.
    std::function<std::string(const SceneSize&)> memoryCheck;
};

/// What a built scene holds per patch: the Patch (96 B), Embree's index
/// buffer and BVH (it reads the vertices in the Patch) and the emitter tables;
/// measured as about 202 B at 2M patches (docs/reliability.md), rounded up.
inline constexpr double kSceneBytesPerPatch = 224;

std::unique_ptr<Scene> loadScene(const std::string& nameOrPath, const LoadOptions& options = {});

/// The scene as read, before it is built (no tessellation, no default camera):
/// what `raybundle convert` writes out.
SceneDesc loadSceneDesc(const std::string& nameOrPath);

/// The render block of a JSON scene file as parameters (parseRenderParameters);
/// empty for every other scene. Reads the file, so call it before loadScene.
ParameterSet loadRenderParameters(const std::string& nameOrPath);

/// `raybundle convert`: the scene as a JSON scene's text (formats/json_writer.h),
/// seen by the camera the renderer would use (the file's, or the default
/// view) and with the file's render block; the reader's warnings are
/// appended to `warnings`.
std::string sceneAsJson(const std::string& nameOrPath, std::vector<std::string>& warnings);

/// Names accepted by loadScene() without a file.
std::vector<std::string> builtinSceneNames();

}  // namespace rb
