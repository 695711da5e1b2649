# rig_insert: virtual mirror / diffuse spheres rendered into the top image (AR demonstration).
add_library(rig_insert sphere_insert.cpp)
target_link_libraries(rig_insert PUBLIC rig_envlight rig_core)
