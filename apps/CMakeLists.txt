# The thin CLI over the library: parsing flags, loading, running, writing.
add_executable(raybundle raybundle.cpp command_line.cpp render_command.cpp checkpoint_flags.cpp info_command.cpp compare_command.cpp converge_command.cpp plot_command.cpp convert_command.cpp merge_command.cpp cli_util.cpp)
set_target_properties(raybundle PROPERTIES UNITY_BUILD ${RB_UNITY_BUILD})
target_link_libraries(raybundle PRIVATE rb_transport rb_experiments rb_scene rb_image rb_render CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb rb_warnings)
