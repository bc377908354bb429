# Modules in dependency order; each folder's CMakeLists.txt calls rb_module().
add_subdirectory(core)
add_subdirectory(sampling)
add_subdirectory(bsdf)
add_subdirectory(geometry)
add_subdirectory(image)
add_subdirectory(scene)
add_subdirectory(transport)
add_subdirectory(render)
