#include "graspq/hull/surface_support_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <atomic>
#include <cstring>
#include <numbers>
#include <numeric>
#include <vector>

namespace graspq {

namespace {

std::atomic<std::uint64_t> instances{0};

// Multiversioned where the toolchain supports it (GCC on x86-64 Linux: an ifunc picks the AVX2
// clone at load time on CPUs that have it). No FMA: each dot product is the same sequence of
// rounded multiplications and additions in every clone, so every clone returns the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define GRASPQ_SCAN_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GRASPQ_SCAN_CLONES
#endif

// The node bounds are computed in two places of the search; inlined into both (a call costs the
// search loop its registers: 2% more instructions on knot1.off).
#if defined(__GNUC__)
#define GRASPQ_INLINE __attribute__((always_inline))
#else
#define GRASPQ_INLINE
#endif

// The largest value n . w over the points of `count` vertices from column `begin`, in the field
// form w . n = f . g(r), g(r) = a + b x r: per vertex g once (12 flops), then 5 flops per cone
// edge instead of 11, from half the memory of the 6-D points. `arms` holds 3 rows of `stride`
// columns (tree order), `edges` 3 d rows (row 3 j + c: coordinate c of edge j of each vertex);
// the arrays have kLanes - 1 columns of padding after the last vertex. Used by the flat scan (all
// vertices) and by the tree's leaves (up to 48 vertices: 6 lanes). Returns the maximum; when it
// exceeds `floor`, also the first vertex (a column) and edge attaining it, else vertex = -1.
//
// Lanes of 8 vertices (two vectors of 4 where the compiler has vector types): g and the running
// maxima of a lane stay in registers across the d edges (a block of memory between the edges
// costs twice the instructions); a lane past the last vertex reads padding and masks it. Only a
// lane's maximum is compared with the best one; the first vertex and edge attaining the best value
// are found once, at the end, in the first lane that reached it. Each value is the same
// expression, ex gx + ey gy + ez gz in that order, so every clone and lane width returns the same
// bits, in the flat scan and at a leaf alike.
constexpr Eigen::Index kLanes = 8;

// The value f . g(r) of edge j of the vertex in column i, one point at a time: the expressions of
// fieldMax's lanes in the same order, so the hint, the scalar loop and the search for the
// maximiser return the bits the lanes do.
inline void fieldAt(const double* arms, Eigen::Index m, const double* n, Eigen::Index i, double& gx, double& gy,
                    double& gz) {
  gx = n[0] + (n[4] * arms[2 * m + i] - n[5] * arms[m + i]);
  gy = n[1] + (n[5] * arms[i] - n[3] * arms[2 * m + i]);
  gz = n[2] + (n[3] * arms[m + i] - n[4] * arms[i]);
}
inline double edgeValue(const double* edges, Eigen::Index m, Eigen::Index i, int j, double gx, double gy, double gz) {
  const double* e = edges + 3 * j * m + i;
  return e[0] * gx + e[m] * gy + e[2 * m] * gz;
}
// The same for the paired form (SurfaceSupportIndex::paired_): row block 0 holds each vertex's
// centre u = (f_j + f_{j+d/2}) / 2, block 1 + j the half-difference h_j = (f_j - f_{j+d/2}) / 2 for
// j < d/2, so that f_j = u + h_j and f_{j+d/2} = u - h_j: the value is c + delta or c - delta with
// c = u . g and delta = h_j . g, as the lanes of fieldMaxIn<true> compute it.
inline double pairedEdgeValue(const double* edges, Eigen::Index m, Eigen::Index i, int j, int d, double gx, double gy,
                              double gz) {
  const int half = d / 2;
  const double c = edges[i] * gx + edges[m + i] * gy + edges[2 * m + i] * gz;
  const double* h = edges + 3 * (1 + j % half) * m + i;
  const double delta = h[0] * gx + h[m] * gy + h[2 * m] * gz;
  return j < half ? c + delta : c - delta;
}
#if defined(__GNUC__)
// Four doubles (GCC and Clang vector types). Loaded from any double* by memcpy, which both compile
// to one unaligned vector load: a Lane4* there would need 32-byte alignment under Clang, and a
// leaf's lane starts at any vertex.
using Lane4 = double __attribute__((vector_size(32)));
#define GRASPQ_LOAD_LANE(name, pointer) \
  Lane4 name;                           \
  __builtin_memcpy(&name, (pointer), sizeof(Lane4))
#endif

// The value of edge j of the vertex in column i, in the form of the edge arrays.
template <bool kPaired>
inline double formEdgeValue(const double* edges, Eigen::Index m, Eigen::Index i, int j, int d, double gx, double gy,
                            double gz) {
  if constexpr (kPaired) return pairedEdgeValue(edges, m, i, j, d, gx, gy, gz);
  else return edgeValue(edges, m, i, j, gx, gy, gz);
}

// The kernel of fieldMax and fieldMaxPaired, inlined into each of their clones. In the paired form
// (pairedEdgeValue) a vertex's maximum over its 2 k edges u +- h_j is c + max_j |delta_j| with
// c = u . g and delta_j = h_j . g, since rounding is monotone and c + (-delta) is c - delta to the
// bit: per lane of 8 vertices 3 + 3 k rows read instead of 6 k, k + 1 products instead of 2 k.
template <bool kPaired>
GRASPQ_INLINE inline double fieldMaxIn(const double* arms, const double* edges, Eigen::Index stride, int d,
                                       const double* n, Eigen::Index begin, Eigen::Index count, double floor,
                                       Eigen::Index& vertex, int& edge) {
  const Eigen::Index m = stride, end = begin + count;
  double best = -std::numeric_limits<double>::infinity();
  Eigen::Index best_start = -1;
#if defined(__GNUC__)
  const double ax = n[0], ay = n[1], az = n[2], bx = n[3], by = n[4], bz = n[5];
  const double inf = std::numeric_limits<double>::infinity();
  double best_lane[kLanes];  // the maxima of the vertices of the lane that holds the best value
  const Lane4 vax = {ax, ax, ax, ax}, vay = {ay, ay, ay, ay}, vaz = {az, az, az, az};
  const Lane4 vbx = {bx, bx, bx, bx}, vby = {by, by, by, by}, vbz = {bz, bz, bz, bz};
  for (Eigen::Index start = begin; start < end; start += kLanes) {
    GRASPQ_LOAD_LANE(rx0, arms + start);
    GRASPQ_LOAD_LANE(rx1, arms + start + 4);
    GRASPQ_LOAD_LANE(ry0, arms + m + start);
    GRASPQ_LOAD_LANE(ry1, arms + m + start + 4);
    GRASPQ_LOAD_LANE(rz0, arms + 2 * m + start);
    GRASPQ_LOAD_LANE(rz1, arms + 2 * m + start + 4);
    const Lane4 gx0 = vax + (vby * rz0 - vbz * ry0), gx1 = vax + (vby * rz1 - vbz * ry1);
    const Lane4 gy0 = vay + (vbz * rx0 - vbx * rz0), gy1 = vay + (vbz * rx1 - vbx * rz1);
    const Lane4 gz0 = vaz + (vbx * ry0 - vby * rx0), gz1 = vaz + (vbx * ry1 - vby * rx1);
    const double* e = edges + start;
    // The value of the 3 rows at e (an edge, a centre or a half-difference) for both vectors.
    const auto rows = [&](const double* at, Lane4& v0, Lane4& v1) GRASPQ_INLINE {
      GRASPQ_LOAD_LANE(ex0, at);
      GRASPQ_LOAD_LANE(ex1, at + 4);
      GRASPQ_LOAD_LANE(ey0, at + m);
      GRASPQ_LOAD_LANE(ey1, at + m + 4);
      GRASPQ_LOAD_LANE(ez0, at + 2 * m);
      GRASPQ_LOAD_LANE(ez1, at + 2 * m + 4);
      v0 = ex0 * gx0 + ey0 * gy0 + ez0 * gz0;
      v1 = ex1 * gx1 + ey1 * gy1 + ez1 * gz1;
    };
    Lane4 top0, top1;
    if constexpr (kPaired) {
      Lane4 c0, c1;
      rows(e, c0, c1);
      Lane4 abs0 = {0.0, 0.0, 0.0, 0.0}, abs1 = abs0;  // the largest |delta| (at least 0)
      for (int j = 0; j < d / 2; ++j) {
        Lane4 v0, v1;
        rows(e + 3 * (1 + j) * m, v0, v1);
        const Lane4 a0 = v0 > -v0 ? v0 : -v0, a1 = v1 > -v1 ? v1 : -v1;
        abs0 = a0 > abs0 ? a0 : abs0;
        abs1 = a1 > abs1 ? a1 : abs1;
      }
      top0 = c0 + abs0;
      top1 = c1 + abs1;
    } else {
      top0 = Lane4{-inf, -inf, -inf, -inf};
      top1 = top0;
      for (int j = 0; j < d; ++j) {
        Lane4 v0, v1;
        rows(e + 3 * j * m, v0, v1);
        top0 = v0 > top0 ? v0 : top0;  // std::max lane by lane (the values are finite)
        top1 = v1 > top1 ? v1 : top1;
      }
    }
    if (end - start < kLanes) {  // the last lane: vertices at end and after are padding
      const double left = static_cast<double>(end - start);
      const Lane4 low = {0.0, 1.0, 2.0, 3.0}, high = {4.0, 5.0, 6.0, 7.0}, none = {-inf, -inf, -inf, -inf};
      top0 = low < left ? top0 : none;
      top1 = high < left ? top1 : none;
    }
    const Lane4 top = top0 > top1 ? top0 : top1;
    const double lane_best = std::max(std::max(top[0], top[1]), std::max(top[2], top[3]));
    if (lane_best > best) {
      best = lane_best;
      best_start = start;
      __builtin_memcpy(best_lane, &top0, sizeof(Lane4));
      __builtin_memcpy(best_lane + 4, &top1, sizeof(Lane4));
    }
  }
#else
  for (Eigen::Index start = begin; start < end; ++start) {  // one vertex at a time
    double gx, gy, gz;
    fieldAt(arms, m, n, start, gx, gy, gz);
    double top = -std::numeric_limits<double>::infinity();
    for (int j = 0; j < d; ++j) top = std::max(top, formEdgeValue<kPaired>(edges, m, start, j, d, gx, gy, gz));
    if (top > best) {
      best = top;
      best_start = start;
    }
  }
#endif
  vertex = -1;
  edge = -1;
  if (best_start < 0 || !(best > floor)) return best;
  Eigen::Index from = best_start;  // the first vertex whose maximum is best
#if defined(__GNUC__)
  while (from < best_start + kLanes - 1 && best_lane[from - best_start] != best) ++from;
#endif
  // The lanes and this loop compute the same expressions, so some point equals best; should a
  // compiler contract them differently, the lane's largest point is taken instead.
  double nearest = -std::numeric_limits<double>::infinity();
  Eigen::Index vertex_fallback = from;
  int edge_fallback = 0;
  for (Eigen::Index i = from; i < std::min(end, best_start + kLanes) && vertex < 0; ++i) {
    double gx, gy, gz;
    fieldAt(arms, m, n, i, gx, gy, gz);
    for (int j = 0; j < d; ++j) {
      const double value = formEdgeValue<kPaired>(edges, m, i, j, d, gx, gy, gz);
      if (value == best) {
        vertex = i;
        edge = j;
        break;
      }
      if (value > nearest) {
        nearest = value;
        vertex_fallback = i;
        edge_fallback = j;
      }
    }
  }
  if (vertex < 0) {
    vertex = vertex_fallback;
    edge = edge_fallback;
  }
  return best;
}

GRASPQ_SCAN_CLONES
double fieldMax(const double* arms, const double* edges, Eigen::Index stride, int d, const double* n,
                Eigen::Index begin, Eigen::Index count, double floor, Eigen::Index& vertex, int& edge) {
  return fieldMaxIn<false>(arms, edges, stride, d, n, begin, count, floor, vertex, edge);
}

// fieldMax for the paired form (see fieldMaxIn).
GRASPQ_SCAN_CLONES
double fieldMaxPaired(const double* arms, const double* edges, Eigen::Index stride, int d, const double* n,
                      Eigen::Index begin, Eigen::Index count, double floor, Eigen::Index& vertex, int& edge) {
  return fieldMaxIn<true>(arms, edges, stride, d, n, begin, count, floor, vertex, edge);
}

#if defined(__GNUC__)
// Eight floats (one AVX2 vector; two SSE vectors in the default clone).
using Lane8f = float __attribute__((vector_size(32)));
#define GRASPQ_LOAD_LANE8F(name, pointer) \
  Lane8f name;                            \
  __builtin_memcpy(&name, (pointer), sizeof(Lane8f))

// The first pass of a filtered scan (filteredFieldMax): fieldMaxIn's lanes in single precision,
// from the float copies of the field arrays, all 8 vertices of a lane in one vector. Writes each
// lane's largest value to lane_max (padding masked) and returns the largest.
template <bool kPaired>
GRASPQ_INLINE inline float fieldLaneMaximaIn(const float* arms, const float* edges, Eigen::Index m, int d,
                                             const float* n, Eigen::Index begin, Eigen::Index count, float* lane_max) {
  const Eigen::Index end = begin + count;
  const float inf = std::numeric_limits<float>::infinity();
  const Lane8f vax = {n[0], n[0], n[0], n[0], n[0], n[0], n[0], n[0]};
  const Lane8f vay = {n[1], n[1], n[1], n[1], n[1], n[1], n[1], n[1]};
  const Lane8f vaz = {n[2], n[2], n[2], n[2], n[2], n[2], n[2], n[2]};
  const Lane8f vbx = {n[3], n[3], n[3], n[3], n[3], n[3], n[3], n[3]};
  const Lane8f vby = {n[4], n[4], n[4], n[4], n[4], n[4], n[4], n[4]};
  const Lane8f vbz = {n[5], n[5], n[5], n[5], n[5], n[5], n[5], n[5]};
  float best = -inf;
  for (Eigen::Index start = begin, lane = 0; start < end; start += kLanes, ++lane) {
    GRASPQ_LOAD_LANE8F(rx, arms + start);
    GRASPQ_LOAD_LANE8F(ry, arms + m + start);
    GRASPQ_LOAD_LANE8F(rz, arms + 2 * m + start);
    const Lane8f gx = vax + (vby * rz - vbz * ry);
    const Lane8f gy = vay + (vbz * rx - vbx * rz);
    const Lane8f gz = vaz + (vbx * ry - vby * rx);
    const float* e = edges + start;
    const auto rows = [&](const float* at, Lane8f& v) GRASPQ_INLINE {  // (by reference: no vector ABI)
      GRASPQ_LOAD_LANE8F(ex, at);
      GRASPQ_LOAD_LANE8F(ey, at + m);
      GRASPQ_LOAD_LANE8F(ez, at + 2 * m);
      v = ex * gx + ey * gy + ez * gz;
    };
    Lane8f top;
    if constexpr (kPaired) {
      Lane8f c;
      rows(e, c);
      Lane8f largest = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
      for (int j = 0; j < d / 2; ++j) {
        Lane8f v;
        rows(e + 3 * (1 + j) * m, v);
        const Lane8f a = v > -v ? v : -v;
        largest = a > largest ? a : largest;
      }
      top = c + largest;
    } else {
      top = Lane8f{-inf, -inf, -inf, -inf, -inf, -inf, -inf, -inf};
      for (int j = 0; j < d; ++j) {
        Lane8f v;
        rows(e + 3 * j * m, v);
        top = v > top ? v : top;
      }
    }
    if (end - start < kLanes) {
      const float left = static_cast<float>(end - start);
      const Lane8f index = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f};
      const Lane8f none = {-inf, -inf, -inf, -inf, -inf, -inf, -inf, -inf};
      top = index < left ? top : none;
    }
    const float value = std::max(std::max(std::max(top[0], top[1]), std::max(top[2], top[3])),
                                 std::max(std::max(top[4], top[5]), std::max(top[6], top[7])));
    lane_max[lane] = value;
    best = std::max(best, value);
  }
  return best;
}
#endif

// fieldMaxIn with a single-precision filter first: the float lanes give every lane's largest
// value within `error` of its double one (error bounds the rounding of both passes:
// SurfaceSupportIndex::filterError), so only the lanes whose float maximum is within 2 error of
// the best float maximum, and within error of `floor`, can hold the double maximum, and only
// those are scanned in double, in order. The result is fieldMaxIn's, to the bit, whenever the
// maximum exceeds floor (the same value, vertex and edge: a lane left out holds only values
// below the maximum); otherwise a value at most floor, with vertex = -1.
template <bool kPaired>
GRASPQ_INLINE inline double filteredFieldMaxIn(const double* arms, const double* edges, const float* arms_f,
                                               const float* edges_f, Eigen::Index m, int d, const double* n,
                                               double error, Eigen::Index begin, Eigen::Index count, double floor,
                                               Eigen::Index& vertex, int& edge) {
#if !defined(__GNUC__)  // no vector types: the double scan alone
  (void)arms_f, (void)edges_f, (void)error;
  return fieldMaxIn<kPaired>(arms, edges, m, d, n, begin, count, floor, vertex, edge);
#else
  const Eigen::Index lanes = (count + kLanes - 1) / kLanes;
  constexpr Eigen::Index kStackLanes = 16;  // a leaf has at most 6
  float stack_max[kStackLanes];
  thread_local std::vector<float> heap_max;
  float* lane_max = stack_max;
  if (lanes > kStackLanes) {
    if (static_cast<Eigen::Index>(heap_max.size()) < lanes) heap_max.resize(static_cast<std::size_t>(lanes));
    lane_max = heap_max.data();
  }
  const float nf[6] = {static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]),
                       static_cast<float>(n[3]), static_cast<float>(n[4]), static_cast<float>(n[5])};
  const double best_f = fieldLaneMaximaIn<kPaired>(arms_f, edges_f, m, d, nf, begin, count, lane_max);
  vertex = -1;
  edge = -1;
  if (best_f + error <= floor) return floor;  // no point above floor
  const double threshold = std::max(best_f - 2.0 * error, floor - error);
  // The candidate lanes in order; a lane's maximiser is looked for only when it beats the best
  // so far (and floor), so the first lane to reach the maximum keeps it, as in fieldMaxIn.
  double best = -std::numeric_limits<double>::infinity();
  for (Eigen::Index lane = 0; lane < lanes; ++lane) {
    if (static_cast<double>(lane_max[lane]) < threshold) continue;
    const Eigen::Index start = begin + lane * kLanes;
    Eigen::Index v = -1;
    int e = -1;
    const double value =
        fieldMaxIn<kPaired>(arms, edges, m, d, n, start, std::min(kLanes, begin + count - start), std::max(floor, best), v, e);
    if (value > best) {
      best = value;
      if (v >= 0) {
        vertex = v;
        edge = e;
      }
    }
  }
  if (!(best > floor)) {
    vertex = -1;
    edge = -1;
  }
  return best;
#endif
}

GRASPQ_SCAN_CLONES
double filteredFieldMax(const double* arms, const double* edges, const float* arms_f, const float* edges_f,
                        Eigen::Index stride, int d, const double* n, double error, Eigen::Index begin,
                        Eigen::Index count, double floor, Eigen::Index& vertex, int& edge) {
  return filteredFieldMaxIn<false>(arms, edges, arms_f, edges_f, stride, d, n, error, begin, count, floor, vertex, edge);
}

// filteredFieldMax for the paired form.
GRASPQ_SCAN_CLONES
double filteredFieldMaxPaired(const double* arms, const double* edges, const float* arms_f, const float* edges_f,
                              Eigen::Index stride, int d, const double* n, double error, Eigen::Index begin,
                              Eigen::Index count, double floor, Eigen::Index& vertex, int& edge) {
  return filteredFieldMaxIn<true>(arms, edges, arms_f, edges_f, stride, d, n, error, begin, count, floor, vertex, edge);
}

// The search frontier: a binary max-heap on the bound alone (std::pair's ordering would also
// compare node numbers, which costs without changing anything that matters).
struct FrontierEntry {
  double bound;
  int node;
};

void pushFrontier(std::vector<FrontierEntry>& heap, FrontierEntry entry) {
  heap.push_back(entry);
  std::size_t i = heap.size() - 1;
  while (i > 0) {
    const std::size_t parent = (i - 1) / 2;
    if (heap[parent].bound >= entry.bound) break;
    heap[i] = heap[parent];
    i = parent;
  }
  heap[i] = entry;
}

FrontierEntry popFrontier(std::vector<FrontierEntry>& heap) {
  const FrontierEntry top = heap.front();
  const FrontierEntry last = heap.back();
  heap.pop_back();
  const std::size_t size = heap.size();
  if (size == 0) return top;
  std::size_t i = 0;
  for (;;) {
    std::size_t child = 2 * i + 1;
    if (child >= size) break;
    if (child + 1 < size && heap[child + 1].bound > heap[child].bound) ++child;
    if (heap[child].bound <= last.bound) break;
    heap[i] = heap[child];
    i = child;
  }
  heap[i] = last;
  return top;
}

// The exact answers of a thread's last kRemembered queries, for SurfaceSupportIndex::query. On
// sphere.off, 23% of the flat scans were of a direction scanned within the 16 queries before (a
// facet's bound levels and its exact key, asked after other facets went to the top in between).
// (Plain members, constant-initialized: a thread_local with a dynamic initializer would cost a
// guard at every access.)
struct RecentAnswer {
  std::uint64_t serial = 0;  // the index's; 0: none
  double n[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double value = 0.0;
  int argmax = -1;
  bool answers(std::uint64_t index, const Wrench& d) const {
    return n[0] == d(0) && serial == index && n[1] == d(1) && n[2] == d(2) && n[3] == d(3) && n[4] == d(4) &&
           n[5] == d(5);
  }
};
struct RecentAnswers {
  static constexpr unsigned kRemembered = 16;
  RecentAnswer answers[kRemembered];
  unsigned next = 0;
  /// The last answer, if it is the one asked for.
  const RecentAnswer* last(std::uint64_t serial, const Wrench& n) const {
    const RecentAnswer& a = answers[(next - 1) % kRemembered];
    return a.answers(serial, n) ? &a : nullptr;
  }
  /// Any of the kRemembered but the last (last() looked at it), the most recent first.
  const RecentAnswer* findEarlier(std::uint64_t serial, const Wrench& n) const {
    for (unsigned back = 2; back <= kRemembered; ++back) {
      const RecentAnswer& a = answers[(next - back) % kRemembered];
      if (a.answers(serial, n)) return &a;
    }
    return nullptr;
  }
  void remember(std::uint64_t serial, const Wrench& n, double value, int argmax) {
    answers[next % kRemembered] = {serial, {n(0), n(1), n(2), n(3), n(4), n(5)}, value, argmax};
    ++next;
  }
};

}  // namespace

SurfaceSupportIndex::SurfaceSupportIndex(const Eigen::Ref<const WrenchPoints>& points, int cone_edges,
                                         const Eigen::Ref<const Points3>& arms,
                                         const SurfaceSupportIndexOptions& options)
    : options_(options), d_(cone_edges), serial_(++instances) {
  if (options_.leaf_vertices < 1) throw InputError("SurfaceSupportIndex: leaf_vertices must be >= 1");
  if (cone_edges < 1) throw InputError("SurfaceSupportIndex: cone_edges must be >= 1");
  if (arms.rows() == 0) throw InputError("SurfaceSupportIndex: empty point set");
  if (points.rows() != arms.rows() * cone_edges) {
    throw InputError("SurfaceSupportIndex: " + std::to_string(points.rows()) + " points for " +
                     std::to_string(arms.rows()) + " vertices of " + std::to_string(cone_edges) + " cone edges");
  }
  // The bound is only valid for points of the form (f, r x f) with |f| = 1: check it.
  for (Eigen::Index k = 0; k < arms.rows(); ++k) {
    const Eigen::Vector3d r = arms.row(k).transpose();
    for (int j = 0; j < d_; ++j) {
      const Wrench w = points.row(k * d_ + j).transpose();
      const Eigen::Vector3d f = w.head<3>();
      const double torque_error = (r.cross(f) - w.tail<3>()).norm();
      if (std::abs(f.norm() - 1.0) > 1e-9 || torque_error > 1e-9 * (1.0 + r.norm())) {
        throw InputError("SurfaceSupportIndex: point " + std::to_string(k * d_ + j) +
                         " is not (f, r x f) with a unit force f");
      }
    }
  }
  const int vertex_count = static_cast<int>(arms.rows());
  // Each vertex's mean edge direction (its inward normal), for the splits; freed after the build.
  mean_edges_.resize(3, vertex_count);
  for (int k = 0; k < vertex_count; ++k) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j = 0; j < d_; ++j) mean += points.row(k * d_ + j).head<3>().transpose();
    mean_edges_.col(k) = mean.normalized();
  }
  std::vector<int> vertices(static_cast<std::size_t>(vertex_count));
  std::iota(vertices.begin(), vertices.end(), 0);
  nodes_.reserve(static_cast<std::size_t>(4 * vertex_count / options_.leaf_vertices + 4));
  build(vertices, 0, vertex_count, points, arms);
  mean_edges_.resize(3, 0);
  root_ = nodes_[0];
  for (int k = 0; k < 6; ++k) root_group_.lo[k] = root_group_.hi[k] = Eigen::Array4d::Zero();  // unused lanes
  setLane(root_group_, 0, root_);
  root_group_.count = 1;
  wide_.reserve(nodes_.size() / 3 + 1);
  leaves_.reserve(nodes_.size() / 2 + 1);
  if (root_.left >= 0) fold(0);
  else reference(0);
  nodes_.clear();
  nodes_.shrink_to_fit();

  order_.resize(static_cast<std::size_t>(points.rows()));
  position_.resize(order_.size());
  for (int k = 0; k < vertex_count; ++k) {
    for (int j = 0; j < d_; ++j) {
      const int original = vertices[static_cast<std::size_t>(k)] * d_ + j;
      const int position = k * d_ + j;
      order_[static_cast<std::size_t>(position)] = original;
      position_[static_cast<std::size_t>(original)] = position;
    }
  }
  // The field form of the points, for the leaves and the flat scan: arms and cone edges in tree
  // order, with a lane of padding (fieldMax reads whole lanes). With an even d whose edges come in
  // opposite pairs about a centre (f_j + f_{j+d/2} the same for every j, as the cones of
  // friction_cone.h are), the paired form: the centre and the d/2 half-differences
  // (pairedEdgeValue), about two thirds of the memory and of the scan's work.
  const int half = d_ / 2;
  paired_ = d_ % 2 == 0;
  for (int v = 0; v < vertex_count && paired_; ++v) {
    const Eigen::Vector3d sum = points.row(v * d_).head<3>() + points.row(v * d_ + half).head<3>();
    for (int j = 1; j < half && paired_; ++j) {
      const Eigen::Vector3d other = points.row(v * d_ + j).head<3>() + points.row(v * d_ + j + half).head<3>();
      paired_ = (other - sum).cwiseAbs().maxCoeff() <= 1e-14;  // unit edges: a few roundings
    }
  }
  field_arms_.setZero(3, vertex_count + kLanes - 1);
  field_edges_.setZero(paired_ ? 3 * (1 + half) : 3 * d_, vertex_count + kLanes - 1);
  for (int k = 0; k < vertex_count; ++k) {
    const int v = vertices[static_cast<std::size_t>(k)];
    field_arms_.col(k) = arms.row(v).transpose();
    if (paired_) {
      field_edges_.block(0, k, 3, 1) =
          0.5 * (points.row(v * d_).head<3>() + points.row(v * d_ + half).head<3>()).transpose();
      for (int j = 0; j < half; ++j) {
        field_edges_.block(3 * (1 + j), k, 3, 1) =
            0.5 * (points.row(v * d_ + j).head<3>() - points.row(v * d_ + j + half).head<3>()).transpose();
      }
    } else {
      for (int j = 0; j < d_; ++j) field_edges_.block(3 * j, k, 3, 1) = points.row(v * d_ + j).head<3>().transpose();
    }
  }
  // The norm bound of the points the scans evaluate: the field form's edges f (u +- h_j in the
  // paired form) and torques r x f, whose values f . a + (r x f) . b are f . g(r). A scan rounds
  // f . g(r) within a few 1e-16 of (|u| + |h_j|) (|a| + |b| |r|) <= 2 F (|a| + R |b|), R the largest
  // |r|: NormBound's slack with torque_scale F R covers it.
  norm_.force = norm_.torque = 0.0;
  double arm_max = 0.0;
  field_edge_norm_ = 0.0;  // the largest edge row (f_j, or u and h_j), for filterError
  for (int k = 0; k < vertex_count; ++k) {
    const Eigen::Vector3d r = field_arms_.col(k);
    arm_max = std::max(arm_max, r.norm());
    for (Eigen::Index row = 0; row < field_edges_.rows(); row += 3) {
      field_edge_norm_ = std::max(field_edge_norm_, field_edges_.block(row, k, 3, 1).norm());
    }
    for (int j = 0; j < d_; ++j) {
      Eigen::Vector3d f;
      if (paired_) {
        const Eigen::Vector3d u = field_edges_.block(0, k, 3, 1), h = field_edges_.block(3 * (1 + j % half), k, 3, 1);
        f = j < half ? Eigen::Vector3d(u + h) : Eigen::Vector3d(u - h);
      } else {
        f = field_edges_.block(3 * j, k, 3, 1);
      }
      norm_.force = std::max(norm_.force, f.norm());
      norm_.torque = std::max(norm_.torque, r.cross(f).norm());
    }
  }
  norm_.torque_scale = std::max(norm_.torque, norm_.force * arm_max);
  // The float copies of the filter (filterError), when every value is well inside float's range.
  field_arm_norm_ = arm_max;
  const double largest = std::max(field_arms_.cwiseAbs().maxCoeff(), field_edges_.cwiseAbs().maxCoeff());
  filter_ = options_.single_precision_filter && largest < 1e15 && field_edge_norm_ * (1.0 + 2.0 * arm_max) > 1e-15;
  if (filter_) {
    field_arms_f_ = field_arms_.cast<float>();
    field_edges_f_ = field_edges_.cast<float>();
  }
  const std::size_t flat_bytes =
      static_cast<std::size_t>(vertex_count) * static_cast<std::size_t>(3 + field_edges_.rows()) * sizeof(double);
  // The probe runs on the tree alone (flat_ is still false).
  flat_ = size() <= options_.flat_scan_points || (flat_bytes <= options_.flat_probe_bytes && probeFavoursFlat());
}

bool SurfaceSupportIndex::probeFavoursFlat() const {
  // Instructions, in points scanned at a leaf: a visit (4 node bounds, the frontier) costs about
  // 200; a point of the flat scan, the leaves' kernel without a leaf's set-up, is set at 0.9, which
  // sends the symmetric grasps' round objects (the bundled ellipsoid) flat and the meshes where
  // random grasps run faster on the tree (spool, anchor, hand and the larger ones) to the tree
  // (docs/support-index.md, "Leaves in the field form").
  constexpr int kProbes = 32;
  constexpr double kVisitPoints = 200.0, kFlatPoint = 0.9;
  // Fixed directions, normally distributed coordinates by Box-Muller from a 64-bit LCG (Knuth's
  // MMIX constants): the same on every platform.
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  const auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(state >> 11) + 0.5) * 0x1.0p-53;
  };
  double work = 0.0;
  for (int probe = 0; probe < kProbes; ++probe) {
    Wrench n;
    for (int k = 0; k < 6; ++k) n(k) = std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * std::numbers::pi * uniform());
    const SupportBound bound = query(n.normalized());
    work += static_cast<double>(bound.points_scanned) + kVisitPoints * static_cast<double>(bound.nodes_visited);
  }
  return work > kProbes * kFlatPoint * static_cast<double>(size());
}

int SurfaceSupportIndex::build(std::vector<int>& vertices, int begin, int end, const Eigen::Ref<const WrenchPoints>& points,
                               const Eigen::Ref<const Points3>& arms) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Node node;
  node.begin = begin;
  node.end = end;
  // Ball around the arms: centre of their bounding box.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Eigen::Vector3d edge_sum = Eigen::Vector3d::Zero();
  for (int i = begin; i < end; ++i) {
    const int k = vertices[static_cast<std::size_t>(i)];
    lo = lo.cwiseMin(arms.row(k).transpose());
    hi = hi.cwiseMax(arms.row(k).transpose());
    for (int j = 0; j < d_; ++j) edge_sum += points.row(k * d_ + j).head<3>().transpose();
  }
  node.centre = 0.5 * (lo + hi);
  node.radius = 0.0;
  for (int i = begin; i < end; ++i) {
    node.radius = std::max(node.radius, (arms.row(vertices[static_cast<std::size_t>(i)]).transpose() - node.centre).norm());
  }
  // Cone around the edges: axis along their mean, half-angle to the farthest edge.
  node.cos_beta = -1.0;
  node.axis = Eigen::Vector3d::UnitX();
  if (edge_sum.norm() > 1e-9 * (end - begin) * d_) {
    node.axis = edge_sum.normalized();
    node.cos_beta = 1.0;
    for (int i = begin; i < end; ++i) {
      const int k = vertices[static_cast<std::size_t>(i)];
      for (int j = 0; j < d_; ++j) {
        const Eigen::Vector3d f = points.row(k * d_ + j).head<3>().transpose().normalized();
        node.cos_beta = std::min(node.cos_beta, node.axis.dot(f));
      }
    }
    // Rounding in the dot products above: widen the cone slightly.
    node.cos_beta = std::max(-1.0, node.cos_beta - 1e-12);
  }
  node.sin_beta = std::sqrt(std::max(0.0, 1.0 - node.cos_beta * node.cos_beta));
  node.lo.setConstant(std::numeric_limits<double>::infinity());
  node.hi.setConstant(-std::numeric_limits<double>::infinity());
  for (int i = begin; i < end; ++i) {
    const int k = vertices[static_cast<std::size_t>(i)];
    for (int j = 0; j < d_; ++j) {
      node.lo = node.lo.cwiseMin(points.row(k * d_ + j).transpose());
      node.hi = node.hi.cwiseMax(points.row(k * d_ + j).transpose());
    }
  }

  if (end - begin > options_.leaf_vertices) {
    // Split at the median of the widest coordinate of (arm, scale * mean edge direction): patches
    // that are small in position and in normal give tight bounds. The scale weighs an angle of
    // one radian like the half-size of the patch's bounding box.
    const double scale = 0.5 * (hi - lo).maxCoeff();
    auto coordinate = [&](int k, int axis) {
      return axis < 3 ? arms(k, axis) : scale * mean_edges_(axis - 3, k);
    };
    int axis = 0;
    double widest = -1.0;
    for (int a = 0; a < 6; ++a) {
      double low = std::numeric_limits<double>::infinity(), high = -low;
      for (int i = begin; i < end; ++i) {
        const double x = coordinate(vertices[static_cast<std::size_t>(i)], a);
        low = std::min(low, x);
        high = std::max(high, x);
      }
      if (high - low > widest) {
        widest = high - low;
        axis = a;
      }
    }
    const int middle = begin + (end - begin) / 2;
    std::nth_element(vertices.begin() + begin, vertices.begin() + middle, vertices.begin() + end,
                     [&](int p, int q) { return coordinate(p, axis) < coordinate(q, axis); });
    node.left = build(vertices, begin, middle, points, arms);
    node.right = build(vertices, middle, end, points, arms);
  }
  nodes_[static_cast<std::size_t>(index)] = node;
  return index;
}

int SurfaceSupportIndex::reference(int index) {
  const Node& node = nodes_[static_cast<std::size_t>(index)];
  if (node.left >= 0) return fold(index);
  leaves_.emplace_back(node.begin, node.end);
  return -static_cast<int>(leaves_.size());
}

void SurfaceSupportIndex::setLane(Group& group, int lane, const Node& node) {
  const Eigen::Index i = lane;
  group.cx(i) = node.centre.x();
  group.cy(i) = node.centre.y();
  group.cz(i) = node.centre.z();
  group.ax(i) = node.axis.x();
  group.ay(i) = node.axis.y();
  group.az(i) = node.axis.z();
  group.radius(i) = node.radius;
  group.cos_beta(i) = node.cos_beta;
  group.sin_beta(i) = node.sin_beta;
  for (int k = 0; k < 6; ++k) {
    group.lo[k](i) = node.lo(k);
    group.hi[k](i) = node.hi(k);
  }
}

#if defined(GRASPQ_GROUP_AVX2)
namespace {
__attribute__((target("avx2"), always_inline)) inline Lane4 load(const Eigen::Array4d& x) {
  return __builtin_ia32_loadupd256(x.data());
}
__attribute__((target("avx2"), always_inline)) inline Lane4 splat(double x) { return Lane4{x, x, x, x}; }
}  // namespace
// The same expressions as the search's group bound (same operations in the same order, no FMA),
// on 4 lanes at once.
__attribute__((target("avx2"))) void SurfaceSupportIndex::groupBoundsAvx2(const Group& group, const Wrench& n, double b_norm,
                                                                          double slack, double* out) {
  const Lane4 a0 = splat(n(0)), a1 = splat(n(1)), a2 = splat(n(2)), b0 = splat(n(3)), b1 = splat(n(4)), b2 = splat(n(5));
  const Lane4 cx = load(group.cx), cy = load(group.cy), cz = load(group.cz);
  const Lane4 gx = a0 + (b1 * cz - b2 * cy);
  const Lane4 gy = a1 + (b2 * cx - b0 * cz);
  const Lane4 gz = a2 + (b0 * cy - b1 * cx);
  const Lane4 g_square = gx * gx + gy * gy + gz * gz;
  const Lane4 g_norm = __builtin_ia32_sqrtpd256(g_square);
  const Lane4 g_axis = load(group.ax) * gx + load(group.ay) * gy + load(group.az) * gz;
  const Lane4 zero = splat(0.0);
  const Lane4 off_square = g_square - g_axis * g_axis;
  const Lane4 off_axis = __builtin_ia32_sqrtpd256(off_square > zero ? off_square : zero);
  const Lane4 cos_beta = load(group.cos_beta), sin_beta = load(group.sin_beta);
  const Lane4 cone = g_axis >= g_norm * cos_beta ? g_norm : g_axis * cos_beta + off_axis * sin_beta;
  Lane4 box = zero;
  for (int k = 0; k < 6; ++k) {
    const Lane4 nk = splat(n(k));
    const Lane4 low = nk * load(group.lo[k]), high = nk * load(group.hi[k]);
    const Lane4 top = low > high ? low : high;
    box = k == 0 ? top : box + top;
  }
  const Lane4 surface = cone + splat(b_norm) * load(group.radius);
  const Lane4 bound = (surface < box ? surface : box) + splat(slack);
  std::memcpy(out, &bound, sizeof bound);
}
#endif

int SurfaceSupportIndex::fold(int index) {
  const int group = static_cast<int>(wide_.size());
  wide_.emplace_back();
  Group folded;
  std::vector<int> lanes;
  for (const int child : {nodes_[static_cast<std::size_t>(index)].left, nodes_[static_cast<std::size_t>(index)].right}) {
    const Node& node = nodes_[static_cast<std::size_t>(child)];
    if (node.left < 0) {
      lanes.push_back(child);
    } else {
      lanes.push_back(node.left);
      lanes.push_back(node.right);
    }
  }
  for (std::size_t lane = 0; lane < lanes.size(); ++lane) setLane(folded, static_cast<int>(lane), nodes_[static_cast<std::size_t>(lanes[lane])]);
  for (int k = 0; k < 6; ++k) {
    for (auto lane = static_cast<Eigen::Index>(lanes.size()); lane < 4; ++lane) folded.lo[k](lane) = folded.hi[k](lane) = 0.0;
  }
  folded.count = static_cast<int>(lanes.size());
  for (std::size_t lane = 0; lane < lanes.size(); ++lane) folded.child[lane] = reference(lanes[lane]);
  wide_[static_cast<std::size_t>(group)] = folded;
  return group;
}

double SurfaceSupportIndex::pointValue(int point, const Wrench& n) const {
  // in the field form, as a leaf or the flat scan computes it
  const double direction[6] = {n(0), n(1), n(2), n(3), n(4), n(5)};
  const Eigen::Index p = position_[static_cast<std::size_t>(point)], m = field_arms_.cols(), i = p / d_;
  const int j = static_cast<int>(p % d_);
  double gx, gy, gz;
  fieldAt(field_arms_.data(), m, direction, i, gx, gy, gz);
  return paired_ ? pairedEdgeValue(field_edges_.data(), m, i, j, d_, gx, gy, gz)
                 : edgeValue(field_edges_.data(), m, i, j, gx, gy, gz);
}

SupportBound SurfaceSupportIndex::query(const Wrench& n, std::size_t node_budget, int hint) const {
  SupportBound result{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  // The last exact answers on this thread: a facet whose bound came out exact asks again, with the
  // same normal, for its next levels and its exact key, often after other facets' queries (it
  // went back into the queue behind them). (serial_ tells indexes apart: an address may be
  // reused by a later index.)
  thread_local RecentAnswers recent;
  // Only a flat index looks further back than the last answer: on the tree meshes, whose searches
  // for a facet's next level resume their stopped searches, the longer look-up cost more
  // instructions than it saved (+2% on bunny-70k.stl, +0.8% on elephant.off).
  const RecentAnswer* known = recent.last(serial_, n);
  if (known == nullptr && flat_ && node_budget != 1) known = recent.findEarlier(serial_, n);
  if (known != nullptr) {
    result.lower = result.upper = known->value;
    result.argmax = known->argmax;
    return result;
  }
  // A small point set is scanned whole (see SurfaceSupportIndexOptions::flat_scan_points): one
  // vectorized pass costs less than a search that ties everywhere. A 1-node budget still gets the
  // tree's cheap root bound.
  const double direction[6] = {n(0), n(1), n(2), n(3), n(4), n(5)};  // for fieldMax
  if (flat_ && node_budget != 1) {
    Eigen::Index vertex = -1;
    int edge = -1;
    const double value = scanField(direction, 0, vertexCount(), -std::numeric_limits<double>::infinity(), vertex, edge);
    const int best = static_cast<int>(vertex) * d_ + edge;
    result.nodes_visited = 1;
    result.points_scanned = size();
    result.lower = result.upper = value;
    result.argmax = order_[static_cast<std::size_t>(best)];
    recent.remember(serial_, n, value, result.argmax);
    return result;
  }
  if (hint >= 0 && static_cast<std::size_t>(hint) < position_.size()) {
    result.lower = pointValue(hint, n);
    result.argmax = hint;
  }
  const Eigen::Vector3d a = n.head<3>(), b = n.tail<3>();
  const double b_norm = b.norm();
  // Rounding: the leaves compute f . g(r) with g(r) rounded, so a relative slack keeps each bound
  // an upper bound of those computed values too. It is computed once per query from the root, whose
  // terms bound every node's: a node's arms lie in the root's ball (centre c, radius R), so its
  // centre (the middle of their bounding box) is within sqrt(3) R < 2 R of c and its radius below
  // 3 R; hence |g0| <= |a| + |b| (|c| + 2 R), and its box lies in the root's box.
  const Node& root = root_;
  const double c_norm = root.centre.norm(), r_root = root.radius;
  const double slack = 1e-12 * (2.0 * a.norm() + b_norm * (2.0 * c_norm + 7.0 * r_root) +
                                n.cwiseAbs().dot(root.hi.cwiseAbs().cwiseMax(root.lo.cwiseAbs())));
  // A node's bound: the smaller of the surface bound (header) and the box bound, both upper
  // bounds of n . w for every point w below the node, plus the rounding slack; for the up to 4
  // children of a group at once, lane by lane (the root is a group of one).
#if defined(GRASPQ_GROUP_AVX2)
  static const bool avx2 = __builtin_cpu_supports("avx2");
#endif
  const auto group_bounds = [&](const Group& group) GRASPQ_INLINE {
#if defined(GRASPQ_GROUP_AVX2)
    if (avx2) {
      Eigen::Array4d out;
      groupBoundsAvx2(group, n, b_norm, slack, out.data());
      return out;
    }
#endif
    const Eigen::Array4d gx = a(0) + (b(1) * group.cz - b(2) * group.cy);
    const Eigen::Array4d gy = a(1) + (b(2) * group.cx - b(0) * group.cz);
    const Eigen::Array4d gz = a(2) + (b(0) * group.cy - b(1) * group.cx);
    const Eigen::Array4d g_square = gx * gx + gy * gy + gz * gz;
    const Eigen::Array4d g_norm = g_square.sqrt();
    const Eigen::Array4d g_axis = group.ax * gx + group.ay * gy + group.az * gz;
    const Eigen::Array4d off_axis = (g_square - g_axis * g_axis).max(0.0).sqrt();
    // |g0| cos(max(0, theta0 - beta)) without trigonometry.
    const Eigen::Array4d cone =
        (g_axis >= g_norm * group.cos_beta).select(g_norm, g_axis * group.cos_beta + off_axis * group.sin_beta);
    // The box: sum_k max(n_k lo_k, n_k hi_k) >= n . w for every w in it.
    Eigen::Array4d box = (n(0) * group.lo[0]).max(n(0) * group.hi[0]);
    for (int k = 1; k < 6; ++k) box += (n(k) * group.lo[k]).max(n(k) * group.hi[k]);
    return Eigen::Array4d((cone + b_norm * group.radius).min(box) + slack);
  };
  // Best-first: `current` is the node with the largest bound; the heap holds the others. Going
  // straight to the best child when it still has the largest bound saves a push and a pop.
  //
  // A search stopped by its budget is kept (per thread, a few at a time) and resumed when the
  // same direction comes back with a larger budget or none: a facet at the top of the queue asks
  // for its bound levels and its exact key in turn, and each continues the previous search instead
  // of starting again from the root. Resuming is exact: the kept frontier holds every unvisited
  // patch that was not pruned, and a patch is pruned only against a value attained by a point.
  struct Search {
    std::uint64_t serial = 0;  // 0: empty slot
    Wrench n;
    std::vector<FrontierEntry> frontier;
    double lower = 0.0, current_bound = 0.0;
    int argmax = -1, current = 0;
    std::size_t visits = 0;
  };
  constexpr std::size_t kKept = 4;
  thread_local Search kept[kKept];
  thread_local std::size_t next_slot = 0;
  // A visit bounds up to 4 nodes (a group's children): a budget of k nodes allows ceil(k / 4)
  // visits, at least 1 (header).
  const std::size_t visit_budget = node_budget == 0 ? 0 : (node_budget + 3) / 4;
  Search* search = nullptr;
  for (Search& slot : kept) {
    if (slot.serial == serial_ && slot.n == n && (visit_budget == 0 || slot.visits < visit_budget)) search = &slot;
  }
  double current_bound;
  int current;
  std::size_t visits = 0;
  if (search != nullptr) {
    if (search->lower >= result.lower) {
      result.lower = search->lower;
      result.argmax = search->argmax;
    }
    current_bound = search->current_bound;
    current = search->current;
    visits = search->visits;
  } else {
    search = &kept[next_slot];
    next_slot = (next_slot + 1) % kKept;
    search->frontier.clear();
    current_bound = group_bounds(root_group_)(0);
    current = wide_.empty() ? -1 : 0;  // a group, or a leaf (-leaf - 1)
  }
  search->serial = 0;  // in use; kept again only if the budget stops it
  std::vector<FrontierEntry>& frontier = search->frontier;
  bool have_current = true;
  for (;;) {
    if (!have_current) {
      if (frontier.empty()) break;
      const FrontierEntry top = popFrontier(frontier);
      current_bound = top.bound;
      current = top.node;
    }
    if (current_bound <= result.lower) break;  // nothing left can beat the best point: exact
    if (visit_budget > 0 && visits >= visit_budget) {
      result.upper = std::max(current_bound, result.lower);
      search->serial = serial_;
      search->n = n;
      search->lower = result.lower;
      search->argmax = result.argmax;
      search->current_bound = current_bound;
      search->current = current;
      search->visits = visits;
      return result;
    }
    ++visits;
    ++result.nodes_visited;
    have_current = false;
    if (current < 0) {
      const auto [first, last_vertex] = leaves_[static_cast<std::size_t>(-current - 1)];
      Eigen::Index vertex = -1;
      int edge = -1;
      const double value = scanField(direction, first, last_vertex - first, result.lower, vertex, edge);
      result.points_scanned += static_cast<std::size_t>((last_vertex - first) * d_);
      if (value > result.lower) {
        result.lower = value;
        result.argmax = order_[static_cast<std::size_t>(static_cast<int>(vertex) * d_ + edge)];
      }
      continue;
    }
    const Group& group = wide_[static_cast<std::size_t>(current)];
    const Eigen::Array4d bounds = group_bounds(group);
    int near = -1;
    double near_bound = result.lower;
    for (int lane = 0; lane < group.count; ++lane) {
      const double bound = bounds(lane);
      if (bound <= result.lower) continue;
      if (bound > near_bound) {
        if (near >= 0) pushFrontier(frontier, {near_bound, group.child[near]});
        near = lane;
        near_bound = bound;
      } else {
        pushFrontier(frontier, {bound, group.child[lane]});
      }
    }
    if (near >= 0) {
      if (frontier.empty() || near_bound >= frontier.front().bound) {
        current = group.child[near];
        current_bound = near_bound;
        have_current = true;
      } else {
        pushFrontier(frontier, {near_bound, group.child[near]});
      }
    }
  }
  result.upper = result.lower;
  recent.remember(serial_, n, result.lower, result.argmax);
  return result;
}

double SurfaceSupportIndex::filterError(const double* direction) const {
  // A value is f . g with g = a + b x r; with every input rounded to float (relative 2^-24) and
  // about 5 roundings for each coordinate of g and 3 for the dot product, a row's float value is
  // within 9 sqrt(3) u E (|a| + 2 |b| R) of its exact value (u = 2^-24, E the largest edge row
  // norm, R the largest arm), the paired form's c + |delta| within twice that plus the last
  // addition's rounding: under 36 u E (|a| + 2 |b| R). 64 u covers both passes (the double one
  // is 2^29 times finer) with room; the absolute term covers underflow.
  const double a = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  const double b = std::sqrt(direction[3] * direction[3] + direction[4] * direction[4] + direction[5] * direction[5]);
  const double scale = field_edge_norm_ * (a + 2.0 * b * field_arm_norm_);
  if (!filter_ || !(scale < 1e15 && scale > 1e-15)) return std::numeric_limits<double>::infinity();
  return 64.0 * 0x1.0p-24 * scale + 1e-30;
}

double SurfaceSupportIndex::scanField(const double* direction, Eigen::Index begin, Eigen::Index count, double floor,
                                      Eigen::Index& vertex, int& edge) const {
  if (const double error = filterError(direction); error < std::numeric_limits<double>::infinity()) {
    return paired_ ? filteredFieldMaxPaired(field_arms_.data(), field_edges_.data(), field_arms_f_.data(),
                                            field_edges_f_.data(), field_arms_.cols(), d_, direction, error, begin,
                                            count, floor, vertex, edge)
                   : filteredFieldMax(field_arms_.data(), field_edges_.data(), field_arms_f_.data(), field_edges_f_.data(),
                                      field_arms_.cols(), d_, direction, error, begin, count, floor, vertex, edge);
  }
  return paired_ ? fieldMaxPaired(field_arms_.data(), field_edges_.data(), field_arms_.cols(), d_, direction, begin,
                                  count, floor, vertex, edge)
                 : fieldMax(field_arms_.data(), field_edges_.data(), field_arms_.cols(), d_, direction, begin, count,
                            floor, vertex, edge);
}

double SurfaceSupportIndex::magnitude() const {
  return root_.hi.cwiseAbs().cwiseMax(root_.lo.cwiseAbs()).sum();
}

std::size_t SurfaceSupportIndex::memoryBytes() const {
  return 2 * order_.size() * sizeof(int) + sizeof(Node) + wide_.size() * sizeof(Group) +
         leaves_.size() * sizeof(std::pair<int, int>) +
         static_cast<std::size_t>(field_arms_.size() + field_edges_.size()) * sizeof(double) +
         static_cast<std::size_t>(field_arms_f_.size() + field_edges_f_.size()) * sizeof(float);
}

}  // namespace graspq
