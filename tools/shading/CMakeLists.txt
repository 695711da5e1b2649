# shading_quality: error of the fast shading against brute force and rig synth's ground truth.
add_executable(shading_quality shading_quality.cpp)
target_link_libraries(shading_quality PRIVATE rig_shading)
