#pragma once
// data/beethoven.ply and data/teapot.bpt, embedded at configure time
// (room_data.cpp.in, see CMakeLists.txt), so the `room` scene loads from any
// working directory.

namespace rb {

extern const char* const kBeethovenPly;
extern const char* const kTeapotBpt;

}  // namespace rb
