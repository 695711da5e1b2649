# rig_synth: the deterministic synthetic room renderer behind `rig synth` (linked by tests too).
add_library(rig_synth
  box_room.cpp
  bvh.cpp
  fisheye.cpp
  glossy_lights.cpp
  lightmap.cpp
  material.cpp
  noise.cpp
  primitive.cpp
  renderer.cpp
  room_builder.cpp
  living_room.cpp
  classroom.cpp
  room_style.cpp
  scene.cpp
  specular_finish.cpp
  sunlight.cpp
  dark_floor.cpp
  synth.cpp
)
target_link_libraries(rig_synth PUBLIC rig_core Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
