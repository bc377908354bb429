# owned by the scene module; see cmake/RbModule.cmake
