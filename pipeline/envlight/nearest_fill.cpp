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

// Per-size tables and per-map buffers, kept per thread so repeated maps reuse them.
struct Scratch {
  int width = 0, height = 0;
  std::vector<float> cosLat, halfLatSq, halfLonSq;
  std::vector<uint32_t> nearest;  // packed position of the nearest seed found so far, per texel
  // The empty texels not settled up front, row by row (rowStart[v] .. rowStart[v + 1]): the
  // passes visit only these; `score` is the distance of their current candidate.
  std::vector<uint16_t> emptyColumns;
  std::vector<uint32_t> rowStart;
  std::vector<float> score;
  std::vector<uint32_t> allEmpty;  // row-major indices of every empty texel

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

// T: the map's value type; a value of all ones marks an empty texel.
template <class T>
class SeedPropagation {
  static constexpr T kEmptyValue = static_cast<T>(~T{0});

 public:
  SeedPropagation(const std::vector<T>& seed, int width, int height, Scratch& scratch)
      : w_(width), h_(height), seed_(seed), s_(scratch), nearest_(scratch.nearest) {
    nearest_.resize(seed.size());  // only empty texels' entries are ever written or read
    s_.emptyColumns.clear();
    s_.allEmpty.clear();
    s_.rowStart.resize(h_ + 1);
    // An empty texel beside a filled one takes it straight away: a horizontal neighbour is
    // never farther than a vertical one (cos(latitude) <= 1), and nothing else lies within a
    // texel. In magnified regions most holes are such one- or two-texel gaps, so only the
    // texels left over (in wider holes) go through the propagation passes.
    for (int v = 0; v < h_; ++v) {
      s_.rowStart[v] = static_cast<uint32_t>(s_.emptyColumns.size());
      const size_t rowStart = static_cast<size_t>(v) * w_;
      const T* row = seed.data() + rowStart;
      const T* above = v > 0 ? row - w_ : nullptr;
      const T* below = v < h_ - 1 ? row + w_ : nullptr;
      uint32_t* out = nearest_.data() + rowStart;
      for (int u = 0; u < w_; ++u) {
        if (row[u] != kEmptyValue) continue;
        s_.allEmpty.push_back(static_cast<uint32_t>(rowStart + u));
        if (row[left(u)] != kEmptyValue) {
          out[u] = pack(left(u), v);
        } else if (row[right(u)] != kEmptyValue) {
          out[u] = pack(right(u), v);
        } else if (above && above[u] != kEmptyValue) {
          out[u] = pack(u, v - 1);
        } else if (below && below[u] != kEmptyValue) {
          out[u] = pack(u, v + 1);
        } else {
          out[u] = kNoTexel;
          s_.emptyColumns.push_back(static_cast<uint16_t>(u));
        }
      }
    }
    s_.rowStart[h_] = static_cast<uint32_t>(s_.emptyColumns.size());
    s_.score.assign(s_.emptyColumns.size(), std::numeric_limits<float>::infinity());
  }

  // Forward then backward raster pass. Per empty texel: the texel above (below), then sweeps
  // along the row both ways; diagonals arrive through the row sweeps.
  void run() {
    if (s_.emptyColumns.empty()) return;
    for (int v = 0; v < h_; ++v) {
      // Above row 0 lies row 0 itself, half a turn away, across the north pole.
      fromRow(v, v > 0 ? v - 1 : 0, v > 0 ? 0 : w_ / 2);
      sweepRight(v);
      sweepLeft(v);
    }
    for (int v = h_ - 1; v >= 0; --v) {
      fromRow(v, v < h_ - 1 ? v + 1 : h_ - 1, v < h_ - 1 ? 0 : w_ / 2);
      sweepLeft(v);
      sweepRight(v);
    }
  }

  // Row-major index of the seed nearest to texel t (packed positions turned into indices).
  uint32_t nearestIndex(size_t t) const {
    if (seed_[t] != kEmptyValue) return static_cast<uint32_t>(t);
    return unpack(nearest_[t]);
  }
  const std::vector<uint32_t>& emptyTexels() const { return s_.allEmpty; }
  uint32_t nearestOfEmpty(uint32_t t) const { return unpack(nearest_[t]); }
  uint32_t unpack(uint32_t c) const {
    return c == kNoTexel ? kNoTexel : (c >> 16) * w_ + (c & 0xFFFFu);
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

  // Empty texel number e, at (u, v): adopt the candidate seed if nearer.
  bool consider(uint32_t e, int u, int v, uint32_t candidate) {
    const size_t t = static_cast<size_t>(v) * w_ + u;
    if (candidate == kNoTexel || candidate == nearest_[t]) return false;
    // Selects rather than a branch: whether a candidate is nearer is a coin flip in the
    // interior of holes, and mispredictions would dominate the cost.
    const float d = distance(u, v, candidate);
    const bool nearer = d < s_.score[e];
    s_.score[e] = nearer ? d : s_.score[e];
    nearest_[t] = nearer ? candidate : nearest_[t];
    return nearer;
  }

  // The seed a texel currently passes on: itself if filled.
  uint32_t at(int u, int v) const {
    const size_t t = static_cast<size_t>(v) * w_ + u;
    return seed_[t] != kEmptyValue ? pack(u, v) : nearest_[t];
  }
  int left(int u) const { return u == 0 ? w_ - 1 : u - 1; }
  int right(int u) const { return u == w_ - 1 ? 0 : u + 1; }

  void fromRow(int v, int other, int shift) {
    const uint16_t* columns = s_.emptyColumns.data();
    for (uint32_t e = s_.rowStart[v]; e < s_.rowStart[v + 1]; ++e) {
      const int u = columns[e];
      consider(e, u, v, at(shift == 0 ? u : (u + shift) % w_, other));
    }
  }

  // Left to right over the empty texels (filled ones only pass their own seed on), then on
  // across the seam through the run of empty texels starting at column 0, while they improve.
  void sweepRight(int v) {
    const uint16_t* columns = s_.emptyColumns.data();
    const uint32_t begin = s_.rowStart[v], end = s_.rowStart[v + 1];
    for (uint32_t e = begin; e < end; ++e) consider(e, columns[e], v, at(left(columns[e]), v));
    for (uint32_t e = begin; e < end && columns[e] == e - begin; ++e) {
      if (!consider(e, columns[e], v, at(left(columns[e]), v))) break;
    }
  }
  void sweepLeft(int v) {
    const uint16_t* columns = s_.emptyColumns.data();
    const uint32_t begin = s_.rowStart[v], end = s_.rowStart[v + 1];
    for (uint32_t e = end; e-- > begin;) consider(e, columns[e], v, at(right(columns[e]), v));
    for (uint32_t e = end; e-- > begin;) {
      if (columns[e] != static_cast<uint32_t>(w_) - (end - e)) break;
      if (!consider(e, columns[e], v, at(right(columns[e]), v))) break;
    }
  }

  int w_, h_;
  const std::vector<T>& seed_;
  Scratch& s_;
  std::vector<uint32_t>& nearest_;
};

void requireFillSize(size_t entries, int width, int height) {
  if (width <= 0 || height <= 0 || width > 0xFFFF || height > 0xFFFF ||
      entries != static_cast<size_t>(width) * height) {
    throw Error("nearest fill: bad map size " + std::to_string(width) + "x" +
                std::to_string(height));
  }
}

Scratch& threadScratch(int width, int height) {
  thread_local Scratch scratch;
  scratch.prepare(width, height);
  return scratch;
}

}  // namespace

std::vector<uint32_t> nearestFilledTexel(const std::vector<uint32_t>& seed, int width, int height) {
  requireFillSize(seed.size(), width, height);
  SeedPropagation<uint32_t> propagation(seed, width, height, threadScratch(width, height));
  propagation.run();
  std::vector<uint32_t> nearest(seed.size());
  for (size_t t = 0; t < nearest.size(); ++t) nearest[t] = propagation.nearestIndex(t);
  return nearest;
}

namespace {

template <class T>
void fillInPlace(std::vector<T>& values, int width, int height) {
  requireFillSize(values.size(), width, height);
  SeedPropagation<T> propagation(values, width, height, threadScratch(width, height));
  propagation.run();
  // Seeds keep their values, so reading them while writing the empty texels is safe; the
  // empty texels' nearest seeds are read from the propagation, not from `values`.
  for (const uint32_t t : propagation.emptyTexels()) {
    const uint32_t source = propagation.nearestOfEmpty(t);
    if (source != kNoTexel) values[t] = values[source];
  }
}

}  // namespace

void fillFromNearest(std::vector<uint32_t>& values, int width, int height) {
  fillInPlace(values, width, height);
}
void fillFromNearest(std::vector<uint64_t>& values, int width, int height) {
  fillInPlace(values, width, height);
}

}  // namespace rig::envlight
