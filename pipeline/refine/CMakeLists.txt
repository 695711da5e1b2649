# rig_refine: refinement of reflectance and shading (TV-L1 + smooth shading energy), and the
# gloss correction of its reflectance from the two cameras' disagreement, and the plane
# flattening of its slow variation on the room's planes.
add_library(rig_refine
  refine.cpp
  gloss_correction.cpp
  plane_flattening.cpp
)
target_link_libraries(rig_refine PUBLIC rig_core rig_normals Threads::Threads opencv_imgproc)
