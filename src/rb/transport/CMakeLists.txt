# One folder per transport operator (STYLE §1); methods.cpp is the name table.
add_subdirectory(path_tracer)
add_subdirectory(bundle)
add_subdirectory(light)
