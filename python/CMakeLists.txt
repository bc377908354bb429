# `import raybundle` (pybind11): a module over the same library as the CLI.
# Built by default; tests run with pytest under CTest (label unit).
find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

# NO_EXTRAS: no -flto, which would recompile only this file (the libraries
# are not LTO objects) and warn of serial LTRANS jobs at every link.
pybind11_add_module(raybundle_python NO_EXTRAS raybundle_module.cpp)
set_target_properties(raybundle_python PROPERTIES OUTPUT_NAME raybundle)
target_link_libraries(raybundle_python PRIVATE rb_transport rb_scene rb_image rb_render TBB::tbb rb_warnings)

if(RB_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES LABELS "unit;python"
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:raybundle_python>;RB_CLI=$<TARGET_FILE:raybundle>;RB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_dependencies(rb_slow_suite raybundle_python raybundle)
endif()
