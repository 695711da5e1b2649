// The baseline matcher: OpenCV's StereoSGBM on the transposed pair, seam padded by wrapping.
#include "pipeline/depth/sgbm_baseline.h"

#include <opencv2/calib3d.hpp>

namespace rig::depth {

cv::Mat sgbmDisparity(const cv::Mat& topT, const cv::Mat& bottomT, int disparities) {
  CV_Assert(topT.size() == bottomT.size() && topT.type() == bottomT.type());
  // Rows of the transposed pair are longitudes: wrapped rows above and below let StereoSGBM's
  // vertical paths and blocks see across the seam.
  const int pad = std::min(32, topT.rows);
  cv::Mat topPadded, bottomPadded;
  cv::copyMakeBorder(topT, topPadded, pad, pad, 0, 0, cv::BORDER_WRAP);
  cv::copyMakeBorder(bottomT, bottomPadded, pad, pad, 0, 0, cv::BORDER_WRAP);
  // Tuned by hand on the lrg360 synthetic scenes: a 5x5 block, the usual 8/32 penalties per
  // channel and block pixel, a 10% uniqueness margin, one-pixel top/bottom agreement and
  // speckle removal.
  constexpr int block = 5;
  const int channels = topT.channels();
  auto sgbm = cv::StereoSGBM::create(0, disparities, block, 8 * channels * block * block,
                                     32 * channels * block * block, 1, 63, 10, 100, 2,
                                     cv::StereoSGBM::MODE_SGBM);
  cv::Mat fixedPoint;
  sgbm->compute(topPadded, bottomPadded, fixedPoint);
  cv::Mat disparity;
  fixedPoint(cv::Rect(0, pad, topT.cols, topT.rows)).convertTo(disparity, CV_32F, 1.0 / 16.0);
  // StereoSGBM marks "none" as minDisparity - 1 = -1; zero disparity has no finite depth.
  disparity.setTo(-1.f, disparity <= 0.f);
  return disparity;
}

}  // namespace rig::depth
