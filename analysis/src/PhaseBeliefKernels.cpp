#include "PhaseBeliefKernels.h"

#include <algorithm>

// AVX2 and baseline versions of each kernel, chosen when the library is loaded: with GCC only
// (Clang 14 does not make the clones) and not under the sanitizers (their run-time does not expect
// ifunc resolvers to run before it starts). "avx2" without "fma": a fused multiply-add would round
// differently from the baseline version.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer) || __has_feature(memory_sanitizer)
#define ASPACE_NO_CLONES 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__)
#define ASPACE_NO_CLONES 1
#endif
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && !defined(ASPACE_NO_CLONES)
#define ASPACE_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ASPACE_VECTOR_CLONES
#endif

namespace aspace::analysis::detail {

namespace {
// Eight interleaved partial sums (they vectorise without reordering any one of them), combined pairwise.
template <typename Sum, typename T>
inline Sum sum8(const T* __restrict v, int n) {
  Sum acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int i = 0;
  for (; i + 8 <= n; i += 8)
    for (int j = 0; j < 8; ++j) acc[j] += v[i + j];
  for (int j = 0; i + j < n; ++j) acc[j] += v[i + j];
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
}
}  // namespace

ASPACE_VECTOR_CLONES
double orderedSum(const float* __restrict v, int n) { return sum8<double>(v, n); }

ASPACE_VECTOR_CLONES
void shiftRows(const float* __restrict src, float* __restrict dst, int rows, int n, const float* __restrict taps,
               const int* __restrict offsets) {
  for (int r = 0; r < rows; ++r) {
    const float* s = src + static_cast<long>(r) * n;
    float* d = dst + static_cast<long>(r) * n;
    const int o = offsets[r];
    const float w0 = taps[4 * r], w1 = taps[4 * r + 1], w2 = taps[4 * r + 2], w3 = taps[4 * r + 3];
    // Where no tap wraps around the cycle the four sources are contiguous runs of the row (the loop
    // vectorises); the few bins at either end take their sources modulo n.
    const int lo = std::clamp(o + 3, 0, n), hi = std::clamp(n + o, lo, n);
    const float* e = s - o;
    for (int i = lo; i < hi; ++i) d[i] = ((w0 * e[i] + w1 * e[i - 1]) + w2 * e[i - 2]) + w3 * e[i - 3];
    const auto at = [&](int j) { return s[j < 0 ? j + n : (j >= n ? j - n : j)]; };  // j in [−n, 2n)
    for (int i = 0; i < lo; ++i) d[i] = ((w0 * at(i - o) + w1 * at(i - o - 1)) + w2 * at(i - o - 2)) + w3 * at(i - o - 3);
    for (int i = hi; i < n; ++i) d[i] = ((w0 * at(i - o) + w1 * at(i - o - 1)) + w2 * at(i - o - 2)) + w3 * at(i - o - 3);
  }
}

namespace {
inline void finishRow(const float* row, int r, int n, float* colsum, float* rowsum) {
  if (colsum != nullptr) {
    if (r == 0)
      for (int i = 0; i < n; ++i) colsum[i] = row[i];
    else
      for (int i = 0; i < n; ++i) colsum[i] += row[i];
  }
  if (rowsum != nullptr) rowsum[r] = sum8<float>(row, n);
}
}  // namespace

ASPACE_VECTOR_CLONES
void driftRows(const float* __restrict shifted, float* __restrict out, int rows, int n, float mu,
               const float* __restrict weight, float a, float c, float* __restrict colsum, float* __restrict rowsum) {
  const bool drift = rows > 1 && mu != 0;
  const float keep = 1 - 2 * mu;
  for (int r = 0; r < rows; ++r) {
    const float* s = shifted + static_cast<long>(r) * n;
    const float* lo = shifted + static_cast<long>(r == 0 ? 0 : r - 1) * n;
    const float* hi = shifted + static_cast<long>(r == rows - 1 ? rows - 1 : r + 1) * n;
    float* o = out + static_cast<long>(r) * n;
    if (drift && weight != nullptr) {
      for (int i = 0; i < n; ++i) o[i] = weight[i] * (a * (keep * s[i] + mu * (lo[i] + hi[i])) + c);
    } else if (drift) {
      for (int i = 0; i < n; ++i) o[i] = keep * s[i] + mu * (lo[i] + hi[i]);
    } else if (weight != nullptr) {
      for (int i = 0; i < n; ++i) o[i] = weight[i] * (a * s[i] + c);
    } else {
      for (int i = 0; i < n; ++i) o[i] = s[i];
    }
    finishRow(o, r, n, colsum, rowsum);
  }
}

ASPACE_VECTOR_CLONES
void weightRows(float* __restrict belief, int rows, int n, const float* __restrict weight, float a, float c,
                float* __restrict colsum, float* __restrict rowsum) {
  for (int r = 0; r < rows; ++r) {
    float* b = belief + static_cast<long>(r) * n;
    for (int i = 0; i < n; ++i) b[i] = weight[i] * (a * b[i] + c);
    finishRow(b, r, n, colsum, rowsum);
  }
}

ASPACE_VECTOR_CLONES
void sumRows(const float* __restrict belief, int rows, int n, float* __restrict colsum, float* __restrict rowsum) {
  for (int r = 0; r < rows; ++r) finishRow(belief + static_cast<long>(r) * n, r, n, colsum, rowsum);
}

ASPACE_VECTOR_CLONES
void weightedDistances(const double* __restrict samples, const double* __restrict w, const double* __restrict y, int n,
                       int m, double* __restrict distance) {
  for (int i = 0; i < n; ++i) distance[i] = 0;
  for (int k = 0; k < m; ++k) {
    const double* s = samples + static_cast<long>(k) * n;
    const double wk = w[k], yk = y[k];
    for (int i = 0; i < n; ++i) {
      const double t = s[i] - yk;
      distance[i] += wk * (t * t);
    }
  }
}

}  // namespace aspace::analysis::detail
