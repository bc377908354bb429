#pragma once
// data/cornell-box.obj and .mtl, embedded into the binary at configure time
// (cornell_data.cpp.in, see CMakeLists.txt), so the `cornell` scenes load from
// any working directory.

namespace rb {

extern const char* const kCornellBoxObj;
extern const char* const kCornellBoxMtl;

}  // namespace rb
