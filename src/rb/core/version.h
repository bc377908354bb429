#pragma once
// The project's version, from CMake's project(VERSION), for the provenance
// that images carry (image/provenance.h).

namespace rb {

/// "0.1.0"
const char* projectVersion();

}  // namespace rb
