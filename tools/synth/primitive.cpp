// Ray hits and surface parameterisation of the analytic primitives.
#include "tools/synth/primitive.h"

#include <algorithm>
#include <cmath>

namespace rig::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Local half extents of the box that encloses the primitive.
Eigen::Vector3d localExtent(const Primitive& p) {
  switch (p.shape) {
    case Shape::Quad:
      return {p.half.x(), p.half.y(), 0.0};
    case Shape::Box:
      return p.half;
    case Shape::Cylinder:
      return {p.half.x(), p.half.y(), p.half.x()};
    case Shape::Sphere:
      return Eigen::Vector3d::Constant(p.half.x());
  }
  return p.half;
}

bool inRange(double t, double low, double high) {
  return t > low && t < high;
}

// Fills patch, st and local point of a hit from its local point; returns false if degenerate.
void parameterise(const Primitive& p, const Eigen::Vector3d& q, Hit& hit, Eigen::Vector3d& n) {
  const Eigen::Vector3d& h = p.half;
  switch (p.shape) {
    case Shape::Quad:
      hit.patch = 0;
      hit.st = {(q.x() / h.x() + 1.0) * 0.5, (q.y() / h.y() + 1.0) * 0.5};
      n = {0.0, 0.0, 1.0};
      break;
    case Shape::Box: {
      int axis = 0;
      double best = -1.0;
      for (int a = 0; a < 3; ++a) {
        const double r = std::fabs(q[a]) / h[a];
        if (r > best) best = r, axis = a;
      }
      const int b = (axis + 1) % 3, c = (axis + 2) % 3;
      const bool positive = q[axis] > 0.0;
      hit.patch = axis * 2 + (positive ? 1 : 0);
      hit.st = {(q[b] / h[b] + 1.0) * 0.5, (q[c] / h[c] + 1.0) * 0.5};
      n = Eigen::Vector3d::Zero();
      n[axis] = positive ? 1.0 : -1.0;
      break;
    }
    case Shape::Cylinder: {
      const double r = h.x();
      const double radial = std::hypot(q.x(), q.z());
      const double capness = std::fabs(q.y()) / h.y();
      if (capness >= 1.0 - 1e-9 && radial <= r * (1.0 + 1e-9) && capness >= radial / r) {
        hit.patch = q.y() < 0.0 ? 1 : 2;
        hit.st = {(q.x() / r + 1.0) * 0.5, (q.z() / r + 1.0) * 0.5};
        n = {0.0, q.y() < 0.0 ? -1.0 : 1.0, 0.0};
      } else {
        hit.patch = 0;
        hit.st = {std::atan2(q.z(), q.x()) / (2.0 * kPi) + 0.5, (q.y() / h.y() + 1.0) * 0.5};
        n = Eigen::Vector3d(q.x(), 0.0, q.z()) / std::max(radial, 1e-12);
      }
      break;
    }
    case Shape::Sphere: {
      const double r = h.x();
      hit.patch = 0;
      hit.st = {std::atan2(q.x(), q.z()) / (2.0 * kPi) + 0.5,
                std::asin(std::clamp(q.y() / r, -1.0, 1.0)) / kPi + 0.5};
      n = q / r;
      break;
    }
  }
  hit.st = hit.st.cwiseMax(0.0).cwiseMin(1.0);
}

// Smallest root of a t^2 + 2 b t + c = 0 in (low, high), trying the near root first.
bool quadraticHit(double a, double b, double c, double low, double high, double& t,
                  double& tOther) {
  const double disc = b * b - a * c;
  if (disc < 0.0 || a <= 0.0) return false;
  const double s = std::sqrt(disc);
  t = (-b - s) / a;
  tOther = (-b + s) / a;
  return inRange(t, low, high) || inRange(tOther, low, high);
}

}  // namespace

int Primitive::patchCount() const {
  switch (shape) {
    case Shape::Quad:
    case Shape::Sphere:
      return 1;
    case Shape::Box:
      return 6;
    case Shape::Cylinder:
      return 3;
  }
  return 1;
}

void Primitive::bounds(Eigen::Vector3d& low, Eigen::Vector3d& high) const {
  const Eigen::Vector3d extent = rotation.cwiseAbs() * localExtent(*this);
  low = centre - extent;
  high = centre + extent;
}

Eigen::Vector2d Primitive::patchSize(int patch) const {
  switch (shape) {
    case Shape::Quad:
      return {2.0 * half.x(), 2.0 * half.y()};
    case Shape::Box: {
      const int axis = patch / 2;
      return {2.0 * half[(axis + 1) % 3], 2.0 * half[(axis + 2) % 3]};
    }
    case Shape::Cylinder:
      if (patch == 0) return {2.0 * kPi * half.x(), 2.0 * half.y()};
      return {2.0 * half.x(), 2.0 * half.x()};
    case Shape::Sphere:
      return {2.0 * kPi * half.x(), kPi * half.x()};
  }
  return {1.0, 1.0};
}

bool Primitive::patchWrapsS(int patch) const {
  return (shape == Shape::Cylinder && patch == 0) || shape == Shape::Sphere;
}

void Primitive::patchPoint(int patch, double s, double t, Eigen::Vector3d& q,
                           Eigen::Vector3d& n) const {
  const Eigen::Vector3d& h = half;
  switch (shape) {
    case Shape::Quad:
      q = {(2.0 * s - 1.0) * h.x(), (2.0 * t - 1.0) * h.y(), 0.0};
      n = {0.0, 0.0, 1.0};
      return;
    case Shape::Box: {
      const int axis = patch / 2, b = (axis + 1) % 3, c = (axis + 2) % 3;
      const double sign = patch % 2 ? 1.0 : -1.0;
      q[axis] = sign * h[axis];
      q[b] = (2.0 * s - 1.0) * h[b];
      q[c] = (2.0 * t - 1.0) * h[c];
      n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      return;
    }
    case Shape::Cylinder: {
      if (patch == 0) {
        const double angle = (s - 0.5) * 2.0 * kPi;
        n = {std::cos(angle), 0.0, std::sin(angle)};
        q = {h.x() * n.x(), (2.0 * t - 1.0) * h.y(), h.x() * n.z()};
      } else {
        const double sign = patch == 1 ? -1.0 : 1.0;
        q = {(2.0 * s - 1.0) * h.x(), sign * h.y(), (2.0 * t - 1.0) * h.x()};
        n = {0.0, sign, 0.0};
      }
      return;
    }
    case Shape::Sphere: {
      const double lon = (s - 0.5) * 2.0 * kPi, lat = (t - 0.5) * kPi;
      n = {std::cos(lat) * std::sin(lon), std::sin(lat), std::cos(lat) * std::cos(lon)};
      q = h.x() * n;
      return;
    }
  }
}

bool Primitive::contains(const Eigen::Vector3d& point, double margin) const {
  const Eigen::Vector3d q = rotation.transpose() * (point - centre);
  switch (shape) {
    case Shape::Quad:
      return false;
    case Shape::Box:
      return (q.cwiseAbs() - half).maxCoeff() < margin;
    case Shape::Cylinder:
      return std::hypot(q.x(), q.z()) < half.x() + margin && std::fabs(q.y()) < half.y() + margin;
    case Shape::Sphere:
      return q.norm() < half.x() + margin;
  }
  return false;
}

std::optional<Hit> intersect(const Primitive& p, const Ray& ray, double low, double high) {
  const Eigen::Vector3d o = p.rotation.transpose() * (ray.origin - p.centre);
  const Eigen::Vector3d d = p.rotation.transpose() * ray.direction;
  const Eigen::Vector3d& h = p.half;
  double t = -1.0;
  switch (p.shape) {
    case Shape::Quad: {
      if (std::fabs(d.z()) < 1e-12) return std::nullopt;
      t = -o.z() / d.z();
      if (!inRange(t, low, high)) return std::nullopt;
      const Eigen::Vector3d q = o + t * d;
      if (std::fabs(q.x()) > h.x() || std::fabs(q.y()) > h.y()) return std::nullopt;
      break;
    }
    case Shape::Box: {
      double tNear = -1e300, tFar = 1e300;
      for (int a = 0; a < 3; ++a) {
        if (std::fabs(d[a]) < 1e-15) {
          if (std::fabs(o[a]) > h[a]) return std::nullopt;
          continue;
        }
        const double inv = 1.0 / d[a];
        double t0 = (-h[a] - o[a]) * inv, t1 = (h[a] - o[a]) * inv;
        if (t0 > t1) std::swap(t0, t1);
        tNear = std::max(tNear, t0);
        tFar = std::min(tFar, t1);
      }
      if (tNear > tFar) return std::nullopt;
      t = inRange(tNear, low, high) ? tNear : tFar;
      if (!inRange(t, low, high)) return std::nullopt;
      break;
    }
    case Shape::Cylinder: {
      const double r = h.x();
      double best = high;
      double t0, t1;
      if (quadraticHit(d.x() * d.x() + d.z() * d.z(), o.x() * d.x() + o.z() * d.z(),
                       o.x() * o.x() + o.z() * o.z() - r * r, low, high, t0, t1)) {
        for (double c : {t0, t1}) {
          if (inRange(c, low, best) && std::fabs(o.y() + c * d.y()) <= h.y()) best = c;
        }
      }
      if (std::fabs(d.y()) > 1e-15) {
        for (double capY : {-h.y(), h.y()}) {
          const double c = (capY - o.y()) / d.y();
          if (!inRange(c, low, best)) continue;
          const double x = o.x() + c * d.x(), z = o.z() + c * d.z();
          if (x * x + z * z <= r * r) best = c;
        }
      }
      if (!(best < high)) return std::nullopt;
      t = best;
      break;
    }
    case Shape::Sphere: {
      const double r = h.x();
      double t0, t1;
      if (!quadraticHit(1.0, o.dot(d), o.squaredNorm() - r * r, low, high, t0, t1)) {
        return std::nullopt;
      }
      t = inRange(t0, low, high) ? t0 : t1;
      break;
    }
  }
  Hit hit;
  hit.distance = t;
  hit.localPoint = o + t * d;
  Eigen::Vector3d localNormal =
      Eigen::Vector3d::Zero();  // set by parameterise(); GCC 12 on aarch64 cannot see it
  parameterise(p, hit.localPoint, hit, localNormal);
  hit.point = ray.origin + t * ray.direction;
  hit.normal = p.rotation * localNormal;
  return hit;
}

}  // namespace rig::synth
