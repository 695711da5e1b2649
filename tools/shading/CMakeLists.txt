# shading_quality: error of the fast shading against brute force and rig synth's ground truth.
add_executable(shading_quality shading_quality.cpp)
target_link_libraries(shading_quality PRIVATE rig_shading rig_cli)
# refine_quality: reflectance sMSE before/after refinement on rig synth folders.
add_executable(refine_quality refine_quality.cpp)
target_link_libraries(refine_quality PRIVATE rig_refine rig_shading rig_eval)
