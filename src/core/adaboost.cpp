/**
 * @file adaboost.cpp
 * @brief Table 1 of Rottmann et al. 2005 with the exact presorted stump search of boosting.md sections 2 and 3.
 */
#include "semantic_places/core/adaboost.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>
#include <utility>

namespace semantic_places
{
namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
constexpr double NOT_A_NUMBER = std::numeric_limits<double>::quiet_NaN();
/// |r_t| is clamped to 1 - MAX_EDGE_GAP so that alpha_t stays finite (boosting.md section 1, "Guards").
constexpr double MAX_EDGE_GAP = 1e-10;
/// Added to a prefix sum: -Inf removes a rank that is not a cut from a running maximum, 0 keeps a cut.
constexpr double CUT_OR_MINUS_INF[2] = {-INF, 0.0};
/// The same for running minima.
constexpr double CUT_OR_PLUS_INF[2] = {INF, 0.0};

double secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Runs fn(worker) for worker = 0 .. threads-1, worker 0 on the calling thread.
template <typename Fn>
void runWorkers(int threads, Fn fn)
{
  if (threads <= 1)
  {
    fn(0);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t)
  {
    pool.emplace_back(fn, t);
  }
  fn(0);
  for (std::thread& th : pool)
  {
    th.join();
  }
}

/**
 * The cut between two distinct sorted values: their midpoint, computed in double, where it lies strictly between
 * them (the sum of two floats is exact in double). Infinite ends get the largest finite double instead, so that
 * the strict comparisons of Eq. 1 and Eq. 2 still separate them.
 */
double cutBetween(float below, float above)
{
  const double lo = below;
  const double hi = above;
  if (std::isinf(lo) && std::isinf(hi))
  {
    return 0.0;
  }
  if (std::isinf(hi))
  {
    return std::numeric_limits<double>::max();
  }
  if (std::isinf(lo))
  {
    return -std::numeric_limits<double>::max();
  }
  return 0.5 * (lo + hi);
}

/// Order-preserving unsigned key of a float (NaN excluded): negative values flipped, positive ones offset.
std::uint32_t sortKey(float v)
{
  std::uint32_t u = 0;
  static_assert(sizeof(u) == sizeof(v), "float must be 32 bits");
  std::memcpy(&u, &v, sizeof(u));
  return (u & 0x80000000u) != 0 ? ~u : (u | 0x80000000u);
}

/**
 * Stable LSD radix sort of the indices 0..n-1 by col[index] (3 passes of 11 bits); ties keep index order.
 * keys/tmp_keys/tmp_idx are scratch buffers.
 */
void radixSortIndices(const float* col, std::size_t n, std::uint32_t* idx, std::vector<std::uint32_t>* keys,
                      std::vector<std::uint32_t>* tmp_keys, std::vector<std::uint32_t>* tmp_idx)
{
  keys->resize(n);
  tmp_keys->resize(n);
  tmp_idx->resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    (*keys)[i] = sortKey(col[i]);
    idx[i] = static_cast<std::uint32_t>(i);
  }
  std::uint32_t* src_k = keys->data();
  std::uint32_t* src_i = idx;
  std::uint32_t* dst_k = tmp_keys->data();
  std::uint32_t* dst_i = tmp_idx->data();
  constexpr int BITS = 11;
  constexpr std::uint32_t BUCKETS = 1u << BITS;
  std::array<std::size_t, BUCKETS> count{};
  for (int pass = 0; pass < 3; ++pass)
  {
    const int shift = pass * BITS;
    count.fill(0);
    for (std::size_t i = 0; i < n; ++i)
    {
      ++count[(src_k[i] >> shift) & (BUCKETS - 1)];
    }
    std::size_t sum = 0;
    for (std::size_t& c : count)
    {
      const std::size_t here = c;
      c = sum;
      sum += here;
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::size_t pos = count[(src_k[i] >> shift) & (BUCKETS - 1)]++;
      dst_k[pos] = src_k[i];
      dst_i[pos] = src_i[i];
    }
    std::swap(src_k, dst_k);
    std::swap(src_i, dst_i);
  }
  // Three passes: the result is in the scratch buffers; copy it back.
  if (src_i != idx)
  {
    std::copy(src_i, src_i + n, idx);
  }
}

// --------------------------------------------------------------------------------------------------------------
// The per-feature sweeps (boosting.md section 2). With S_k the prefix sum of d_i y_i over ranks 0..k and R the
// total, an Eq. 1 stump cutting after rank k has r = 2 S_k - R (p = +1: "+1 below") or R - 2 S_k (p = -1); an
// Eq. 2 stump with the group range I inside has r = p (2 sum_I - R). The best |r| is therefore max(2 max - R,
// R - 2 min) over cut prefix sums (Eq. 1) or over contiguous group sums (Eq. 2, Kadane on prefix sums). Only
// non-empty ranges that are not the whole set count (constant classifiers are excluded). A range that ends at the
// last rank is the complement of a prefix, which has the same |r| with the other polarity, so the Eq. 2 sweep only
// needs the ranges that end at a cut. Several features are swept at once so that their independent add chains
// overlap; every feature's arithmetic is the same as when swept alone.

/// Best |r| of Eq. 1 stumps for B features at once.
template <typename Index, int B>
void sweepThreshold(const Index* const* order, const std::uint8_t* const* cut, const double* wy, std::size_t n,
                    double* r_out)
{
  double s[B];
  double mx[B];
  double mn[B];
  for (int b = 0; b < B; ++b)
  {
    s[b] = 0.0;
    mx[b] = -INF;
    mn[b] = INF;
  }
  for (std::size_t k = 0; k < n; ++k)
  {
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
    {
      s[b] += wy[order[b][k]];
      const std::uint8_t c = cut[b][k];
      mx[b] = std::max(mx[b], s[b] + CUT_OR_MINUS_INF[c]);
      mn[b] = std::min(mn[b], s[b] + CUT_OR_PLUS_INF[c]);
    }
  }
  for (int b = 0; b < B; ++b)
  {
    const double total = s[b];
    r_out[b] = std::max(2.0 * mx[b] - total, total - 2.0 * mn[b]);
  }
}

/// Best |r| of Eq. 2 stumps (which include the Eq. 1 ones) for B features at once.
template <typename Index, int B>
void sweepInterval(const Index* const* order, const std::uint8_t* const* cut, const double* wy, std::size_t n,
                   double* r_out)
{
  double s[B];
  double imax[B];  // max sum over a group range ending at a cut
  double imin[B];  // min sum over a group range ending at a cut
  double mx0[B];   // max(0, prefix sums at cuts): a range starts at rank 0 (prefix sum 0) or after an earlier cut
  double mn0[B];   // min(0, prefix sums at cuts)
  for (int b = 0; b < B; ++b)
  {
    s[b] = 0.0;
    imax[b] = -INF;
    imin[b] = INF;
    mx0[b] = 0.0;
    mn0[b] = 0.0;
  }
  for (std::size_t k = 0; k < n; ++k)
  {
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
    {
      s[b] += wy[order[b][k]];
      const std::uint8_t c = cut[b][k];
      const double up = s[b] + CUT_OR_MINUS_INF[c];
      const double down = s[b] + CUT_OR_PLUS_INF[c];
      imax[b] = std::max(imax[b], up - mn0[b]);
      imin[b] = std::min(imin[b], down - mx0[b]);
      mx0[b] = std::max(mx0[b], up);
      mn0[b] = std::min(mn0[b], down);
    }
  }
  for (int b = 0; b < B; ++b)
  {
    const double total = s[b];
    r_out[b] = std::max(2.0 * imax[b] - total, total - 2.0 * imin[b]);
  }
}

/// sweepThreshold for features without ties in the subset: every rank but the last is a cut, no flags needed.
template <typename Index, int B>
void sweepThresholdNoTies(const Index* const* order, const double* wy, std::size_t n, double* r_out)
{
  double s[B];
  double mx[B];
  double mn[B];
  for (int b = 0; b < B; ++b)
  {
    s[b] = 0.0;
    mx[b] = -INF;
    mn[b] = INF;
  }
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
    {
      s[b] += wy[order[b][k]];
      const double v = s[b] + 0.0;  // the same value as in sweepThreshold (-0 becomes +0)
      mx[b] = std::max(mx[b], v);
      mn[b] = std::min(mn[b], v);
    }
  }
  for (int b = 0; b < B; ++b)
  {
    s[b] += wy[order[b][n - 1]];
    const double total = s[b];
    r_out[b] = std::max(2.0 * mx[b] - total, total - 2.0 * mn[b]);
  }
}

/// sweepInterval for features without ties in the subset.
template <typename Index, int B>
void sweepIntervalNoTies(const Index* const* order, const double* wy, std::size_t n, double* r_out)
{
  double s[B];
  double mx0[B];
  double mn0[B];
  double imax[B];
  double imin[B];
  for (int b = 0; b < B; ++b)
  {
    s[b] = 0.0;
    mx0[b] = 0.0;
    mn0[b] = 0.0;
    imax[b] = -INF;
    imin[b] = INF;
  }
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
    {
      s[b] += wy[order[b][k]];
      const double v = s[b] + 0.0;
      imax[b] = std::max(imax[b], v - mn0[b]);
      imin[b] = std::min(imin[b], v - mx0[b]);
      mx0[b] = std::max(mx0[b], v);
      mn0[b] = std::min(mn0[b], v);
    }
  }
  for (int b = 0; b < B; ++b)
  {
    s[b] += wy[order[b][n - 1]];
    const double total = s[b];
    r_out[b] = std::max(2.0 * imax[b] - total, total - 2.0 * imin[b]);
  }
}

/// The stump found by a sweep, as ranks: ranks first..last get the vote inside, the others -inside.
struct RankStump
{
  std::size_t first = 0;
  std::size_t last = 0;
  int inside = 1;
  bool valid = false;
};

/**
 * Repeats the sweep of one feature with the same arithmetic (hence the same extremes) and returns where the best
 * stump is: the first rank that reaches the extreme.
 */
template <typename Index>
RankStump locateStump(const Index* order, const std::uint8_t* cut, const double* wy, std::size_t n, bool interval)
{
  RankStump out;
  double s = 0.0;
  double mx = -INF;
  double mn = INF;
  std::size_t mx_rank = 0;  // threshold: the cut rank; interval: the rank after it
  std::size_t mn_rank = 0;
  if (!interval)
  {
    for (std::size_t k = 0; k < n; ++k)
    {
      s += wy[order[k]];
      if (cut[k] != 0)
      {
        const double v = s + 0.0;
        if (mx < v)
        {
          mx = v;
          mx_rank = k;
        }
        if (v < mn)
        {
          mn = v;
          mn_rank = k;
        }
      }
    }
    if (mx == -INF)
    {
      return out;
    }
    const double total = s;
    const double r_plus = 2.0 * mx - total;
    const double r_minus = total - 2.0 * mn;
    out.valid = true;
    out.first = 0;
    if (!(r_plus < r_minus))
    {
      out.last = mx_rank;
      out.inside = 1;
    }
    else
    {
      out.last = mn_rank;
      out.inside = -1;
    }
    return out;
  }
  double imax = -INF;
  double imin = INF;
  double mx0 = 0.0;
  double mn0 = 0.0;
  std::size_t imax_first = 0;
  std::size_t imax_last = 0;
  std::size_t imin_first = 0;
  std::size_t imin_last = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    s += wy[order[k]];
    if (cut[k] != 0)
    {
      const double v = s + 0.0;
      const double c_max = v - mn0;
      if (imax < c_max)
      {
        imax = c_max;
        imax_first = mn_rank;
        imax_last = k;
      }
      const double c_min = v - mx0;
      if (c_min < imin)
      {
        imin = c_min;
        imin_first = mx_rank;
        imin_last = k;
      }
      if (mx0 < v)
      {
        mx0 = v;
        mx_rank = k + 1;
      }
      if (v < mn0)
      {
        mn0 = v;
        mn_rank = k + 1;
      }
    }
  }
  if (imax == -INF)
  {
    return out;
  }
  const double total = s;
  const double r_plus = 2.0 * imax - total;
  const double r_minus = total - 2.0 * imin;
  out.valid = true;
  if (!(r_plus < r_minus))
  {
    out.first = imax_first;
    out.last = imax_last;
    out.inside = 1;
  }
  else
  {
    out.first = imin_first;
    out.last = imin_last;
    out.inside = -1;
  }
  return out;
}

/**
 * Converts ranks to Eq. 1 / Eq. 2 parameters. value_at(k) is the feature value at rank k. A range touching an end
 * is an Eq. 1 stump: a prefix "inside" vote below the cut is p = inside; a suffix is p = -inside.
 */
template <typename CutAfter>
WeakClassifier rangeToWeak(const RankStump& rs, std::size_t n, int feature, CutAfter cut_after)
{
  WeakClassifier w;
  w.feature = feature;
  if (rs.first == 0)
  {
    w.kind = WeakLearnerKind::THRESHOLD;
    w.polarity = rs.inside;
    w.theta = cut_after(rs.last);
  }
  else if (rs.last + 1 == n)
  {
    w.kind = WeakLearnerKind::THRESHOLD;
    w.polarity = -rs.inside;
    w.theta = cut_after(rs.first - 1);
  }
  else
  {
    w.kind = WeakLearnerKind::INTERVAL;
    w.polarity = rs.inside;
    w.theta_lo = cut_after(rs.first - 1);
    w.theta_hi = cut_after(rs.last);
  }
  return w;
}

/// rangeToWeak over ranks: the cut after rank k lies between the values at ranks k and k + 1.
template <typename ValueAt>
WeakClassifier rankStumpToWeak(const RankStump& rs, std::size_t n, int feature, ValueAt value_at)
{
  return rangeToWeak(rs, n, feature, [&](std::size_t k) { return cutBetween(value_at(k), value_at(k + 1)); });
}

/// Up to four features of one family swept together.
struct FeatureBlock
{
  bool interval = false;
  bool no_ties = false;
  int count = 0;
  int features[4] = {0, 0, 0, 0};
};

template <typename Index>
void sweepBlock(const FeatureBlock& block, const Index* order, const std::uint8_t* cut, const double* wy, std::size_t n,
                double* r_out)
{
  const Index* o[4] = {nullptr, nullptr, nullptr, nullptr};
  const std::uint8_t* c[4] = {nullptr, nullptr, nullptr, nullptr};
  for (int b = 0; b < block.count; ++b)
  {
    o[b] = order + static_cast<std::size_t>(block.features[b]) * n;
    c[b] = cut + static_cast<std::size_t>(block.features[b]) * n;
  }
  double r[4] = {-INF, -INF, -INF, -INF};
  if (n < 2)
  {
    // No cut exists.
  }
  else if (block.no_ties && block.interval)
  {
    if (block.count == 2)
    {
      sweepIntervalNoTies<Index, 2>(o, wy, n, r);
    }
    else
    {
      sweepIntervalNoTies<Index, 1>(o, wy, n, r);
    }
  }
  else if (block.no_ties)
  {
    switch (block.count)
    {
      case 4:
        sweepThresholdNoTies<Index, 4>(o, wy, n, r);
        break;
      case 3:
        sweepThresholdNoTies<Index, 3>(o, wy, n, r);
        break;
      case 2:
        sweepThresholdNoTies<Index, 2>(o, wy, n, r);
        break;
      default:
        sweepThresholdNoTies<Index, 1>(o, wy, n, r);
        break;
    }
  }
  else if (block.interval)
  {
    if (block.count == 2)
    {
      sweepInterval<Index, 2>(o, c, wy, n, r);
    }
    else
    {
      sweepInterval<Index, 1>(o, c, wy, n, r);
    }
  }
  else
  {
    switch (block.count)
    {
      case 4:
        sweepThreshold<Index, 4>(o, c, wy, n, r);
        break;
      case 3:
        sweepThreshold<Index, 3>(o, c, wy, n, r);
        break;
      case 2:
        sweepThreshold<Index, 2>(o, c, wy, n, r);
        break;
      default:
        sweepThreshold<Index, 1>(o, c, wy, n, r);
        break;
    }
  }
  for (int b = 0; b < block.count; ++b)
  {
    r_out[block.features[b]] = r[b];
  }
}

// --------------------------------------------------------------------------------------------------------------
// Histogram variant (boosting.md section 3): quantile bins per feature, per round one pass of uint8 codes against
// the signed weights d_i y_i (the bin sums s_b), then the sweeps above over the bins instead of the ranks.

constexpr int MAX_HISTOGRAM_BINS = 256;

/**
 * Quantile bins of one feature from its sorted ranks: order/cut are the local sorted order and cut flags (n
 * entries), value_at(k) the value at rank k. Tied values (ranks without a cut between them) always share a bin; a
 * bin is closed after a tie group when it holds at least its share remaining / bins_left of the rows, or when
 * every group left can still get its own bin (so a feature with <= max_bins distinct values gets one bin each).
 * Writes code[order[k]] = bin of rank k and edge[b] = the cut between bins b and b + 1 (the midpoint between the
 * largest value of bin b and the smallest of bin b + 1, as in the exact search); returns the number of bins.
 */
template <typename Index, typename ValueAt>
int quantiseFeature(const Index* order, const std::uint8_t* cut, std::size_t n, int max_bins, ValueAt value_at,
                    std::uint8_t* code, double* edge)
{
  if (n == 0)
  {
    return 0;
  }
  std::size_t groups_left = 1;
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    groups_left += cut[k] != 0 ? 1 : 0;
  }
  std::size_t bins_left = static_cast<std::size_t>(max_bins);
  std::size_t remaining = n;
  std::size_t in_bin = 0;
  int bin = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    code[order[k]] = static_cast<std::uint8_t>(bin);
    ++in_bin;
    if (k + 1 == n || cut[k] == 0)
    {
      continue;
    }
    --groups_left;  // groups after this one (>= 1 here); with bins_left = 1 neither test holds before the end
    if (groups_left < bins_left || in_bin * bins_left >= remaining)
    {
      edge[bin] = cutBetween(value_at(k), value_at(k + 1));
      remaining -= in_bin;
      --bins_left;
      in_bin = 0;
      ++bin;
    }
  }
  return bin + 1;
}

/// Adds d_i y_i to the bin of row i for B features at once (hist[b * 256 + code]), streaming the codes.
template <int B>
void accumulateBins(const std::uint8_t* const* codes, const double* wy, std::size_t n, double* hist)
{
  const std::uint8_t* c[B];
  double* h[B];
  for (int b = 0; b < B; ++b)
  {
    c[b] = codes[b];
    h[b] = hist + b * MAX_HISTOGRAM_BINS;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    const double w = wy[i];
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
    {
      h[b][c[b][i]] += w;
    }
  }
}

/**
 * The best stump over the bin sums s[0 .. num_bins-1] (every bin edge is a cut): the sweeps of locateStump with
 * bins for ranks, hence the same comparisons and tie-breaking. Returns r (-Inf when there is no cut).
 */
double scanBins(const double* s, std::size_t num_bins, bool interval, RankStump* out)
{
  *out = RankStump();
  if (num_bins < 2)
  {
    return -INF;
  }
  double sum = 0.0;
  double mx = -INF;
  double mn = INF;
  std::size_t mx_rank = 0;
  std::size_t mn_rank = 0;
  if (!interval)
  {
    for (std::size_t b = 0; b + 1 < num_bins; ++b)
    {
      sum += s[b];
      const double v = sum + 0.0;
      if (mx < v)
      {
        mx = v;
        mx_rank = b;
      }
      if (v < mn)
      {
        mn = v;
        mn_rank = b;
      }
    }
    const double total = sum + s[num_bins - 1];
    const double r_plus = 2.0 * mx - total;
    const double r_minus = total - 2.0 * mn;
    out->valid = true;
    out->first = 0;
    out->last = !(r_plus < r_minus) ? mx_rank : mn_rank;
    out->inside = !(r_plus < r_minus) ? 1 : -1;
    return std::max(r_plus, r_minus);
  }
  // Eq. 2: Kadane over the bins (ranges ending at a cut; see the sweeps above).
  double imax = -INF;
  double imin = INF;
  double mx0 = 0.0;
  double mn0 = 0.0;
  std::size_t imax_first = 0;
  std::size_t imax_last = 0;
  std::size_t imin_first = 0;
  std::size_t imin_last = 0;
  for (std::size_t b = 0; b + 1 < num_bins; ++b)
  {
    sum += s[b];
    const double v = sum + 0.0;
    const double c_max = v - mn0;
    if (imax < c_max)
    {
      imax = c_max;
      imax_first = mn_rank;
      imax_last = b;
    }
    const double c_min = v - mx0;
    if (c_min < imin)
    {
      imin = c_min;
      imin_first = mx_rank;
      imin_last = b;
    }
    if (mx0 < v)
    {
      mx0 = v;
      mx_rank = b + 1;
    }
    if (v < mn0)
    {
      mn0 = v;
      mn_rank = b + 1;
    }
  }
  const double total = sum + s[num_bins - 1];
  const double r_plus = 2.0 * imax - total;
  const double r_minus = total - 2.0 * imin;
  out->valid = true;
  out->first = !(r_plus < r_minus) ? imax_first : imin_first;
  out->last = !(r_plus < r_minus) ? imax_last : imin_last;
  out->inside = !(r_plus < r_minus) ? 1 : -1;
  return std::max(r_plus, r_minus);
}

/**
 * Histogram search of up to four features (codes of feature features[b] at codes + features[b] * n): bin sums,
 * then r_out[f] and choice[f] per feature. hist is scratch for 4 * 256 doubles.
 */
void searchBinBlock(const FeatureBlock& block, const std::uint8_t* codes, const int* num_bins,
                    const BoostingConfig& config, const double* wy, std::size_t n, double* hist, double* r_out,
                    RankStump* choice)
{
  const std::uint8_t* c[4] = {nullptr, nullptr, nullptr, nullptr};
  for (int b = 0; b < block.count; ++b)
  {
    c[b] = codes + static_cast<std::size_t>(block.features[b]) * n;
    std::fill(hist + b * MAX_HISTOGRAM_BINS, hist + b * MAX_HISTOGRAM_BINS + num_bins[block.features[b]], 0.0);
  }
  switch (block.count)
  {
    case 4:
      accumulateBins<4>(c, wy, n, hist);
      break;
    case 3:
      accumulateBins<3>(c, wy, n, hist);
      break;
    case 2:
      accumulateBins<2>(c, wy, n, hist);
      break;
    default:
      accumulateBins<1>(c, wy, n, hist);
      break;
  }
  for (int b = 0; b < block.count; ++b)
  {
    const std::size_t f = static_cast<std::size_t>(block.features[b]);
    r_out[f] = scanBins(hist + b * MAX_HISTOGRAM_BINS, static_cast<std::size_t>(num_bins[f]), config.usesInterval(f),
                        &choice[f]);
  }
}

std::string formatDouble(const char* fmt, double v)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

/// The trainer for one local index type (uint16 when the problem has < 65536 rows).
template <typename Index>
BinaryBooster trainWithIndex(const SortedFeatures& sorted, const BinaryProblem& problem, const BoostingConfig& config,
                             const ProgressCallback& progress)
{
  const auto prepare_start = std::chrono::steady_clock::now();
  const Dataset& data = sorted.data();
  const std::size_t n = problem.rows.size();
  const std::size_t num_rows = sorted.size();
  const std::size_t num_features = sorted.numFeatures();
  const int threads = std::max(1, config.threads);

  BinaryTrainingRecord record;
  std::vector<std::int8_t> y(problem.labels);
  for (std::int8_t label : y)
  {
    (label > 0 ? record.num_positives : record.num_negatives) += 1;
  }

  // Presorted layout of the subset (boosting.md section 3): filter each global order, keeping the sorted order; a
  // cut is allowed after local rank j when any global "distinct" flag lies between it and the next kept rank.
  std::vector<std::int32_t> local(num_rows, -1);
  for (std::size_t i = 0; i < n; ++i)
  {
    local[problem.rows[i]] = static_cast<std::int32_t>(i);
  }
  // Derives the local sorted order o and cut flags c (n entries each) of feature f.
  auto derive_subset = [&](std::size_t f, Index* o, std::uint8_t* c)
  {
    const std::uint8_t* distinct = sorted.distinct(f);
    std::size_t j = 0;
    std::uint8_t pending = 0;
    for (std::size_t k = 0; k < num_rows; ++k)
    {
      const std::uint32_t g = sorted.compact() ? sorted.compactOrder(f)[k] : sorted.wideOrder(f)[k];
      const std::int32_t l = local[g];
      if (l >= 0)
      {
        if (j > 0)
        {
          c[j - 1] = pending;
        }
        o[j++] = static_cast<Index>(l);
        pending = 0;
      }
      pending = static_cast<std::uint8_t>(pending | distinct[k]);
    }
    if (j > 0)
    {
      c[j - 1] = 0;
    }
  };
  const bool histogram = config.histogram_bins > 0;
  // Exact search: the presorted layout of all features (N F (sizeof(Index) + 1) bytes).
  std::vector<Index> order(histogram ? 0 : num_features * n);
  std::vector<std::uint8_t> cut(histogram ? 0 : num_features * n);
  // Histogram search: uint8 codes (feature-major, N F bytes), bins per feature and the cut at every bin edge.
  std::vector<std::uint8_t> codes(histogram ? num_features * n : 0);
  std::vector<int> num_bins(histogram ? num_features : 0, 0);
  std::vector<double> bin_edge(histogram ? num_features * (MAX_HISTOGRAM_BINS - 1) : 0, 0.0);
  // TIES_FEW features are swept without flags first; that sweep also counts the partial sums inside tied groups as
  // cuts, so its |r| is an upper bound, and the exact sweep runs only where the bound can still win (see step 4).
  constexpr std::uint8_t TIES_NONE = 0;
  constexpr std::uint8_t TIES_FEW = 1;
  constexpr std::uint8_t TIES_MANY = 2;
  constexpr std::size_t FEW_TIES_DIVISOR = 32;
  std::vector<std::uint8_t> tie_class(num_features, TIES_MANY);
  runWorkers(threads,
             [&](int worker)
             {
               std::vector<Index> scratch_order(histogram ? n : 0);
               std::vector<std::uint8_t> scratch_cut(histogram ? n : 0);
               for (std::size_t f = static_cast<std::size_t>(worker); f < num_features;
                    f += static_cast<std::size_t>(threads))
               {
                 if (histogram)
                 {
                   const Index* o = scratch_order.data();
                   derive_subset(f, scratch_order.data(), scratch_cut.data());
                   num_bins[f] = quantiseFeature(
                       o, scratch_cut.data(), n, config.histogram_bins,
                       [&](std::size_t k) { return data.value(problem.rows[o[k]], f); }, codes.data() + f * n,
                       bin_edge.data() + f * (MAX_HISTOGRAM_BINS - 1));
                   continue;
                 }
                 Index* o = order.data() + f * n;
                 std::uint8_t* c = cut.data() + f * n;
                 derive_subset(f, o, c);
                 std::size_t ties = 0;
                 for (std::size_t q = 0; q + 1 < n; ++q)
                 {
                   ties += c[q] == 0 ? 1 : 0;
                 }
                 tie_class[f] = ties == 0 ? TIES_NONE : (ties <= n / FEW_TIES_DIVISOR ? TIES_FEW : TIES_MANY);
               }
             });

  // Feature blocks: Eq. 1 features in fours, Eq. 2 features in pairs (they need more registers). TIES_NONE and
  // TIES_FEW features are swept without cut flags (exact, resp. an upper bound), TIES_MANY ones with the flags.
  // Histogram search: any four features in a block (one pass over the weights feeds four histograms).
  std::vector<FeatureBlock> blocks;
  for (int pass = 0; pass < 4 && !histogram; ++pass)
  {
    const bool interval = (pass & 1) != 0;
    const bool no_ties = (pass & 2) != 0;
    const int width = interval ? 2 : 4;
    FeatureBlock block;
    block.interval = interval;
    block.no_ties = no_ties;
    for (std::size_t f = 0; f < num_features; ++f)
    {
      if (config.usesInterval(f) != interval || (tie_class[f] != TIES_MANY) != no_ties)
      {
        continue;
      }
      block.features[block.count++] = static_cast<int>(f);
      if (block.count == width)
      {
        blocks.push_back(block);
        block.count = 0;
      }
    }
    if (block.count > 0)
    {
      blocks.push_back(block);
    }
  }
  for (std::size_t f = 0; f < num_features && histogram; f += 4)
  {
    FeatureBlock block;
    block.count = static_cast<int>(std::min<std::size_t>(4, num_features - f));
    for (int b = 0; b < block.count; ++b)
    {
      block.features[b] = static_cast<int>(f) + b;
    }
    blocks.push_back(block);
  }
  std::vector<RankStump> bin_choice(histogram ? num_features : 0);

  // Validation bookkeeping: running margins of the validation rows.
  const Dataset* vdata = problem.validation;
  const std::size_t nv = vdata != nullptr ? problem.validation_rows.size() : 0;
  record.num_validation = nv;
  std::vector<double> val_margin(nv, 0.0);
  std::vector<double> train_margin(n, 0.0);

  // Table 1, initialisation: D_1(n) = 1/(2l) for positives, 1/(2m) for negatives.
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    d[i] = y[i] > 0 ? 1.0 / (2.0 * static_cast<double>(record.num_positives))
                    : 1.0 / (2.0 * static_cast<double>(record.num_negatives));
  }
  std::vector<double> wy(n);
  std::vector<double> r_feature(num_features, -INF);
  std::vector<std::uint8_t> verified(num_features, 0);
  std::vector<std::int8_t> h(n);
  std::vector<WeakClassifier> stumps;
  record.prepare_seconds = secondsSince(prepare_start);
  const auto boost_start = std::chrono::steady_clock::now();

  record.stop_reason = "reached max_rounds";
  for (int t = 1; t <= config.max_rounds; ++t)
  {
    // Table 1 step 1: normalise D_t.
    double sum = 0.0;
    for (double w : d)
    {
      sum += w;
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      d[i] /= sum;
      wy[i] = y[i] > 0 ? d[i] : -d[i];
    }

    // Table 1 steps 2-4 give the chosen feature bf, its weak classifier and h_t(x_i) on the training rows.
    std::size_t bf = 0;
    WeakClassifier stump;
    if (histogram)
    {
      // Table 1 steps 2 and 3 with the histogram search: every weak classifier with thresholds on bin edges,
      // optimal among those (one pass over the codes per feature, then O(bins)).
      runWorkers(threads,
                 [&](int worker)
                 {
                   std::vector<double> hist(4 * MAX_HISTOGRAM_BINS, 0.0);
                   for (std::size_t b = static_cast<std::size_t>(worker); b < blocks.size();
                        b += static_cast<std::size_t>(threads))
                   {
                     searchBinBlock(blocks[b], codes.data(), num_bins.data(), config, wy.data(), n, hist.data(),
                                    r_feature.data(), bin_choice.data());
                   }
                 });
      // Table 1 step 4: the largest |r_j| (ties: lowest feature), reduced in feature order.
      int best = -1;
      double best_r = -INF;
      for (std::size_t f = 0; f < num_features; ++f)
      {
        if (best_r < r_feature[f])
        {
          best_r = r_feature[f];
          best = static_cast<int>(f);
        }
      }
      if (best < 0)
      {
        record.stop_reason = "no feature has two distinct values";
        break;
      }
      bf = static_cast<std::size_t>(best);
      const RankStump& bs = bin_choice[bf];
      const double* edge = bin_edge.data() + bf * (MAX_HISTOGRAM_BINS - 1);
      stump = rangeToWeak(bs, static_cast<std::size_t>(num_bins[bf]), best, [&](std::size_t b) { return edge[b]; });
      // h_t on the training rows from the codes (identical to Eq. 1/2: bin edges lie strictly between values).
      const std::uint8_t* code = codes.data() + bf * n;
      const std::size_t first = bs.first;
      const std::size_t last = bs.last;
      for (std::size_t i = 0; i < n; ++i)
      {
        h[i] = static_cast<std::int8_t>(code[i] >= first && code[i] <= last ? bs.inside : -bs.inside);
      }
    }
    else
    {
      // Table 1 steps 2 and 3: train every weak classifier optimally under D_t and get its r_j (one sweep each).
      runWorkers(threads,
                 [&](int worker)
                 {
                   for (std::size_t b = static_cast<std::size_t>(worker); b < blocks.size();
                        b += static_cast<std::size_t>(threads))
                   {
                     sweepBlock(blocks[b], order.data(), cut.data(), wy.data(), n, r_feature.data());
                   }
                 });

      // Table 1 step 4: the classifier with the largest |r_j| (polarity already folded in; ties: lowest feature).
      int best = -1;
      double best_r = -INF;
      for (std::size_t f = 0; f < num_features; ++f)
      {
        if (tie_class[f] != TIES_FEW && best_r < r_feature[f])
        {
          best_r = r_feature[f];
          best = static_cast<int>(f);
        }
      }
      // Upper bounds of TIES_FEW features: make exact, best bound first, while one could still win (or tie with a
      // lower index). The result is the argmax of the exact |r_j| over all features.
      std::fill(verified.begin(), verified.end(), 0);
      for (;;)
      {
        int candidate = -1;
        double candidate_bound = -INF;
        for (std::size_t f = 0; f < num_features; ++f)
        {
          if (tie_class[f] == TIES_FEW && verified[f] == 0 && candidate_bound < r_feature[f])
          {
            candidate_bound = r_feature[f];
            candidate = static_cast<int>(f);
          }
        }
        if (candidate < 0 || candidate_bound < best_r || (candidate_bound == best_r && candidate > best))
        {
          break;
        }
        const std::size_t cf = static_cast<std::size_t>(candidate);
        verified[cf] = 1;
        FeatureBlock exact;
        exact.interval = config.usesInterval(cf);
        exact.count = 1;
        exact.features[0] = candidate;
        sweepBlock(exact, order.data(), cut.data(), wy.data(), n, r_feature.data());
        if (best_r < r_feature[cf] || (best_r == r_feature[cf] && candidate < best))
        {
          best_r = r_feature[cf];
          best = candidate;
        }
      }
      if (best < 0)
      {
        record.stop_reason = "no feature has two distinct values";
        break;
      }
      bf = static_cast<std::size_t>(best);
      const Index* bo = order.data() + bf * n;
      const RankStump rs = locateStump(bo, cut.data() + bf * n, wy.data(), n, config.usesInterval(bf));
      stump = rankStumpToWeak(rs, n, best, [&](std::size_t k) { return data.value(problem.rows[bo[k]], bf); });
      // h_t on the training rows, from the ranks (identical to evaluating Eq. 1/2: cuts lie strictly between values).
      std::fill(h.begin(), h.end(), static_cast<std::int8_t>(-rs.inside));
      for (std::size_t k = rs.first; k <= rs.last; ++k)
      {
        h[bo[k]] = static_cast<std::int8_t>(rs.inside);
      }
    }
    // Table 1 step 3 for the chosen one, exactly: r_t = sum_i D_t(i) y_i h_t(x_i).
    double r = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      r += wy[i] * h[i];
    }
    if (!(r > 0.0))
    {
      record.stop_reason = "no weak classifier is better than chance (r_t = 0)";
      break;
    }
    // Table 1 step 5: alpha_t = 1/2 log((1 + r_t) / (1 - r_t)), r_t clamped away from 1.
    const double r_clamped = std::min(r, 1.0 - MAX_EDGE_GAP);
    const double alpha = 0.5 * std::log((1.0 + r_clamped) / (1.0 - r_clamped));
    stump.alpha = alpha;
    stumps.push_back(stump);
    record.edge.push_back(r);

    // Table 1 step 5: D_{t+1}(n) = D_t(n) exp(-alpha_t y_n h_t(x_n)); also the running training margins.
    const double shrink = std::exp(-alpha);
    const double grow = std::exp(alpha);
    std::size_t train_errors = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      d[i] *= (y[i] * h[i] > 0) ? shrink : grow;
      train_margin[i] += alpha * h[i];
      train_errors += ((train_margin[i] > 0.0) != (y[i] > 0)) ? 1 : 0;
    }
    record.training_error.push_back(static_cast<double>(train_errors) / static_cast<double>(n));
    if (nv > 0)
    {
      std::size_t val_errors = 0;
      for (std::size_t j = 0; j < nv; ++j)
      {
        val_margin[j] += alpha * stump.evaluate(vdata->row(problem.validation_rows[j]));
        val_errors += ((val_margin[j] > 0.0) != (problem.validation_labels[j] > 0)) ? 1 : 0;
      }
      record.validation_error.push_back(static_cast<double>(val_errors) / static_cast<double>(nv));
    }
    record.rounds_trained = t;

    const bool perfect = r >= 1.0 - MAX_EDGE_GAP;
    if (progress && config.progress_every > 0 && (t % config.progress_every == 0 || t == 1 || perfect))
    {
      std::string line = problem.name + ": round " + std::to_string(t) + "/" + std::to_string(config.max_rounds) +
                         " feature " + (bf < data.feature_names.size() ? data.feature_names[bf] : std::to_string(bf)) +
                         " (" + weakLearnerKindName(stump.kind) + ") r=" + formatDouble("%.4f", r) +
                         " alpha=" + formatDouble("%.4f", alpha) +
                         " train_err=" + formatDouble("%.4f", record.training_error.back());
      if (nv > 0)
      {
        line += " val_err=" + formatDouble("%.4f", record.validation_error.back());
      }
      progress(line);
    }
    if (perfect)
    {
      // Every later round would choose the same stump again (the weights keep their shape).
      record.stop_reason = "a weak classifier separates the training set (r_t = 1)";
      break;
    }
  }
  record.boost_seconds = secondsSince(boost_start);

  // T: the first minimum of the validation error (Rottmann: "determined as the minimum in the error function").
  std::size_t keep = stumps.size();
  if (config.select_rounds_by_validation && !record.validation_error.empty())
  {
    const auto it = std::min_element(record.validation_error.begin(), record.validation_error.end());
    keep = static_cast<std::size_t>(it - record.validation_error.begin()) + 1;
  }
  record.rounds_selected = static_cast<int>(keep);
  stumps.resize(keep);
  BinaryBooster booster(std::move(stumps));

  if (config.calibrate && nv > 0 && keep > 0)
  {
    std::vector<double> margins(nv);
    for (std::size_t j = 0; j < nv; ++j)
    {
      margins[j] = booster.margin(vdata->row(problem.validation_rows[j]));
    }
    double a = 1.0;
    double b = 0.0;
    fitPlattScaling(margins, problem.validation_labels, &a, &b);
    booster.setCalibration(a, b);
  }
  if (progress)
  {
    std::string line = problem.name + ": kept T=" + std::to_string(keep) + " of " +
                       std::to_string(record.rounds_trained) + " rounds (" + record.stop_reason + ")";
    if (keep > 0)
    {
      line += ", train_err=" + formatDouble("%.4f", record.training_error[keep - 1]);
      if (nv > 0)
      {
        line += ", val_err=" + formatDouble("%.4f", record.validation_error[keep - 1]);
      }
    }
    line += ", calibration a=" + formatDouble("%.4g", booster.calibrationA()) +
            " b=" + formatDouble("%.4g", booster.calibrationB());
    progress(line);
  }
  *booster.mutableRecord() = std::move(record);
  return booster;
}

}  // namespace

// ----------------------------------------------------------------------------------------------------------------

const char* weakLearnerKindName(WeakLearnerKind kind)
{
  return kind == WeakLearnerKind::INTERVAL ? "interval" : "threshold";
}

bool parseWeakLearnerKind(const std::string& name, WeakLearnerKind* kind)
{
  if (name == "threshold")
  {
    *kind = WeakLearnerKind::THRESHOLD;
    return true;
  }
  if (name == "interval")
  {
    *kind = WeakLearnerKind::INTERVAL;
    return true;
  }
  return false;
}

int WeakClassifier::evaluate(const float* x) const
{
  const double v = x[feature];
  if (kind == WeakLearnerKind::INTERVAL)
  {
    // Eq. 2: p inside (theta^1, theta^2), -p outside.
    return (theta_lo < v && v < theta_hi) ? polarity : -polarity;
  }
  // Eq. 1: +1 if p f(x) < p theta.
  return (polarity * v < polarity * theta) ? 1 : -1;
}

SortedFeatures::SortedFeatures(const Dataset& data, int threads)
    : data_(&data), num_rows_(data.size()), num_features_(data.numFeatures())
{
  const auto start = std::chrono::steady_clock::now();
  if (data.values.size() != num_rows_ * num_features_)
  {
    throw std::invalid_argument("SortedFeatures: dataset has " + std::to_string(data.values.size()) +
                                " values, expected N*F = " + std::to_string(num_rows_ * num_features_));
  }
  compact_ = num_rows_ < 65536;
  if (compact_)
  {
    order16_.resize(num_rows_ * num_features_);
  }
  else
  {
    order32_.resize(num_rows_ * num_features_);
  }
  distinct_.assign(num_rows_ * num_features_, 0);
  const int workers = std::max(1, threads);
  runWorkers(workers,
             [&](int worker)
             {
               std::vector<float> col(num_rows_);
               std::vector<std::uint32_t> idx(num_rows_);
               std::vector<std::uint32_t> keys;
               std::vector<std::uint32_t> tmp_keys;
               std::vector<std::uint32_t> tmp_idx;
               for (std::size_t f = static_cast<std::size_t>(worker); f < num_features_;
                    f += static_cast<std::size_t>(workers))
               {
                 for (std::size_t i = 0; i < num_rows_; ++i)
                 {
                   col[i] = data.values[i * num_features_ + f];
                 }
                 radixSortIndices(col.data(), num_rows_, idx.data(), &keys, &tmp_keys, &tmp_idx);
                 std::uint8_t* dist = distinct_.data() + f * num_rows_;
                 for (std::size_t k = 0; k + 1 < num_rows_; ++k)
                 {
                   // Values, not keys: -0 and +0 are one value.
                   dist[k] = col[idx[k]] != col[idx[k + 1]] ? 1 : 0;
                 }
                 if (compact_)
                 {
                   std::uint16_t* o = order16_.data() + f * num_rows_;
                   for (std::size_t k = 0; k < num_rows_; ++k)
                   {
                     o[k] = static_cast<std::uint16_t>(idx[k]);
                   }
                 }
                 else
                 {
                   std::copy(idx.begin(), idx.end(), order32_.begin() + static_cast<std::ptrdiff_t>(f * num_rows_));
                 }
               }
             });
  sort_seconds_ = secondsSince(start);
}

BinaryProblem makeBinaryProblem(const Dataset& train, const std::vector<int>& positives,
                                const std::vector<int>& negatives, const Dataset* validation)
{
  const int num_classes = static_cast<int>(std::max(train.class_names.size(), std::size_t{1}));
  std::vector<std::int8_t> label_of(static_cast<std::size_t>(num_classes) + 1, 0);
  auto mark = [&](const std::vector<int>& classes, std::int8_t y)
  {
    for (int c : classes)
    {
      if (c >= 0 && c < num_classes)
      {
        label_of[static_cast<std::size_t>(c)] = y;
      }
    }
  };
  mark(positives, 1);
  mark(negatives, -1);
  auto lookup = [&](int c) -> std::int8_t
  { return (c >= 0 && c < num_classes) ? label_of[static_cast<std::size_t>(c)] : 0; };
  BinaryProblem p;
  for (std::size_t i = 0; i < train.size(); ++i)
  {
    const std::int8_t y = lookup(train.labels[i]);
    if (y != 0)
    {
      p.rows.push_back(static_cast<std::uint32_t>(i));
      p.labels.push_back(y);
    }
  }
  if (validation != nullptr && validation->size() > 0)
  {
    p.validation = validation;
    for (std::size_t i = 0; i < validation->size(); ++i)
    {
      const std::int8_t y = lookup(validation->labels[i]);
      if (y != 0)
      {
        p.validation_rows.push_back(static_cast<std::uint32_t>(i));
        p.validation_labels.push_back(y);
      }
    }
  }
  return p;
}

double BinaryTrainingRecord::selectedTrainingError() const
{
  if (rounds_selected <= 0 || static_cast<std::size_t>(rounds_selected) > training_error.size())
  {
    return NOT_A_NUMBER;
  }
  return training_error[static_cast<std::size_t>(rounds_selected) - 1];
}

double BinaryTrainingRecord::selectedValidationError() const
{
  if (rounds_selected <= 0 || static_cast<std::size_t>(rounds_selected) > validation_error.size())
  {
    return NOT_A_NUMBER;
  }
  return validation_error[static_cast<std::size_t>(rounds_selected) - 1];
}

BinaryBooster::BinaryBooster(std::vector<WeakClassifier> stumps, double calibration_a, double calibration_b)
    : stumps_(std::move(stumps)), calibration_a_(calibration_a), calibration_b_(calibration_b)
{
  rebuildFlat();
  record_.rounds_trained = static_cast<int>(stumps_.size());
  record_.rounds_selected = static_cast<int>(stumps_.size());
}

BinaryBooster BinaryBooster::train(const SortedFeatures& sorted, const BinaryProblem& problem,
                                   const BoostingConfig& config, const ProgressCallback& progress)
{
  const std::size_t n = problem.rows.size();
  if (problem.labels.size() != n)
  {
    throw std::invalid_argument("BinaryBooster::train: " + std::to_string(n) + " rows but " +
                                std::to_string(problem.labels.size()) + " labels");
  }
  std::size_t positives = 0;
  std::size_t negatives = 0;
  std::vector<std::uint8_t> seen(sorted.size(), 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (problem.rows[i] >= sorted.size())
    {
      throw std::invalid_argument("BinaryBooster::train: row " + std::to_string(problem.rows[i]) +
                                  " is out of range (dataset has " + std::to_string(sorted.size()) + " rows)");
    }
    if (seen[problem.rows[i]] != 0)
    {
      throw std::invalid_argument("BinaryBooster::train: row " + std::to_string(problem.rows[i]) + " appears twice");
    }
    seen[problem.rows[i]] = 1;
    if (problem.labels[i] == 1)
    {
      ++positives;
    }
    else if (problem.labels[i] == -1)
    {
      ++negatives;
    }
    else
    {
      throw std::invalid_argument("BinaryBooster::train: labels must be +1 or -1");
    }
  }
  if (positives == 0 || negatives == 0)
  {
    throw std::invalid_argument("BinaryBooster::train (" + problem.name + "): need positives and negatives, got " +
                                std::to_string(positives) + " and " + std::to_string(negatives));
  }
  if (config.max_rounds < 0)
  {
    throw std::invalid_argument("BinaryBooster::train: max_rounds must be >= 0");
  }
  if (config.histogram_bins != 0 && (config.histogram_bins < 2 || config.histogram_bins > MAX_HISTOGRAM_BINS))
  {
    throw std::invalid_argument("BinaryBooster::train: histogram_bins must be 0 (exact search) or 2.." +
                                std::to_string(MAX_HISTOGRAM_BINS) + ", got " + std::to_string(config.histogram_bins));
  }
  if (!config.interval_features.empty() && config.interval_features.size() != sorted.numFeatures())
  {
    throw std::invalid_argument("BinaryBooster::train: interval_features has " +
                                std::to_string(config.interval_features.size()) + " entries for " +
                                std::to_string(sorted.numFeatures()) + " features");
  }
  if (problem.validation != nullptr && !problem.validation_rows.empty())
  {
    if (problem.validation->numFeatures() != sorted.numFeatures())
    {
      throw std::invalid_argument("BinaryBooster::train: validation set has " +
                                  std::to_string(problem.validation->numFeatures()) + " features, training set " +
                                  std::to_string(sorted.numFeatures()));
    }
    if (problem.validation_labels.size() != problem.validation_rows.size())
    {
      throw std::invalid_argument("BinaryBooster::train: validation rows and labels differ in number");
    }
    for (std::size_t j = 0; j < problem.validation_rows.size(); ++j)
    {
      if (problem.validation_rows[j] >= problem.validation->size() ||
          (problem.validation_labels[j] != 1 && problem.validation_labels[j] != -1))
      {
        throw std::invalid_argument("BinaryBooster::train: bad validation row or label at " + std::to_string(j));
      }
    }
  }
  if (n < 65536)
  {
    return trainWithIndex<std::uint16_t>(sorted, problem, config, progress);
  }
  return trainWithIndex<std::uint32_t>(sorted, problem, config, progress);
}

BinaryBooster::FlatStump BinaryBooster::flatten(const WeakClassifier& w)
{
  FlatStump s{NOT_A_NUMBER, NOT_A_NUMBER, {-w.alpha, w.alpha}, w.feature};
  if (w.kind == WeakLearnerKind::INTERVAL)
  {
    // Eq. 2: inside (theta^1, theta^2) votes p.
    s.lo = w.theta_lo;
    s.hi = w.theta_hi;
    s.vote[0] = -w.alpha * w.polarity;
    s.vote[1] = w.alpha * w.polarity;
  }
  else if (w.polarity > 0)
  {
    // Eq. 1, p = +1: +1 when f < theta.
    s.hi = w.theta;
  }
  else
  {
    // Eq. 1, p = -1: +1 when -f < -theta, i.e. f > theta.
    s.lo = w.theta;
  }
  return s;
}

void BinaryBooster::rebuildFlat()
{
  flat_.clear();
  flat_.reserve(stumps_.size());
  for (const WeakClassifier& w : stumps_)
  {
    flat_.push_back(flatten(w));
  }
}

double BinaryBooster::margin(const float* x) const
{
  return flatMargin(flat_.data(), flat_.data() + flat_.size(), x);
}

double BinaryBooster::probabilityFromMargin(double margin, bool calibrated) const
{
  const double z = calibrated ? calibration_a_ * margin + calibration_b_ : margin;
  return 1.0 / (1.0 + std::exp(-2.0 * z));
}

double BinaryBooster::probability(const float* x, bool calibrated) const
{
  return probabilityFromMargin(margin(x), calibrated);
}

void BinaryBooster::truncate(std::size_t t)
{
  if (t < stumps_.size())
  {
    stumps_.resize(t);
    flat_.resize(t);
    record_.rounds_selected = static_cast<int>(t);
  }
}

int BinaryBooster::requiredFeatures() const
{
  int required = 0;
  for (const WeakClassifier& w : stumps_)
  {
    required = std::max(required, w.feature + 1);
  }
  return required;
}

bool fitPlattScaling(const std::vector<double>& margins, const std::vector<std::int8_t>& labels, double* a, double* b)
{
  *a = 1.0;
  *b = 0.0;
  const std::size_t n = margins.size();
  if (n == 0 || labels.size() != n)
  {
    return false;
  }
  // Platt (1999) with the Newton iteration and backtracking of Lin, Lin & Weng (2007), model p = 1/(1+exp(A f + B)).
  double prior1 = 0.0;
  double prior0 = 0.0;
  for (std::int8_t y : labels)
  {
    (y > 0 ? prior1 : prior0) += 1.0;
  }
  const double hi_target = (prior1 + 1.0) / (prior1 + 2.0);
  const double lo_target = 1.0 / (prior0 + 2.0);
  std::vector<double> target(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    target[i] = labels[i] > 0 ? hi_target : lo_target;
  }
  auto objective = [&](double pa, double pb)
  {
    double f = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double z = margins[i] * pa + pb;
      f += z >= 0.0 ? target[i] * z + std::log1p(std::exp(-z)) : (target[i] - 1.0) * z + std::log1p(std::exp(z));
    }
    return f;
  };
  double pa = 0.0;
  double pb = std::log((prior0 + 1.0) / (prior1 + 1.0));
  double fval = objective(pa, pb);
  constexpr int MAX_ITER = 100;
  constexpr double MIN_STEP = 1e-10;
  constexpr double SIGMA = 1e-12;
  bool ok = false;
  for (int it = 0; it < MAX_ITER; ++it)
  {
    double h11 = SIGMA;
    double h22 = SIGMA;
    double h21 = 0.0;
    double g1 = 0.0;
    double g2 = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double z = margins[i] * pa + pb;
      double p = 0.0;
      double q = 0.0;
      if (z >= 0.0)
      {
        p = std::exp(-z) / (1.0 + std::exp(-z));
        q = 1.0 / (1.0 + std::exp(-z));
      }
      else
      {
        p = 1.0 / (1.0 + std::exp(z));
        q = std::exp(z) / (1.0 + std::exp(z));
      }
      const double d2 = p * q;
      h11 += margins[i] * margins[i] * d2;
      h22 += d2;
      h21 += margins[i] * d2;
      const double d1 = target[i] - p;
      g1 += margins[i] * d1;
      g2 += d1;
    }
    if (std::fabs(g1) < 1e-5 && std::fabs(g2) < 1e-5)
    {
      ok = true;
      break;
    }
    const double det = h11 * h22 - h21 * h21;
    const double da = -(h22 * g1 - h21 * g2) / det;
    const double db = -(-h21 * g1 + h11 * g2) / det;
    const double gd = g1 * da + g2 * db;
    double step = 1.0;
    while (step >= MIN_STEP)
    {
      const double na = pa + step * da;
      const double nb = pb + step * db;
      const double nf = objective(na, nb);
      if (nf < fval + 0.0001 * step * gd)
      {
        pa = na;
        pb = nb;
        fval = nf;
        break;
      }
      step /= 2.0;
    }
    if (step < MIN_STEP)
    {
      // Line search failed: the current point is as good as it gets numerically.
      ok = true;
      break;
    }
  }
  // P = 1/(1+exp(-2(aF+b))) = 1/(1+exp(AF+B)) gives a = -A/2, b = -B/2.
  const double fa = -pa / 2.0;
  const double fb = -pb / 2.0;
  if (!ok || !std::isfinite(fa) || !std::isfinite(fb) || !(fa > 0.0))
  {
    return false;
  }
  *a = fa;
  *b = fb;
  return true;
}

WeakClassifier fitStump(const float* values, const std::int8_t* labels, const double* d, std::size_t n,
                        WeakLearnerKind kind, double* r)
{
  *r = -INF;
  WeakClassifier w;
  if (n < 2)
  {
    return w;
  }
  std::vector<std::uint32_t> order(n);
  std::vector<std::uint32_t> keys;
  std::vector<std::uint32_t> tmp_keys;
  std::vector<std::uint32_t> tmp_idx;
  radixSortIndices(values, n, order.data(), &keys, &tmp_keys, &tmp_idx);
  std::vector<std::uint8_t> cut(n, 0);
  bool no_ties = true;
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    cut[k] = values[order[k]] != values[order[k + 1]] ? 1 : 0;
    no_ties = no_ties && cut[k] != 0;
  }
  std::vector<double> wy(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    wy[i] = labels[i] > 0 ? d[i] : -d[i];
  }
  const bool interval = kind == WeakLearnerKind::INTERVAL;
  FeatureBlock block;
  block.interval = interval;
  block.no_ties = no_ties;
  block.count = 1;
  double r_sweep = -INF;
  sweepBlock(block, order.data(), cut.data(), wy.data(), n, &r_sweep);
  if (r_sweep == -INF)
  {
    return w;
  }
  const RankStump rs = locateStump(order.data(), cut.data(), wy.data(), n, interval);
  w = rankStumpToWeak(rs, n, 0, [&](std::size_t k) { return values[order[k]]; });
  // The sweep's value (what the trainer compares across features), not a recomputation.
  *r = r_sweep;
  return w;
}

WeakClassifier fitHistogramStump(const float* values, const std::int8_t* labels, const double* d, std::size_t n,
                                 WeakLearnerKind kind, int bins, double* r)
{
  if (bins < 2 || bins > MAX_HISTOGRAM_BINS)
  {
    throw std::invalid_argument("fitHistogramStump: bins must be 2.." + std::to_string(MAX_HISTOGRAM_BINS));
  }
  *r = -INF;
  WeakClassifier w;
  if (n < 2)
  {
    return w;
  }
  std::vector<std::uint32_t> order(n);
  std::vector<std::uint32_t> keys;
  std::vector<std::uint32_t> tmp_keys;
  std::vector<std::uint32_t> tmp_idx;
  radixSortIndices(values, n, order.data(), &keys, &tmp_keys, &tmp_idx);
  std::vector<std::uint8_t> cut(n, 0);
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    cut[k] = values[order[k]] != values[order[k + 1]] ? 1 : 0;
  }
  std::vector<std::uint8_t> code(n);
  std::vector<double> edge(MAX_HISTOGRAM_BINS - 1, 0.0);
  const int num_bins = quantiseFeature(
      order.data(), cut.data(), n, bins, [&](std::size_t k) { return values[order[k]]; }, code.data(), edge.data());
  std::vector<double> wy(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    wy[i] = labels[i] > 0 ? d[i] : -d[i];
  }
  FeatureBlock block;
  block.count = 1;
  BoostingConfig config;
  config.interval_all_features = kind == WeakLearnerKind::INTERVAL;
  std::vector<double> hist(4 * MAX_HISTOGRAM_BINS, 0.0);
  double r_scan = -INF;
  RankStump choice;
  searchBinBlock(block, code.data(), &num_bins, config, wy.data(), n, hist.data(), &r_scan, &choice);
  if (r_scan == -INF)
  {
    return w;
  }
  w = rangeToWeak(choice, static_cast<std::size_t>(num_bins), 0, [&](std::size_t b) { return edge[b]; });
  *r = r_scan;
  return w;
}

}  // namespace semantic_places
