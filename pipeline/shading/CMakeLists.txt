# rig_shading: diffuse shading of every pixel from the near-field light, and normals from depth.
add_library(rig_shading
  sh_lighting.cpp
  exact_shading.cpp
  shading_map.cpp
  floor_reflection.cpp
)
target_link_libraries(rig_shading PUBLIC rig_envlight rig_core Threads::Threads)
target_compile_options(rig_shading PRIVATE -fno-math-errno)
