// Semi-global matching of a transposed top/bottom equirect pair (disparity along image rows).
#include "pipeline/depth/sgm.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#include <vector>

#include "pipeline/depth/census.h"

namespace rig::depth {

namespace {

// int16 rather than uint16 so that SSE2 (signed 16-bit min) vectorises the loops as well as
// NEON does. With census costs <= 63 and P2 < 256, eight paths sum to well under 2^15.
using Cost = int16_t;
constexpr Cost kUnreachable = 16000;

// A volume buffer left uninitialised: std::vector would first zero ~100 MB that every pass
// overwrites anyway. Fresh memory costs one page fault per 4 KiB page, a large share of the
// run time on small ARM boards and VMs, so the buffer asks Linux for huge pages where it can.
template <typename T>
struct Buffer {
  static constexpr size_t kHugePage = size_t{2} << 20;
  explicit Buffer(size_t count) : size(count) {
    const size_t bytes = (count * sizeof(T) + kHugePage - 1) / kHugePage * kHugePage;
    void* memory = std::aligned_alloc(kHugePage, bytes);
    if (!memory) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    madvise(memory, bytes, MADV_HUGEPAGE);  // advice only: failure just means small pages
#endif
    values.reset(static_cast<T*>(memory));
  }
  T* data() {
    return values.get();
  }
  const T* data() const {
    return values.get();
  }
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T[], Free> values;
  size_t size;
};

struct Volume {
  int rows = 0, cols = 0, disparities = 0;
  size_t index(int y, int x) const { return (static_cast<size_t>(y) * cols + x) * disparities; }
};

// Census Hamming cost for every (y, x, d). A bottom pixel above the top pole (x - d < 0) does
// not exist: it gets the worst cost so no path prefers it.
Buffer<uint8_t> matchingCost(const std::vector<uint64_t>& top, const std::vector<uint64_t>& bottom,
                             const Volume& vol) {
  Buffer<uint8_t> cost(static_cast<size_t>(vol.rows) * vol.cols * vol.disparities);
  cv::parallel_for_(cv::Range(0, vol.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const uint64_t* t = top.data() + static_cast<size_t>(y) * vol.cols;
      const uint64_t* b = bottom.data() + static_cast<size_t>(y) * vol.cols;
      for (int x = 0; x < vol.cols; ++x) {
        uint8_t* out = cost.data() + vol.index(y, x);
        const int reachable = std::min(vol.disparities, x + 1);
        for (int d = 0; d < reachable; ++d) {
          out[d] = static_cast<uint8_t>(__builtin_popcountll(t[x] ^ b[x - d]));
        }
        for (int d = reachable; d < vol.disparities; ++d) out[d] = kMaxCensusCost;
      }
    }
  });
  return cost;
}

// One SGM path direction in the transposed frame: x steps by dx (bounded), y by dy (wrapped).
struct Direction {
  int dx, dy;
};

class Aggregator {
 public:
  Aggregator(const Buffer<uint8_t>& cost, const cv::Mat& guide, const Volume& vol,
             const SgmParams& params, Buffer<Cost>& sum)
      : cost_(cost), guide_(guide), vol_(vol), params_(params), sum_(sum) {
    // P2 falls towards P1 across intensity edges, where depth discontinuities are likely.
    for (int g = 0; g < 256; ++g) {
      const double p2 = params.penaltySmall + (params.penaltyLarge - params.penaltySmall) *
                                                  params.edgeIntensity /
                                                  (params.edgeIntensity + static_cast<double>(g));
      largePenalty_[g] = static_cast<Cost>(std::lround(p2));
    }
  }

  // Runs every line of one direction; lines are independent, so they run in parallel.
  void run(Direction dir) {
    const bool horizontal = dir.dy == 0;
    const bool vertical = dir.dx == 0;
    // Horizontal lines: one per row. Vertical lines: one per column, a cycle around the seam.
    // Diagonal lines: one per starting row at the pole edge, wrapping around the seam.
    const int lines = vertical ? vol_.cols : vol_.rows;
    cv::parallel_for_(cv::Range(0, lines), [&](const cv::Range& range) {
      std::vector<Cost> bufferA(vol_.disparities + 2), bufferB(vol_.disparities + 2);
      for (int line = range.start; line < range.end; ++line) {
        int x, y, length, warmup = 0;
        if (vertical) {
          x = line;
          length = vol_.rows;
          warmup = std::min(params_.seamWarmup, vol_.rows);
          y = dir.dy > 0 ? 0 : vol_.rows - 1;
        } else {
          x = dir.dx > 0 ? 0 : vol_.cols - 1;
          y = line;
          length = vol_.cols;
          (void)horizontal;
        }
        runLine(x, y, dir, length, warmup, bufferA.data() + 1, bufferB.data() + 1);
      }
    });
    first_ = false;
  }

 private:
  int wrapRow(int y) const { return ((y % vol_.rows) + vol_.rows) % vol_.rows; }

  // Starts `warmup` steps before (x, y) so a wrapped path arrives with a settled state.
  void runLine(int x, int y, Direction dir, int length, int warmup, Cost* prev, Cost* cur) {
    const int D = vol_.disparities;
    const Cost p1 = static_cast<Cost>(params_.penaltySmall);
    prev[-1] = prev[D] = cur[-1] = cur[D] = kUnreachable;
    int px = x - dir.dx * warmup;
    int py = wrapRow(y - dir.dy * warmup);
    {
      const uint8_t* c = cost_.data() + vol_.index(py, px);
      for (int d = 0; d < D; ++d) prev[d] = c[d];
      if (warmup == 0) accumulate(py, px, prev);
    }
    Cost minPrev = *std::min_element(prev, prev + D);
    for (int step = 1 - warmup; step < length; ++step) {
      const int nx = px + dir.dx;
      const int ny = wrapRow(py + dir.dy);
      const int gradient = std::abs(guide_.at<uint8_t>(ny, nx) - guide_.at<uint8_t>(py, px));
      const Cost jump = static_cast<Cost>(minPrev + largePenalty_[gradient]);
      const uint8_t* __restrict c = cost_.data() + vol_.index(ny, nx);
      Cost minCur = kUnreachable;
      for (int d = 0; d < D; ++d) {
        const Cost neighbours = static_cast<Cost>(std::min(prev[d - 1], prev[d + 1]) + p1);
        const Cost best = std::min(std::min(prev[d], neighbours), jump);
        const Cost value = static_cast<Cost>(c[d] + best - minPrev);
        cur[d] = value;
        minCur = std::min(minCur, value);
      }
      if (step >= 0) accumulate(ny, nx, cur);
      std::swap(prev, cur);
      minPrev = minCur;
      px = nx;
      py = ny;
    }
  }

  void accumulate(int y, int x, const Cost* __restrict path) {
    Cost* __restrict s = sum_.data() + vol_.index(y, x);
    if (first_) {
      for (int d = 0; d < vol_.disparities; ++d) s[d] = path[d];
    } else {
      for (int d = 0; d < vol_.disparities; ++d) s[d] = static_cast<Cost>(s[d] + path[d]);
    }
  }

  const Buffer<uint8_t>& cost_;
  const cv::Mat& guide_;
  const Volume& vol_;
  const SgmParams& params_;
  Buffer<Cost>& sum_;
  bool first_ = true;  // the first direction stores its costs, the others add theirs
  std::array<Cost, 256> largePenalty_{};
};

// Smallest of s[begin, end), kUnreachable when the range is empty.
inline Cost minimumOf(const Cost* s, int begin, int end) {
  Cost lowest = kUnreachable;
  for (int d = begin; d < end; ++d) lowest = std::min(lowest, s[d]);
  return lowest;
}

// Winner-takes-all with sub-pixel parabola and a uniqueness margin, in the top view.
void selectTop(const Buffer<Cost>& sum, const Volume& vol, const SgmParams& params,
               SgmResult& result) {
  cv::parallel_for_(cv::Range(0, vol.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      float* disparity = result.disparity.ptr<float>(y);
      float* margin = result.margin.ptr<float>(y);
      uint8_t* ok = result.consistent.ptr<uint8_t>(y);
      for (int x = 0; x < vol.cols; ++x) {
        const Cost* s = sum.data() + vol.index(y, x);
        const int reachable = std::min(vol.disparities, x + 1);
        // Min reductions first (they vectorise), then the index of the first minimum.
        const Cost bestCost = minimumOf(s, 0, reachable);
        int best = 0;
        while (s[best] != bestCost) ++best;
        const int second = std::min(minimumOf(s, 0, best - 1), minimumOf(s, best + 2, reachable));
        margin[x] = second >= kUnreachable
                        ? 0.f
                        : static_cast<float>(second - bestCost) / std::max<int>(bestCost, 1);
        float refined = static_cast<float>(best);
        if (best > 0 && best < reachable - 1) {
          const int left = s[best - 1], right = s[best + 1];
          const int curvature = left - 2 * bestCost + right;
          if (curvature > 0) refined += 0.5f * static_cast<float>(left - right) / curvature;
        }
        disparity[x] = refined;
        // A winner at the range end is most likely a nearer point beyond the range.
        ok[x] = (margin[x] >= params.uniqueness && best < vol.disparities - 1 && reachable > 1)
                    ? 255
                    : 0;
      }
    }
  });
}

// Integer disparity of each bottom pixel from the same aggregated costs, for the check.
cv::Mat selectBottom(const Buffer<Cost>& sum, const Volume& vol) {
  cv::Mat bottom(vol.rows, vol.cols, CV_32S);
  cv::parallel_for_(cv::Range(0, vol.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      int* out = bottom.ptr<int>(y);
      for (int xb = 0; xb < vol.cols; ++xb) {
        const int reachable = std::min(vol.disparities, vol.cols - xb);
        int best = 0, bestCost = kUnreachable;
        for (int d = 0; d < reachable; ++d) {
          const int c = sum.data()[vol.index(y, xb + d) + d];
          if (c < bestCost) {
            bestCost = c;
            best = d;
          }
        }
        out[xb] = best;
      }
    }
  });
  return bottom;
}

}  // namespace

SgmResult semiGlobalMatch(const cv::Mat& topT, const cv::Mat& bottomT, const cv::Mat& guideT,
                          const SgmParams& params) {
  CV_Assert(topT.type() == bottomT.type() && topT.size() == bottomT.size() &&
            guideT.type() == CV_8U && guideT.size() == topT.size());
  CV_Assert(params.disparities >= 2 && params.penaltyLarge < 256 && params.penaltySmall > 0);
  const Volume vol{topT.rows, topT.cols, params.disparities};

  const Buffer<uint8_t> cost = matchingCost(censusTransform(topT), censusTransform(bottomT), vol);
  Buffer<Cost> sum(cost.size);
  Aggregator aggregator(cost, guideT, vol, params, sum);
  static const Direction axisAligned[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  static const Direction diagonal[] = {{1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  for (const Direction& dir : axisAligned) aggregator.run(dir);
  if (params.paths >= 8) {
    for (const Direction& dir : diagonal) aggregator.run(dir);
  }

  SgmResult result;
  result.disparity.create(vol.rows, vol.cols, CV_32F);
  result.margin.create(vol.rows, vol.cols, CV_32F);
  result.consistent.create(vol.rows, vol.cols, CV_8U);
  selectTop(sum, vol, params, result);
  const cv::Mat bottom = selectBottom(sum, vol);
  for (int y = 0; y < vol.rows; ++y) {
    float* disparity = result.disparity.ptr<float>(y);
    uint8_t* ok = result.consistent.ptr<uint8_t>(y);
    const int* fromBottom = bottom.ptr<int>(y);
    for (int x = 0; x < vol.cols; ++x) {
      const int xb = static_cast<int>(std::lround(x - disparity[x]));
      const bool agrees =
          xb >= 0 && xb < vol.cols && std::abs(disparity[x] - fromBottom[xb]) <= params.consistency;
      if (!agrees) ok[x] = 0;
      if (!ok[x]) disparity[x] = -1.f;
    }
  }
  return result;
}

}  // namespace rig::depth
