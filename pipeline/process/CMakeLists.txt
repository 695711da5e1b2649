# rig_process: the whole pipeline on one capture pair, and the writer of its results folder.
add_library(rig_process
  contact_sheet.cpp
  process.cpp
  process_parameters.cpp
  result_writer.cpp
)
target_link_libraries(rig_process PUBLIC
  rig_depth rig_envlight rig_insert rig_rnnet rig_normals rig_shading rig_refine rig_core
  nlohmann_json::nlohmann_json)
