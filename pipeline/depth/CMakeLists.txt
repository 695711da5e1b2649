# rig_depth: dense depth from the rectified top/bottom pair (census SGM, StereoSGBM baseline).
add_library(rig_depth
  census.cpp
  depth_estimation.cpp
  depth_fill.cpp
  depth_preview.cpp
  sgbm_baseline.cpp
  sgm.cpp
  speckles.cpp
  subpixel.cpp
)
target_link_libraries(rig_depth PUBLIC rig_core opencv_calib3d opencv_imgproc)
# Census costs are popcounts: without this x86-64 builds call a slow library routine (ARM64
# has a native instruction already).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(rig_depth PRIVATE -mpopcnt)
endif()
