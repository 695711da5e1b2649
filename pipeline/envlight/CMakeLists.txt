# rig_envlight: the near-field environment light and illumination maps at any point.
add_library(rig_envlight
  near_field_light.cpp
  nearest_fill.cpp
  sh_irradiance.cpp
  map_sampling.cpp
)
target_link_libraries(rig_envlight PUBLIC rig_core)
# Without errno bookkeeping std::sqrt is one instruction, so the per-light loop vectorises.
target_compile_options(rig_envlight PRIVATE -fno-math-errno)
