#pragma once
// The arithmetic of PhaseTracker's belief update (private to the analysis module), as plain loops
// over raw arrays. With GCC each kernel is compiled twice, for AVX2 and for the baseline x86-64
// ISA, and the loader picks one (target_clones); Clang 14, sanitizer and non-x86 builds get the
// baseline only. The kernels are element-wise with every sum taken in one fixed order and no fused
// multiply-add, so both versions give bit-identical results: a recorded session replays to the
// same numbers on any machine.
//
// Layout: a belief is `rows` frequency rows of `n` phase bins, row-major, in single precision
// (half the memory traffic of a cold belief, twice the lanes; its values lie in [1e-28, 1]).
namespace aspace::analysis::detail {

/// Σ v[0..n) in double precision, in a fixed order (eight interleaved partial sums, combined pairwise).
double orderedSum(const float* v, int n);

/// Each row's fractional cyclic shift with diffusion: dst[r][i] = Σ_k taps[4r+k]·src[r][(i − offsets[r] − k) mod n].
/// offsets[r] ≥ −1 and ≤ n − 3 (PhaseTrackerTables guarantees it).
void shiftRows(const float* src, float* dst, int rows, int n, const float* taps, const int* offsets);

/// Frequency drift between neighbouring rows (reflecting at the ends), then, when `weight` is not
/// null, the frame's likelihood: out[r][i] = weight[i]·(a·v + c) with v the drifted value (the
/// belief is stored as a·raw + c, see PhaseTracker). Accumulates colsum[i] = Σ_r out[r][i] and
/// rowsum[r] = Σ_i out[r][i] when those are not null. mu = 0 or rows = 1: no drift.
void driftRows(const float* shifted, float* out, int rows, int n, float mu, const float* weight, float a, float c,
               float* colsum, float* rowsum);

/// belief[r][i] = weight[i]·(a·belief[r][i] + c) in place, with the same sums (a frame without prediction).
void weightRows(float* belief, int rows, int n, const float* weight, float a, float c, float* colsum, float* rowsum);

/// Column and row sums only.
void sumRows(const float* belief, int rows, int n, float* colsum, float* rowsum);

/// distance[i] = Σ_k w[k]·(samples[k·n + i] − y[k])², samples column-major (n bins × m dimensions).
void weightedDistances(const double* samples, const double* w, const double* y, int n, int m, double* distance);

}  // namespace aspace::analysis::detail
