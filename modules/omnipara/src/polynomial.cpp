// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "polynomial.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace cv {
namespace omnipara {
namespace detail {

Polynomial operator+(const Polynomial& a, const Polynomial& b)
{
    Polynomial c(std::max(a.size(), b.size()), 0.0);
    for (size_t i = 0; i < a.size(); ++i)
        c[i] += a[i];
    for (size_t i = 0; i < b.size(); ++i)
        c[i] += b[i];
    return c;
}

Polynomial operator*(const Polynomial& a, const Polynomial& b)
{
    if (a.empty() || b.empty())
        return {};
    Polynomial c(a.size() + b.size() - 1, 0.0);
    for (size_t i = 0; i < a.size(); ++i)
        for (size_t j = 0; j < b.size(); ++j)
            c[i + j] += a[i] * b[j];
    return c;
}

Polynomial operator*(double s, const Polynomial& a)
{
    Polynomial c(a);
    for (double& x : c)
        x *= s;
    return c;
}

Polynomial derivative(const Polynomial& p)
{
    if (p.size() < 2)
        return {0.0};
    Polynomial d(p.size() - 1);
    for (size_t i = 1; i < p.size(); ++i)
        d[i - 1] = static_cast<double>(i) * p[i];
    return d;
}

double evaluate(const Polynomial& p, double x)
{
    double y = 0;
    for (size_t i = p.size(); i-- > 0;)
        y = y * x + p[i];
    return y;
}

std::vector<double> realRoots(const Polynomial& p)
{
    double largest = 0;
    for (double c : p)
        largest = std::max(largest, std::abs(c));
    size_t degree = p.size();
    while (degree > 0 && std::abs(p[degree - 1]) <= 1e-14 * largest)
        --degree;
    if (degree < 2)
        return {};  // constant (or zero) polynomial: no isolated roots
    const int n = static_cast<int>(degree) - 1;
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
    {
        companion(0, i) = -p[n - 1 - i] / p[n];
        if (i + 1 < n)
            companion(i + 1, i) = 1;
    }
    const Eigen::VectorXcd eigenvalues = companion.eigenvalues();
    const Polynomial dp = derivative(p);
    std::vector<double> roots;
    for (int i = 0; i < n; ++i)
    {
        const std::complex<double> z = eigenvalues[i];
        if (std::abs(z.imag()) > 1e-6 * (1 + std::abs(z.real())))
            continue;
        double x = z.real();
        for (int it = 0; it < 3; ++it)
        {
            const double slope = evaluate(dp, x);
            if (slope == 0)
                break;
            x -= evaluate(p, x) / slope;
        }
        roots.push_back(x);
    }
    return roots;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
