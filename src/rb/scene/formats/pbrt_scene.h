#pragma once
// A reader for the common subset of the pbrt-v4 scene format
// (https://pbrt.org/fileformat-v4), following pbrt-v4's own parser and scene
// builder (src/pbrt/parser.cpp, scene.cpp) for every convention: matrix order,
// camera handedness, field of view, surface orientation, parameter defaults.
//
// Supported: the transform directives, AttributeBegin/End (TransformBegin/End
// with a warning), ReverseOrientation, Include/Import, CoordinateSystem /
// CoordSysTransform, Camera "perspective", Film resolution, the shapes
// trianglemesh, plymesh, bilinearmesh and (full) sphere, the materials
// diffuse, conductor, dielectric and coateddiffuse (approximated by Phong),
// MakeNamedMaterial/NamedMaterial/Material, AreaLightSource "diffuse" and a
// uniform LightSource "infinite". Render settings that do not change the
// image's expected value (Sampler, Integrator, PixelFilter, ...) are ignored
// with a warning in SceneDesc::warnings; everything else that cannot be
// rendered as pbrt-v4 renders it is an InputError at its file:line:col.
//
// The image is pbrt-v4's, not its mirror image: pbrt's camera space is
// left-handed, so a camera whose raster +x is not our right (forward x up)
// gets the whole world reflected through the plane of its position, forward
// and up directions (see pbrt_camera.cpp).

#include "rb/scene/scene_desc.h"

#include <string>

namespace rb {

/// Parses a pbrt-v4 scene. `path` labels the text in messages, and its
/// directory is where relative Include/Import and plymesh file names are
/// looked up (pbrt-v4 resolves them against the main file's directory, not
/// the including file's: SetSearchDirectory() in src/pbrt/util/file.cpp).
/// Throws InputError ("file:line:col: error: Directive ...: problem").
SceneDesc parsePbrtScene(const std::string& path, const std::string& text);

}  // namespace rb
