#pragma once
// A fingerprint of what a render depends on in a built scene: its patches
// (after tessellation and contact cuts), materials, camera and environment.
// Checkpoints, EXR provenance and `raybundle merge` compare it to refuse
// combining runs of different scenes; it is not a cryptographic hash.

#include <cstdint>
#include <string>

namespace rb {

class Scene;

/// 64-bit FNV-1a over the scene's bytes; the same scene and build give the same value.
uint64_t sceneHash(const Scene& scene);
/// The hash as 16 lower-case hex digits, as provenance and checkpoints store it.
std::string sceneHashHex(const Scene& scene);

}  // namespace rb
