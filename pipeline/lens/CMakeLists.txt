# rig_lens: fisheye lens geometry (Kannala-Brandt), the model that calibration/ fits.
add_library(rig_lens fisheye_lens.cpp)
target_link_libraries(rig_lens PUBLIC Eigen3::Eigen)
