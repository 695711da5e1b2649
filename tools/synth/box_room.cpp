// The analytic box room (see box_room.h): each pixel's ray meets the nearest of six planes.
#include "tools/synth/box_room.h"

#include <Eigen/Core>

#include "pipeline/core/equirect.h"

namespace rig::synth {

BoxRoom boxRoom(int rows) {
  const Equirect grid(2 * rows, rows);
  BoxRoom room{cv::Mat(rows, 2 * rows, CV_32F), cv::Mat(rows, 2 * rows, CV_32FC3),
               cv::Mat(rows, 2 * rows, CV_8U), cv::Mat(rows, 2 * rows, CV_32FC3)};
  // Per BoxSurface: the axis its normal lies on and the plane's coordinate along it.
  const double planes[6][2] = {{0, 2.0}, {0, -2.0}, {2, 2.5}, {2, -2.5}, {1, 1.5}, {1, -1.2}};
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < 2 * rows; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      double best = 1e9;
      int which = 0;
      for (int p = 0; p < 6; ++p) {
        const double along = d[static_cast<int>(planes[p][0])];
        if (along * planes[p][1] <= 0) continue;
        const double t = planes[p][1] / along;
        if (t < best) {
          best = t;
          which = p;
        }
      }
      cv::Vec3f n(0, 0, 0);
      n[static_cast<int>(planes[which][0])] = planes[which][1] > 0 ? -1.f : 1.f;
      const Eigen::Vector3d x = d * best;
      room.depth.at<float>(v, u) = static_cast<float>(best);
      room.normal.at<cv::Vec3f>(v, u) = n;
      room.surface.at<uchar>(v, u) = static_cast<uchar>(which);
      room.points.at<cv::Vec3f>(v, u) = cv::Vec3f(
          static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z()));
    }
  }
  return room;
}

}  // namespace rig::synth
