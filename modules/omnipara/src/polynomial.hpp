// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_POLYNOMIAL_HPP
#define OPENCV_OMNIPARA_POLYNOMIAL_HPP

#include <vector>

namespace cv {
namespace omnipara {
namespace detail {

/// A real polynomial by its coefficients in ascending order: p[0] + p[1] x + p[2] x^2 + ...
using Polynomial = std::vector<double>;

Polynomial operator+(const Polynomial& a, const Polynomial& b);
Polynomial operator*(const Polynomial& a, const Polynomial& b);
Polynomial operator*(double s, const Polynomial& a);
Polynomial derivative(const Polynomial& p);
double evaluate(const Polynomial& p, double x);

/// The real roots, from the eigenvalues of the companion matrix, polished by Newton steps.
/// Leading coefficients that vanish relative to the largest one are dropped.
std::vector<double> realRoots(const Polynomial& p);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_POLYNOMIAL_HPP
