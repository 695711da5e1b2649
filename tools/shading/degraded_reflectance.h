// A realistic imperfect starting reflectance for refinement experiments: what a network leaves.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace rig::shading {

// Ground-truth reflectance (CV_32FC3, linear [0, 1]) blurred (Gaussian, sigma = blurPixels),
// with a low-frequency leak of the shading (relative luminance of shading blurred to sigma =
// H/16, raised to leakPower) and Gaussian noise of noiseSigma, clamped to [0, 1]. Deterministic
// for a seed.
inline cv::Mat degradedReflectance(const cv::Mat& reflectance, const cv::Mat& shading,
                                   uint64_t seed, double blurPixels = 2.0, double leakPower = 0.3,
                                   double noiseSigma = 0.03) {
  cv::Mat blurred;
  cv::GaussianBlur(reflectance, blurred, cv::Size(0, 0), blurPixels, blurPixels,
                   cv::BORDER_REFLECT);
  cv::Mat luminance;
  cv::cvtColor(shading, luminance, cv::COLOR_RGB2GRAY);
  cv::GaussianBlur(luminance, luminance, cv::Size(0, 0), reflectance.rows / 16.0,
                   reflectance.rows / 16.0, cv::BORDER_REFLECT);
  luminance = cv::max(luminance, 1e-6);
  luminance /= cv::mean(luminance)[0];
  cv::pow(luminance, leakPower, luminance);
  cv::Mat leak;
  cv::cvtColor(luminance, leak, cv::COLOR_GRAY2RGB);
  cv::Mat out = blurred.mul(leak);
  cv::Mat noise(out.size(), CV_32FC3);
  cv::RNG random(seed);
  random.fill(noise, cv::RNG::NORMAL, 0.0, noiseSigma);
  out += noise;
  return cv::min(cv::max(out, 0.0), 1.0);
}

}  // namespace rig::shading
