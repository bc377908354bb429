# owned by the image module; see cmake/RbModule.cmake
