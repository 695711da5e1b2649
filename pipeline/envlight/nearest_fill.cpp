// Nearest-filled-texel propagation on an equirect map, wrapping across the seam and the poles.
#include "pipeline/envlight/nearest_fill.h"

#include <cmath>
#include <limits>
#include <string>

#include "pipeline/core/error.h"

namespace rig::envlight {

namespace {

// Texels are handled as (row << 16 | column) so a candidate's position needs no division.
uint32_t pack(int u, int v) {
  return (static_cast<uint32_t>(v) << 16) | static_cast<uint32_t>(u);
}

constexpr float kSeed = -1.f;  // below any haversine value: seeds never change
constexpr float kEmpty = std::numeric_limits<float>::infinity();

// Per-size tables, kept per thread with the score buffer so repeated maps reuse them.
struct Scratch {
  int width = 0, height = 0;
  std::vector<float> cosLat, halfLatSq, halfLonSq;
  std::vector<float> score;
  // Columns of the empty texels, row by row (rowStart[v] .. rowStart[v + 1]): the passes visit
  // only these, since filled texels never change.
  std::vector<uint16_t> emptyColumns;
  std::vector<uint32_t> rowStart;

  void prepare(int w, int h) {
    if (w == width && h == height) return;
    width = w;
    height = h;
    // Haversine terms: exact for tiny angles in float, unlike 1 - cos, so neighbouring
    // candidates one texel apart stay distinguishable at any map size.
    const double pi = 3.14159265358979323846;
    cosLat.resize(h);
    halfLatSq.resize(h);
    for (int v = 0; v < h; ++v) {
      cosLat[v] = static_cast<float>(std::cos(pi * (v + 0.5) / h - pi / 2));
      const double s = std::sin(0.5 * pi * v / h);
      halfLatSq[v] = static_cast<float>(s * s);
    }
    halfLonSq.resize(w);
    for (int du = 0; du < w; ++du) {
      const double s = std::sin(pi * du / w);
      halfLonSq[du] = static_cast<float>(s * s);
    }
  }
};

class SeedPropagation {
 public:
  SeedPropagation(const std::vector<uint32_t>& seed, int width, int height, Scratch& scratch,
                  std::vector<uint32_t>& nearest)
      : w_(width), h_(height), s_(scratch), nearest_(nearest) {
    const size_t n = seed.size();
    nearest_.resize(n);
    s_.score.resize(n);
    s_.emptyColumns.clear();
    s_.rowStart.resize(h_ + 1);
    for (int v = 0; v < h_; ++v) {
      s_.rowStart[v] = static_cast<uint32_t>(s_.emptyColumns.size());
      for (int u = 0; u < w_; ++u) {
        const size_t t = static_cast<size_t>(v) * w_ + u;
        const bool filled = seed[t] != kNoTexel;
        nearest_[t] = filled ? pack(u, v) : kNoTexel;
        s_.score[t] = filled ? kSeed : kEmpty;
        if (!filled) s_.emptyColumns.push_back(static_cast<uint16_t>(u));
      }
    }
    s_.rowStart[h_] = static_cast<uint32_t>(s_.emptyColumns.size());
  }

  // Forward then backward raster pass. Per texel: the texel above (below), then sweeps along the
  // row both ways; diagonals arrive through the row sweeps.
  void run() {
    for (int v = 0; v < h_; ++v) {
      // Above row 0 lies row 0 itself, half a turn away, across the north pole.
      if (v > 0) {
        fromRow(v, v - 1);
      } else {
        acrossPole(v);
      }
      sweepRight(v);
      sweepLeft(v);
    }
    for (int v = h_ - 1; v >= 0; --v) {
      if (v < h_ - 1) {
        fromRow(v, v + 1);
      } else {
        acrossPole(v);
      }
      sweepLeft(v);
      sweepRight(v);
    }
    for (uint32_t& t : nearest_) {
      if (t != kNoTexel) t = (t >> 16) * w_ + (t & 0xFFFFu);
    }
  }

 private:
  // Haversine of the angle between texel (u, v) and the packed texel c (monotonic in angle).
  float distance(int u, int v, uint32_t c) const {
    const int cu = static_cast<int>(c & 0xFFFFu);
    const int cv = static_cast<int>(c >> 16);
    int du = u - cu;
    if (du < 0) du += w_;
    const int dv = v > cv ? v - cv : cv - v;
    return s_.halfLatSq[dv] + s_.cosLat[v] * s_.cosLat[cv] * s_.halfLonSq[du];
  }

  // Texel t = (u, v) is empty (not a seed): adopt the candidate seed if nearer.
  bool consider(size_t t, int u, int v, uint32_t candidate) {
    if (candidate == kNoTexel || candidate == nearest_[t]) return false;
    const float d = distance(u, v, candidate);
    if (d >= s_.score[t]) return false;
    s_.score[t] = d;
    nearest_[t] = candidate;
    return true;
  }

  const uint16_t* emptyBegin(int v) const { return s_.emptyColumns.data() + s_.rowStart[v]; }
  const uint16_t* emptyEnd(int v) const { return s_.emptyColumns.data() + s_.rowStart[v + 1]; }

  void fromRow(int v, int other) {
    const size_t row = static_cast<size_t>(v) * w_;
    const size_t otherRow = static_cast<size_t>(other) * w_;
    for (const uint16_t* e = emptyBegin(v); e != emptyEnd(v); ++e) {
      consider(row + *e, *e, v, nearest_[otherRow + *e]);
    }
  }
  void acrossPole(int v) {
    const size_t row = static_cast<size_t>(v) * w_;
    for (const uint16_t* e = emptyBegin(v); e != emptyEnd(v); ++e) {
      consider(row + *e, *e, v, nearest_[row + (*e + w_ / 2) % w_]);
    }
  }

  // Left to right over the empty texels (filled ones only pass their own seed on), then on
  // across the seam through the run of empty texels starting at column 0, while they improve.
  void sweepRight(int v) {
    const size_t row = static_cast<size_t>(v) * w_;
    const uint16_t* begin = emptyBegin(v);
    const uint16_t* end = emptyEnd(v);
    for (const uint16_t* e = begin; e != end; ++e) {
      consider(row + *e, *e, v, nearest_[row + (*e == 0 ? w_ - 1 : *e - 1)]);
    }
    for (const uint16_t* e = begin; e != end && *e == e - begin; ++e) {
      if (!consider(row + *e, *e, v, nearest_[row + (*e == 0 ? w_ - 1 : *e - 1)])) break;
    }
  }
  void sweepLeft(int v) {
    const size_t row = static_cast<size_t>(v) * w_;
    const uint16_t* begin = emptyBegin(v);
    const uint16_t* end = emptyEnd(v);
    for (const uint16_t* e = end; e != begin;) {
      --e;
      consider(row + *e, *e, v, nearest_[row + (*e == w_ - 1 ? 0 : *e + 1)]);
    }
    for (const uint16_t* e = end; e != begin;) {
      --e;
      if (*e != w_ - (end - e)) break;
      if (!consider(row + *e, *e, v, nearest_[row + (*e == w_ - 1 ? 0 : *e + 1)])) break;
    }
  }

  int w_, h_;
  Scratch& s_;
  std::vector<uint32_t>& nearest_;
};

}  // namespace

void nearestFilledTexel(const std::vector<uint32_t>& seed, int width, int height,
                        std::vector<uint32_t>& nearest) {
  if (width <= 0 || height <= 0 || width > 0xFFFF || height > 0xFFFF ||
      seed.size() != static_cast<size_t>(width) * height) {
    throw Error("nearest fill: bad map size " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  thread_local Scratch scratch;
  scratch.prepare(width, height);
  SeedPropagation(seed, width, height, scratch, nearest).run();
}

std::vector<uint32_t> nearestFilledTexel(const std::vector<uint32_t>& seed, int width, int height) {
  std::vector<uint32_t> nearest;
  nearestFilledTexel(seed, width, height, nearest);
  return nearest;
}

}  // namespace rig::envlight
