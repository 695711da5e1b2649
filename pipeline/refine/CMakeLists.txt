# rig_refine: refinement of reflectance and shading (TV-L1 + smooth shading energy).
add_library(rig_refine
  refine.cpp
)
target_link_libraries(rig_refine PUBLIC rig_core Threads::Threads)
