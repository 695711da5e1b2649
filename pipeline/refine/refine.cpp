// Block-coordinate descent for the refinement energy: closed-form s, Chambolle-Pock R, PCG S.
#include "pipeline/refine/refine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "pipeline/core/error.h"
#include "pipeline/core/parallel_for.h"

namespace rig::refine {

namespace {

// Rows per parallel chunk; reductions keep one partial sum per chunk, added in order, so results
// do not depend on the thread count.
constexpr int kRowChunk = 16;

using Plane = std::vector<float>;

struct Grid {
  int w = 0, h = 0, threads = 1;
  size_t size() const { return static_cast<size_t>(w) * h; }

  template <typename Body>
  void rows(const Body& body) const {
    parallelRanges(h, threads, kRowChunk, [&](int v0, int v1) {
      for (int v = v0; v < v1; ++v) body(v);
    });
  }
  // Sum over rows of body(v) (a double per row), deterministic.
  template <typename Body>
  double sum(const Body& body) const {
    std::vector<double> partial((h + kRowChunk - 1) / kRowChunk, 0.0);
    parallelRanges(h, threads, kRowChunk, [&](int v0, int v1) {
      double s = 0;
      for (int v = v0; v < v1; ++v) s += body(v);
      partial[v0 / kRowChunk] = s;
    });
    return std::accumulate(partial.begin(), partial.end(), 0.0);
  }
};

struct Channel {
  const Plane* weight = nullptr;  // data-term weight per pixel, shared by the channels
  Plane image, r0, s0, r, s;
  Plane px, py;  // Chambolle-Pock duals of the TV term, kept across outer iterations
};

// Scratch planes of one resolution, reused by every channel and outer iteration: fresh 2 MB
// allocations per step cost more in page faults than the arithmetic on them.
struct Workspace {
  explicit Workspace(size_t n) : d(n), rhs(n), inverseDiagonal(n), r(n), z(n), p(n), ap(n) {}
  // The shading step's planes; the reflectance step borrows the first four (its prox constants,
  // its over-relaxed point and the R it may have to restore) and is done with them by then.
  Plane d, rhs, inverseDiagonal, r, z, p, ap;
  Plane& gain() { return d; }
  Plane& offset() { return rhs; }
  Plane& bar() { return inverseDiagonal; }
  Plane& previous() { return r; }
};

Plane planeOf(const cv::Mat& image, int c) {
  Plane p(static_cast<size_t>(image.total()));
  size_t i = 0;
  for (int v = 0; v < image.rows; ++v) {
    const auto* row = image.ptr<cv::Vec3f>(v);
    for (int u = 0; u < image.cols; ++u) p[i++] = row[u][c];
  }
  return p;
}

// |I - s R S|^2 + l1 |grad R|_1 + l2 |grad S|^2 + mu (|R - R0|^2 + |S - S0|^2), one channel.
double channelEnergy(const Grid& g, const Channel& ch, double scale, const RefineOptions& o) {
  const float s = static_cast<float>(scale);
  return g.sum([&](int v) {
    const size_t base = static_cast<size_t>(v) * g.w;
    const bool lastRow = v + 1 == g.h;
    double data = 0, tv = 0, smooth = 0, pull = 0;
    for (int u = 0; u < g.w; ++u) {
      const size_t i = base + u;
      const size_t right = u + 1 == g.w ? base : i + 1;
      const float e = ch.image[i] - s * ch.r[i] * ch.s[i];
      data += (*ch.weight)[i] * e * e;
      const float rx = ch.r[right] - ch.r[i];
      const float sx = ch.s[right] - ch.s[i];
      float ry = 0, sy = 0;
      if (!lastRow) {
        ry = ch.r[i + g.w] - ch.r[i];
        sy = ch.s[i + g.w] - ch.s[i];
      }
      tv += std::fabs(rx) + std::fabs(ry);
      smooth += sx * sx + sy * sy;
      const float dr = ch.r[i] - ch.r0[i];
      const float ds = ch.s[i] - ch.s0[i];
      pull += dr * dr + ds * ds;
    }
    return data + o.lambdaReflectance * tv + o.lambdaShading * smooth + o.pull * pull;
  });
}

double energy(const Grid& g, const std::vector<Channel>& channels, double scale,
              const RefineOptions& o) {
  double e = 0;
  for (const Channel& ch : channels) e += channelEnergy(g, ch, scale, o);
  return e;
}

double bestScale(const Grid& g, const std::vector<Channel>& channels) {
  double num = 0, den = 0;
  for (const Channel& ch : channels) {
    num += g.sum([&](int v) {
      double t = 0;
      for (size_t i = static_cast<size_t>(v) * g.w, e = i + g.w; i < e; ++i) {
        t += static_cast<double>((*ch.weight)[i]) * ch.image[i] * ch.r[i] * ch.s[i];
      }
      return t;
    });
    den += g.sum([&](int v) {
      double t = 0;
      for (size_t i = static_cast<size_t>(v) * g.w, e = i + g.w; i < e; ++i) {
        const double rs = static_cast<double>(ch.r[i]) * ch.s[i];
        t += (*ch.weight)[i] * rs * rs;
      }
      return t;
    });
  }
  return den > 0 ? num / den : 0.0;
}

// Chambolle-Pock on min_R sum a R^2 - 2 b R + l1 |grad R|_1, R in [0, 1]:
// a = s^2 S^2 + mu, b = s S I + mu R0.
void reflectanceStep(const Grid& g, Channel& ch, double scale, const RefineOptions& o,
                     Workspace& w) {
  const float s = static_cast<float>(scale);
  const float tau = 0.25f / o.tvStepBalance;
  const float sigma = 0.5f * o.tvStepBalance;
  const float l1 = o.lambdaReflectance;
  // The prox of the quadratic at y is (2 tau b + y) / (2 tau a + 1): both constants per pixel
  // are fixed for all the steps, so the loop below multiplies instead of dividing.
  Plane& gain = w.gain();
  Plane& offset = w.offset();
  Plane& bar = w.bar();
  std::copy(ch.r.begin(), ch.r.end(), bar.begin());
  g.rows([&](int v) {
    for (size_t i = static_cast<size_t>(v) * g.w, e = i + g.w; i < e; ++i) {
      const float wt = (*ch.weight)[i];
      const float a = wt * s * s * ch.s[i] * ch.s[i] + o.pull;
      const float b = wt * s * ch.s[i] * ch.image[i] + o.pull * ch.r0[i];
      gain[i] = 1.f / (2.f * tau * a + 1.f);
      offset[i] = 2.f * tau * b * gain[i];
    }
  });
  for (int it = 0; it < o.tvIterations; ++it) {
    // Dual ascent on p = (px, py), projected onto |p| <= l1 per component (anisotropic TV).
    // Interior columns in one loop without index wrapping, so it vectorises; the seam apart.
    g.rows([&](int v) {
      const size_t base = static_cast<size_t>(v) * g.w;
      const float* b0 = bar.data() + base;
      float* px = ch.px.data() + base;
      float* py = ch.py.data() + base;
      const int last = g.w - 1;
      for (int u = 0; u < last; ++u) {
        px[u] = std::min(l1, std::max(-l1, px[u] + sigma * (b0[u + 1] - b0[u])));
      }
      px[last] = std::min(l1, std::max(-l1, px[last] + sigma * (b0[0] - b0[last])));
      if (v + 1 == g.h) {
        std::fill(py, py + g.w, 0.f);
        return;
      }
      const float* b1 = b0 + g.w;
      for (int u = 0; u < g.w; ++u) {
        py[u] = std::min(l1, std::max(-l1, py[u] + sigma * (b1[u] - b0[u])));
      }
    });
    // Primal descent: prox of the per-pixel quadratic at R + tau div p, then the box; the
    // over-relaxed point for the next dual step.
    g.rows([&](int v) {
      const size_t base = static_cast<size_t>(v) * g.w;
      const float* px = ch.px.data() + base;
      const float* py = ch.py.data() + base;
      const float* pyUp = v > 0 ? py - g.w : nullptr;
      const float* gv = gain.data() + base;
      const float* ov = offset.data() + base;
      float* r = ch.r.data() + base;
      float* out = bar.data() + base;
      const auto update = [&](int u, float divergence) {
        const float y = r[u] + tau * divergence;
        const float next = std::min(1.f, std::max(0.f, ov[u] + gv[u] * y));
        out[u] = 2.f * next - r[u];
        r[u] = next;
      };
      update(0, px[0] - px[g.w - 1] + py[0] - (pyUp ? pyUp[0] : 0.f));
      if (pyUp) {
        for (int u = 1; u < g.w; ++u) update(u, px[u] - px[u - 1] + py[u] - pyUp[u]);
      } else {
        for (int u = 1; u < g.w; ++u) update(u, px[u] - px[u - 1] + py[u]);
      }
    });
  }
}

// (D + l2 L) S = s R I + mu S0, D = s^2 R^2 + mu, L the grid Laplacian; Jacobi-preconditioned CG
// from the current S.
void shadingStep(const Grid& g, Channel& ch, double scale, const RefineOptions& o, Workspace& w) {
  const float s = static_cast<float>(scale);
  const float l2 = o.lambdaShading;
  Plane& d = w.d;
  Plane& rhs = w.rhs;
  Plane& inverseDiagonal = w.inverseDiagonal;
  Plane& r = w.r;
  Plane& z = w.z;
  Plane& p = w.p;
  Plane& ap = w.ap;
  g.rows([&](int v) {
    const float degree = 2.f + (v > 0 ? 1.f : 0.f) + (v + 1 < g.h ? 1.f : 0.f);
    for (size_t i = static_cast<size_t>(v) * g.w, e = i + g.w; i < e; ++i) {
      const float wt = (*ch.weight)[i];
      d[i] = wt * s * s * ch.r[i] * ch.r[i] + o.pull;
      rhs[i] = wt * s * ch.r[i] * ch.image[i] + o.pull * ch.s0[i];
      inverseDiagonal[i] = 1.f / (d[i] + l2 * degree);
    }
  });
  const auto apply = [&](const Plane& xPlane, Plane& outPlane) {
    g.rows([&](int v) {
      const size_t base = static_cast<size_t>(v) * g.w;
      const float* x = xPlane.data() + base;
      const float* up = v > 0 ? x - g.w : x;  // Neumann: a missing row is a copy of this one
      const float* down = v + 1 < g.h ? x + g.w : x;
      const float* dv = d.data() + base;
      float* out = outPlane.data() + base;
      const int last = g.w - 1;
      const auto at = [&](int u, float left, float right) {
        const float laplacian = 4.f * x[u] - left - right - up[u] - down[u];
        out[u] = dv[u] * x[u] + l2 * laplacian;
      };
      at(0, x[last], x[1]);
      for (int u = 1; u < last; ++u) at(u, x[u - 1], x[u + 1]);
      at(last, x[last - 1], x[0]);
    });
  };
  const auto dot = [&](const Plane& x, const Plane& y) {
    return g.sum([&](int v) {
      double t = 0;
      for (size_t i = static_cast<size_t>(v) * g.w, e = i + g.w; i < e; ++i) {
        t += static_cast<double>(x[i]) * y[i];
      }
      return t;
    });
  };
  apply(ch.s, ap);
  g.rows([&](int v) {
    for (size_t i = static_cast<size_t>(v) * g.w, e = i + g.w; i < e; ++i) {
      r[i] = rhs[i] - ap[i];
      z[i] = inverseDiagonal[i] * r[i];
      p[i] = z[i];
    }
  });
  double rz = dot(r, z);
  for (int it = 0; it < o.cgIterations && rz > 0; ++it) {
    apply(p, ap);
    const double pap = dot(p, ap);
    if (!(pap > 0)) break;
    const float alpha = static_cast<float>(rz / pap);
    // The three updates and the next r.z in one pass over memory.
    const double rzNext = g.sum([&](int v) {
      double t = 0;
      for (size_t i = static_cast<size_t>(v) * g.w, e = i + g.w; i < e; ++i) {
        ch.s[i] += alpha * p[i];
        r[i] -= alpha * ap[i];
        z[i] = inverseDiagonal[i] * r[i];
        t += static_cast<double>(r[i]) * z[i];
      }
      return t;
    });
    const float beta = static_cast<float>(rzNext / rz);
    rz = rzNext;
    g.rows([&](int v) {
      for (size_t i = static_cast<size_t>(v) * g.w, e = i + g.w; i < e; ++i)
        p[i] = z[i] + beta * p[i];
    });
  }
}

// Outer iterations of block-coordinate descent from the channels' current R and S; appends the
// energy after each to `energies`. Returns the final scale.
double descend(const Grid& g, std::vector<Channel>& channels, const RefineOptions& o,
               int iterations, std::vector<double>* energies) {
  double scale = 1.0;
  Workspace w(g.size());
  for (int outer = 0; outer < iterations; ++outer) {
    scale = bestScale(g, channels);
    for (Channel& ch : channels) {
      std::copy(ch.r.begin(), ch.r.end(), w.previous().begin());
      const double before = channelEnergy(g, ch, scale, o);
      reflectanceStep(g, ch, scale, o, w);
      // Chambolle-Pock is not monotone; keep the step only when it paid off.
      if (channelEnergy(g, ch, scale, o) > before) ch.r.swap(w.previous());
      shadingStep(g, ch, scale, o, w);
    }
    if (energies) energies->push_back(energy(g, channels, scale, o));
  }
  return scale;
}

// Means of 2x2 blocks (w and h even).
Plane halved(const Grid& fine, const Plane& p) {
  const int w = fine.w / 2;
  Plane out(static_cast<size_t>(w) * (fine.h / 2));
  for (int v = 0; v < fine.h / 2; ++v) {
    const float* a = p.data() + static_cast<size_t>(2 * v) * fine.w;
    const float* b = a + fine.w;
    float* o = out.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) o[u] = 0.25f * (a[2 * u] + a[2 * u + 1] + b[2 * u] + b[2 * u + 1]);
  }
  return out;
}

// Bilinear upsampling by 2 between pixel centres (wrapping across the seam, clamped at the
// poles).
Plane doubled(const Grid& coarse, const Plane& p) {
  const int w = 2 * coarse.w;
  Plane out(static_cast<size_t>(w) * 2 * coarse.h);
  for (int v = 0; v < 2 * coarse.h; ++v) {
    // Fine row v sits at coarse row (v - 0.5) / 2: between rows v0 and v0 + 1 at weight fy.
    const int v0 = v % 2 == 0 ? v / 2 - 1 : v / 2;
    const float fy = v % 2 == 0 ? 0.75f : 0.25f;
    const float* r0 = p.data() + static_cast<size_t>(std::max(v0, 0)) * coarse.w;
    const float* r1 = p.data() + static_cast<size_t>(std::min(v0 + 1, coarse.h - 1)) * coarse.w;
    float* o = out.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const int u0 = u % 2 == 0 ? (u / 2 - 1 + coarse.w) % coarse.w : u / 2;
      const int u1 = (u0 + 1) % coarse.w;
      const float fx = u % 2 == 0 ? 0.75f : 0.25f;
      const float top = r0[u0] + fx * (r0[u1] - r0[u0]);
      const float bottom = r1[u0] + fx * (r1[u1] - r1[u0]);
      o[u] = top + fy * (bottom - top);
    }
  }
  return out;
}

// Minimises the energy from the channels' R0, S0 (already in R and S), first solving the same
// problem at half resolution `levels` times over and starting from its upsampled solution when
// that is lower in energy. energies gets the energy at the start and after each outer iteration
// of this level. Returns the final scale.
double solve(const Grid& g, std::vector<Channel>& channels, const RefineOptions& o, int levels,
             std::vector<double>* energies) {
  const double start = energy(g, channels, 1.0, o);
  if (energies) energies->push_back(start);
  double scale = 1.0;
  if (levels > 0 && g.w % 2 == 0 && g.h % 2 == 0 && g.h >= 8) {
    const Grid coarseGrid{g.w / 2, g.h / 2, g.threads};
    const Plane coarseWeight = halved(g, *channels[0].weight);
    std::vector<Channel> coarse(channels.size());
    for (size_t c = 0; c < channels.size(); ++c) {
      coarse[c].weight = &coarseWeight;
      coarse[c].image = halved(g, channels[c].image);
      coarse[c].r0 = halved(g, channels[c].r0);
      coarse[c].s0 = halved(g, channels[c].s0);
      coarse[c].r = coarse[c].r0;
      coarse[c].s = coarse[c].s0;
      coarse[c].px.assign(coarseGrid.size(), 0.f);
      coarse[c].py.assign(coarseGrid.size(), 0.f);
    }
    // Per coarse pixel (four fine ones) the fine energy / 4: data and pull as they are, a
    // reflectance edge half as long (lambda1 / 2), shading gradients twice as steep on a quarter
    // of the pixels (lambda2 / 4).
    RefineOptions co = o;
    co.lambdaReflectance = o.lambdaReflectance / 2;
    co.lambdaShading = o.lambdaShading / 4;
    co.outerIterations = o.coarseOuterIterations;
    solve(coarseGrid, coarse, co, levels - 1, nullptr);
    // The upsampled solution replaces R and S (swapped back if it is no better). The duals
    // start from zero: the coarse ones, doubled, measured no better as a start.
    for (size_t c = 0; c < channels.size(); ++c) {
      Plane r = doubled(coarseGrid, coarse[c].r);
      for (float& x : r) x = std::clamp(x, 0.f, 1.f);
      Plane sh = doubled(coarseGrid, coarse[c].s);
      channels[c].r.swap(r);
      channels[c].s.swap(sh);
      coarse[c].r.swap(r);  // the coarse slots now hold the previous R and S
      coarse[c].s.swap(sh);
    }
    const double candidateScale = bestScale(g, channels);
    if (energy(g, channels, candidateScale, o) < start) {
      scale = candidateScale;
    } else {
      for (size_t c = 0; c < channels.size(); ++c) {
        channels[c].r.swap(coarse[c].r);
        channels[c].s.swap(coarse[c].s);
      }
    }
  }
  const int iterations = o.outerIterations;
  if (iterations > 0) scale = descend(g, channels, o, iterations, energies);
  return scale;
}

void requireInputs(const cv::Mat& image, const cv::Mat& r0, const cv::Mat& s0) {
  const auto check = [&](const cv::Mat& m, const char* what) {
    if (m.empty() || m.type() != CV_32FC3) {
      throw Error(std::string("refinement: ") + what + " must be a non-empty float RGB image");
    }
    if (m.size() != image.size()) {
      throw Error(std::string("refinement: ") + what + " is " + std::to_string(m.cols) + "x" +
                  std::to_string(m.rows) + " but the image is " + std::to_string(image.cols) + "x" +
                  std::to_string(image.rows));
    }
  };
  check(image, "image");
  if (image.cols < 2 || image.rows < 2) throw Error("refinement: the image must be at least 2x2");
  check(r0, "initial reflectance");
  check(s0, "initial shading");
}

// Takes out of the data term the pixels brighter (max channel) than `clip` x the start's
// prediction R0.S0 there (both in the normalised units, s = 1).
void leaveOutUnexplained(const std::vector<Channel>& channels, float clip, const cv::Mat& where,
                         Plane& weight) {
  for (size_t i = 0; i < weight.size(); ++i) {
    if (!where.empty() && where.data[i] == 0) continue;
    float image = 0.f, predicted = 0.f;
    for (const Channel& ch : channels) {
      image = std::max(image, ch.image[i]);
      predicted = std::max(predicted, ch.r0[i] * ch.s0[i]);
    }
    if (image > clip * predicted) weight[i] = 0.f;
  }
}

}  // namespace

RefineResult refineIntrinsics(const cv::Mat& image, const cv::Mat& reflectance0,
                              const cv::Mat& shading0, const RefineOptions& options) {
  requireInputs(image, reflectance0, shading0);
  if (!(options.lambdaReflectance >= 0 && options.lambdaShading >= 0 && options.pull > 0)) {
    throw Error("refinement: weights must be >= 0 and the pull > 0");
  }
  if (!(options.tvStepBalance > 0)) throw Error("refinement: tv step balance must be positive");
  if (!(options.unexplainedClip == 0.f || options.unexplainedClip >= 1.f)) {
    throw Error("refinement: the unexplained-light clip must be 0 (off) or >= 1");
  }
  const cv::Mat& where = options.unexplainedWhere;
  if (!where.empty() &&
      (where.size() != image.size() || where.type() != CV_8U || !where.isContinuous())) {
    throw Error("refinement: the unexplained-light mask must be CV_8U of the image's size");
  }
  Grid g{image.cols, image.rows, std::max(1, options.threads)};
  cv::Mat clean;
  cv::patchNaNs(clean = image.clone(), 0.0);
  clean = cv::max(clean, 0.0);
  // +inf (an HDR merge can give it where every exposure clipped) becomes the brightest finite
  // value: still far above the rest, so the bright clip leaves it out, and no 0 x inf = NaN.
  const cv::Mat infinite = clean.reshape(1) == std::numeric_limits<float>::infinity();
  if (cv::countNonZero(infinite) > 0) {
    cv::Mat flat = clean.reshape(1);
    double brightest = 0;
    cv::minMaxLoc(flat, nullptr, &brightest, nullptr, nullptr, ~infinite);
    flat.setTo(brightest, infinite);
  }
  // Light sources and highlights (far above the typical pixel) are no reflectance times
  // shading: they leave the data term, and the normalisation ignores them.
  std::vector<float> brightness(g.size());
  for (int v = 0, i = 0; v < image.rows; ++v) {
    const auto* row = clean.ptr<cv::Vec3f>(v);
    for (int u = 0; u < image.cols; ++u, ++i) {
      brightness[i] = std::max({row[u][0], row[u][1], row[u][2]});
    }
  }
  std::vector<float> sorted = brightness;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const float median = sorted[sorted.size() / 2];
  if (!(median > 0.f)) throw Error("refinement: the image is black");
  Plane weight(g.size());
  double sum = 0;
  size_t kept = 0;
  for (size_t i = 0; i < g.size(); ++i) {
    weight[i] = brightness[i] <= options.brightClip * median ? 1.f : 0.f;
    if (weight[i] > 0.f) {
      sum += brightness[i];
      ++kept;
    }
  }
  const double imageScale = 0.5 * kept / sum;

  std::vector<Channel> channels(3);
  for (int c = 0; c < 3; ++c) {
    Channel& ch = channels[c];
    ch.weight = &weight;
    ch.image = planeOf(clean, c);
    for (float& x : ch.image) x = static_cast<float>(x * imageScale);
    ch.r0 = planeOf(reflectance0, c);
    for (float& x : ch.r0) x = std::isfinite(x) ? std::clamp(x, 0.f, 1.f) : 0.f;
    ch.s0 = planeOf(shading0, c);
    for (float& x : ch.s0) x = std::isfinite(x) ? x : 0.f;
    ch.r = ch.r0;
    ch.s = ch.s0;
    ch.px.assign(g.size(), 0.f);
    ch.py.assign(g.size(), 0.f);
  }
  // Put S0 in the image's units, so s starts at 1 and the pull on S compares like with like.
  const double s0Scale = bestScale(g, channels);
  if (!(s0Scale > 0) || !std::isfinite(s0Scale)) {
    throw Error(
        "refinement: the initial reflectance times shading is zero or cannot explain "
        "the image");
  }
  for (Channel& ch : channels) {
    for (float& x : ch.s0) x = static_cast<float>(x * s0Scale);
    ch.s = ch.s0;
  }
  if (options.unexplainedClip > 0.f) {
    leaveOutUnexplained(channels, options.unexplainedClip, options.unexplainedWhere, weight);
  }

  RefineResult result;
  const double scale = solve(g, channels, options, options.coarseLevels, &result.energy);
  result.scale = scale;
  result.dataShare = static_cast<double>(std::count(weight.begin(), weight.end(), 1.f)) /
                     static_cast<double>(weight.size());
  result.reflectance.create(image.size(), CV_32FC3);
  result.shading.create(image.size(), CV_32FC3);
  const float toImage = static_cast<float>(scale / imageScale);
  size_t i = 0;
  for (int v = 0; v < image.rows; ++v) {
    auto* r = result.reflectance.ptr<cv::Vec3f>(v);
    auto* s = result.shading.ptr<cv::Vec3f>(v);
    for (int u = 0; u < image.cols; ++u, ++i) {
      for (int c = 0; c < 3; ++c) {
        r[u][c] = channels[c].r[i];
        s[u][c] = channels[c].s[i] * toImage;
      }
    }
  }
  return result;
}

}  // namespace rig::refine
