# owned by the render module; see cmake/RbModule.cmake
