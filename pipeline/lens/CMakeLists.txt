# rig_lens: fisheye lens geometry (Kannala-Brandt), the model that calibration/ fits.
add_library(rig_lens fisheye_lens.cpp stitch_maps.cpp)
target_link_libraries(rig_lens PUBLIC rig_core opencv_core opencv_imgproc Eigen3::Eigen)
