# rig_core: spherical geometry, colour, image and point-cloud I/O shared by every stage.
add_library(rig_core
  atomic_file.cpp
  checksum.cpp
  depth_normals.cpp
  color.cpp
  equirect.cpp
  helper_threads.cpp
  image_io.cpp
  normal_codec.cpp
  ply.cpp
  point_cloud.cpp
  rotate.cpp
  short_number.cpp
  stereo_geometry.cpp
)
target_link_libraries(rig_core PUBLIC
  opencv_core opencv_imgproc opencv_imgcodecs Eigen3::Eigen OpenEXR::OpenEXR PkgConfig::LIBCRYPTO)
target_include_directories(rig_core PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(rig_core PUBLIC Threads::Threads)
