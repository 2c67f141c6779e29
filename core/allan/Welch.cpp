// SPDX-License-Identifier: GPL-3.0-or-later
#include "allan/Welch.h"

#include <cmath>
#include <numbers>

namespace rimu::allan {

void fft(std::vector<double>& re, std::vector<double>& im) {
  const size_t n = re.size();
  // Bit-reversal permutation.
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  // Butterflies (iterative Cooley-Tukey).
  for (size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2 * std::numbers::pi / double(len);
    const double wr = std::cos(ang), wi = std::sin(ang);
    for (size_t i = 0; i < n; i += len) {
      double cr = 1, ci = 0;
      for (size_t k = 0; k < len / 2; ++k) {
        const size_t a = i + k, b = i + k + len / 2;
        const double tr = re[b] * cr - im[b] * ci, ti = re[b] * ci + im[b] * cr;
        re[b] = re[a] - tr;
        im[b] = im[a] - ti;
        re[a] += tr;
        im[a] += ti;
        const double nr = cr * wr - ci * wi;
        ci = cr * wi + ci * wr;
        cr = nr;
      }
    }
  }
}

Psd welch(const std::vector<double>& x, double rate_hz, size_t segment) {
  Psd out;
  if (segment < 8 || (segment & (segment - 1)) != 0) {
    out.error = "the segment length must be a power of two of at least 8";
    return out;
  }
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) {
    out.error = "the sample rate is unknown";
    return out;
  }
  if (x.size() < segment) {
    out.error =
        "need at least " + std::to_string(segment) + " samples, have " + std::to_string(x.size());
    return out;
  }
  std::vector<double> w(segment);
  double wss = 0;  // sum of squared window values
  for (size_t i = 0; i < segment; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * double(i) / double(segment));
    wss += w[i] * w[i];
  }
  const size_t bins = segment / 2 + 1;
  std::vector<double> acc(bins, 0.0), re(segment), im(segment);
  for (size_t start = 0; start + segment <= x.size(); start += segment / 2) {
    double mean = 0;
    bool bad = false;
    for (size_t i = 0; i < segment; ++i) {
      bad |= !std::isfinite(x[start + i]);
      mean += x[start + i];
    }
    if (bad) continue;
    mean /= double(segment);
    for (size_t i = 0; i < segment; ++i) {
      re[i] = (x[start + i] - mean) * w[i];
      im[i] = 0;
    }
    fft(re, im);
    for (size_t k = 0; k < bins; ++k) acc[k] += re[k] * re[k] + im[k] * im[k];
    ++out.segments;
  }
  if (out.segments == 0) {
    out.error = "every segment has a gap";
    return out;
  }
  // One-sided PSD: |X|^2 / (fs * sum w^2), doubled except DC and Nyquist.
  const double scale = 1.0 / (rate_hz * wss * out.segments);
  out.f_hz.resize(bins);
  out.psd.resize(bins);
  for (size_t k = 0; k < bins; ++k) {
    out.f_hz[k] = double(k) * rate_hz / double(segment);
    out.psd[k] = acc[k] * scale * ((k == 0 || k == bins - 1) ? 1.0 : 2.0);
  }
  return out;
}

}  // namespace rimu::allan
