// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Welch's power spectral density estimate (P. D. Welch, IEEE Trans. Audio
// Electroacoust. AU-15(2), 1967): segments of `segment` samples (a power of
// two), Hann window, 50 % overlap, each segment's mean removed, periodograms
// averaged; one-sided, scaled so that the integral over frequency is the
// variance (PSD in unit^2/Hz; the DC and Nyquist bins are not doubled).
// Pure C++ with its own radix-2 FFT; no Qt.
#include <cstddef>
#include <string>
#include <vector>

namespace rimu::allan {

struct Psd {
  std::vector<double> f_hz;  // bin frequencies, 0 .. rate/2
  std::vector<double> psd;   // unit^2 / Hz
  int segments = 0;          // averaged
  std::string error;         // when empty result
};

// NaN samples are not allowed in a segment: segments holding one are skipped.
Psd welch(const std::vector<double>& x, double rate_hz, size_t segment);
// In-place complex FFT of size n = 2^k (re, im interleaved arrays).
void fft(std::vector<double>& re, std::vector<double>& im);

}  // namespace rimu::allan
