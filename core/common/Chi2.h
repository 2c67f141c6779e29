// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The regularized incomplete gamma function and the chi-squared distribution
// for any real degrees of freedom: the Allan confidence intervals (allan/
// Confidence, non-integer edf) and the fault detector's window threshold
// (fusion/FaultDetector, tail probabilities like 1e-9) share this one
// implementation.

namespace rimu {

// Regularized lower incomplete gamma function P(a, x) = gamma(a, x) / Gamma(a),
// a > 0, x >= 0: power series for x < a + 1, Lentz continued fraction for
// Q = 1 - P otherwise (the classic split, e.g. Press et al., "Numerical
// Recipes", section 6.2; own implementation). NaN for invalid arguments.
double regularizedGammaP(double a, double x);

// Chi-squared cumulative distribution F(q; dof) = P(dof / 2, q / 2).
double chi2Cdf(double q, double dof);

// Quantile q with F(q; dof) = p of the chi-squared distribution for any real
// dof > 0 (edf are not integers) and 0 < p < 1. Start: Wilson-Hilferty cube
// approximation (Wilson & Hilferty 1931); refined by
// safeguarded Newton steps on chi2Cdf inside a bracket (bisection when a step
// leaves it) to about 1e-13 relative. NaN for p outside (0, 1) or dof <= 0.
// E.g. chi2Quantile(0.99, 5) = 15.0863, chi2Quantile(0.999, 1) = 10.8276.
double chi2Quantile(double p, double dof);

// Upper regularized incomplete gamma Q(a, x) = 1 - P(a, x), computed without
// the subtraction where Q is small (continued fraction for x >= a + 1).
double regularizedGammaQ(double a, double x);

// Chi-squared survival function 1 - F(q; dof) = Q(dof / 2, q / 2).
double chi2Survival(double q, double dof);

// Upper quantile: q with 1 - F(q; dof) = alpha, by bisection on chi2Survival
// to 1e-12 relative, accurate for tail probabilities far below the rounding
// of 1 - alpha (hardware.md 4.2: dof 5, alpha 1e-3 gives 20.52). NaN outside
// 0 < alpha < 1, dof > 0.
double chi2UpperQuantile(double alpha, double dof);

}  // namespace rimu
