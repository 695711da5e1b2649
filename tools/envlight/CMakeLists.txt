# envlight_quality: illumination-map PSNR against rig synth probes (for the README table).
add_executable(envlight_quality envlight_quality.cpp)
target_link_libraries(envlight_quality PRIVATE rig_envlight rig_eval rig_cli nlohmann_json::nlohmann_json)
