# rig_eval: the metrics of DESIGN.md, finding the evaluation layouts, and the report of `rig eval`.
add_library(rig_eval
  evaluate.cpp
  layout.cpp
  metrics.cpp
  report.cpp
  surface_split.cpp
)
target_link_libraries(rig_eval PUBLIC rig_core PRIVATE nlohmann_json::nlohmann_json)
