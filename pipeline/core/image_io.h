// Reading and writing images: OpenEXR float maps, 8-bit PNG, with RGB channel order in memory.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace rig {

// In memory, 3-channel images are RGB (not OpenCV's BGR); these functions convert at the file
// boundary. All writers go through writeAtomically().

// Float EXR: CV_32FC1 is stored as channel "Y", CV_32FC3 as "R", "G", "B". ZIP by default;
// None for dense noisy float planes (normals, reflectance, shading), which ZIP shrinks by only
// 3-5 % at ~0.15 s CPU per 512x1024 RGB map (measured), a third of a results folder's writing.
enum class ExrCompression { Zip, None };
void writeExr(const std::string& path, const cv::Mat& image,
              ExrCompression compression = ExrCompression::Zip);
// Reads a float EXR with channel Y or R,G,B (half or float) into CV_32FC1 or CV_32FC3.
// Throws rig::Error naming the file when it is missing, corrupt or has other channels.
cv::Mat readExr(const std::string& path);

// 8-bit PNG, 1 or 3 (RGB) or 4 (RGBA, alpha dropped on read) channels.
void writePng(const std::string& path, const cv::Mat& image);
// Returns CV_8UC3 RGB (grey and RGBA files are converted) or CV_8UC1 if `grey`. Reads PNG and
// JPEG (the camera's own stills) only; anything else (an EXR, a TIFF) throws rig::Error naming it.
cv::Mat readPng(const std::string& path, bool grey = false);

// Reads an image as linear float RGB: EXR as is, 8-bit files sRGB-decoded.
cv::Mat readLinearRgb(const std::string& path);

// Writes `image` by extension: .exr float, .png 8-bit (float input is sRGB-encoded from linear).
void writeImage(const std::string& path, const cv::Mat& image);

}  // namespace rig
