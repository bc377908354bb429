# owned by the bsdf module; see cmake/RbModule.cmake
