# rig_cli: option parsing shared by the `rig` subcommands.
add_library(rig_cli options.cpp)
target_link_libraries(rig_cli PUBLIC opencv_core Eigen3::Eigen)
