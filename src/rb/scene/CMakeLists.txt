# owned by the scene module; see cmake/RbModule.cmake
#
# The Cornell box data is embedded at configure time so that `raybundle render
# cornell` works from any directory; editing the data files re-runs CMake.
set(RB_CORNELL_OBJ_FILE ${PROJECT_SOURCE_DIR}/data/cornell-box.obj)
set(RB_CORNELL_MTL_FILE ${PROJECT_SOURCE_DIR}/data/cornell-box.mtl)
file(READ ${RB_CORNELL_OBJ_FILE} RB_CORNELL_OBJ)
file(READ ${RB_CORNELL_MTL_FILE} RB_CORNELL_MTL)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RB_CORNELL_OBJ_FILE} ${RB_CORNELL_MTL_FILE})
configure_file(cornell_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/cornell_data.cpp @ONLY)
# The room scene's meshes, likewise (144 KB of ASCII PLY: longer than the 64 KB
# string literal ISO C++ guarantees, which GCC and Clang accept).
set(RB_BEETHOVEN_PLY_FILE ${PROJECT_SOURCE_DIR}/data/beethoven.ply)
set(RB_TEAPOT_BPT_FILE ${PROJECT_SOURCE_DIR}/data/teapot.bpt)
file(READ ${RB_BEETHOVEN_PLY_FILE} RB_BEETHOVEN_PLY)
file(READ ${RB_TEAPOT_BPT_FILE} RB_TEAPOT_BPT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RB_BEETHOVEN_PLY_FILE} ${RB_TEAPOT_BPT_FILE})
configure_file(room_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/room_data.cpp @ONLY)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/room_data.cpp PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

rb_module(NAME scene
  SOURCES scene.cpp emitters.cpp text_file.cpp tessellate.cpp contact_split.cpp shapes.cpp ply_reader.cpp ply_import.cpp bpt_reader.cpp obj_import.cpp
          builder.cpp builtin_scenes.cpp loader.cpp scene_info.cpp
          json_positions.cpp json_reader.cpp json_scene.cpp
          scene_kit.cpp sphere_flake.cpp terrain.cpp room_scene.cpp flake_scene.cpp terrain_scene.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/cornell_data.cpp ${CMAKE_CURRENT_BINARY_DIR}/room_data.cpp
  DEPS rb_bsdf rb_geometry rb_sampling rb_core
  PRIVATE_DEPS nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TBB::tbb
  TESTS scene_test.cpp scene_errors_test.cpp formats_test.cpp paper_scenes_test.cpp contact_split_test.cpp)
if(TARGET rb_scene_tests)
  target_compile_definitions(rb_scene_tests PRIVATE RB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
