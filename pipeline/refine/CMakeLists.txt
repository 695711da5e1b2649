# rig_refine: refinement of reflectance and shading (TV-L1 + smooth shading energy), and the
# gloss correction of its reflectance from the two cameras' disagreement.
add_library(rig_refine
  refine.cpp
  gloss_correction.cpp
)
target_link_libraries(rig_refine PUBLIC rig_core Threads::Threads opencv_imgproc)
