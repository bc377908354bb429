# The scene module: the core (scene, patches, tessellation, emitters, the
# loader), formats/ (JSON, OBJ, PLY, BPT readers) and builtin/ (the scenes
# made in code). One library: the loader reads every format, and the formats
# and built-ins make the core's SceneDesc.
#
# The Cornell box data is embedded at configure time so that `raybundle render
# cornell` works from any directory; editing the data files re-runs CMake.
set(RB_CORNELL_OBJ_FILE ${PROJECT_SOURCE_DIR}/data/cornell-box.obj)
set(RB_CORNELL_MTL_FILE ${PROJECT_SOURCE_DIR}/data/cornell-box.mtl)
file(READ ${RB_CORNELL_OBJ_FILE} RB_CORNELL_OBJ)
file(READ ${RB_CORNELL_MTL_FILE} RB_CORNELL_MTL)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RB_CORNELL_OBJ_FILE} ${RB_CORNELL_MTL_FILE})
configure_file(builtin/cornell_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/cornell_data.cpp @ONLY)
# The room scene's meshes, likewise (144 KB of ASCII PLY: longer than the 64 KB
# string literal ISO C++ guarantees, which GCC and Clang accept).
set(RB_BEETHOVEN_PLY_FILE ${PROJECT_SOURCE_DIR}/data/beethoven.ply)
set(RB_TEAPOT_BPT_FILE ${PROJECT_SOURCE_DIR}/data/teapot.bpt)
file(READ ${RB_BEETHOVEN_PLY_FILE} RB_BEETHOVEN_PLY)
file(READ ${RB_TEAPOT_BPT_FILE} RB_TEAPOT_BPT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RB_BEETHOVEN_PLY_FILE} ${RB_TEAPOT_BPT_FILE})
configure_file(builtin/room_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/room_data.cpp @ONLY)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/room_data.cpp PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

rb_module(NAME scene
  SOURCES scene.cpp emitters.cpp tessellate.cpp contact_split.cpp shapes.cpp builder.cpp default_view.cpp loader.cpp scene_info.cpp scene_hash.cpp scene_size.cpp
          formats/scene_formats.cpp formats/text_file.cpp formats/json_positions.cpp formats/json_reader.cpp formats/json_scene.cpp formats/json_writer.cpp
          formats/obj_import.cpp formats/ply_reader.cpp formats/ply_import.cpp formats/bpt_reader.cpp formats/gltf_import.cpp formats/pbrt_tokenizer.cpp formats/pbrt_params.cpp formats/pbrt_materials.cpp formats/pbrt_shapes.cpp formats/pbrt_camera.cpp formats/pbrt_scene.cpp
          builtin/builtin_scenes.cpp builtin/scene_kit.cpp builtin/sphere_flake.cpp builtin/terrain.cpp
          builtin/room_scene.cpp builtin/flake_scene.cpp builtin/terrain_scene.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/cornell_data.cpp ${CMAKE_CURRENT_BINARY_DIR}/room_data.cpp
  DEPS rb_bsdf rb_geometry rb_sampling rb_core
  PRIVATE_DEPS nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF TBB::tbb
  TESTS scene_test.cpp scene_errors_test.cpp formats/formats_test.cpp formats/gltf_test.cpp formats/json_writer_test.cpp formats/pbrt_test.cpp builtin/paper_scenes_test.cpp contact_split_test.cpp default_view_test.cpp)
if(TARGET rb_scene_tests)
  target_compile_definitions(rb_scene_tests PRIVATE RB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
