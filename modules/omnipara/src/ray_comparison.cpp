// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "ray_comparison.hpp"

#include <cmath>
#include <limits>

#include "paracatadioptric_model.hpp"

namespace cv {
namespace omnipara {
namespace detail {

std::vector<Eigen::Vector3d> comparisonRays(double minAngle, double maxAngle)
{
    std::vector<Eigen::Vector3d> rays;
    const int steps = static_cast<int>(std::floor(maxAngle - minAngle));
    for (int k = 0; k <= steps; ++k)
        for (int phi = 0; phi < 360; phi += 2)
        {
            const double t = (minAngle + k) * CV_PI / 180, p = phi * CV_PI / 180;
            rays.emplace_back(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
        }
    return rays;
}

double rayDistance(const Intrinsics& a, const Intrinsics& b, const std::vector<Eigen::Vector3d>& rays)
{
    using Model = ParacatadioptricModel<double>;
    const Model::Params pa = a.params(), pb = b.params();
    double sum = 0;
    int count = 0;
    for (const Eigen::Vector3d& X : rays)
    {
        Eigen::Vector2d qa, qb;
        if (!Model::project(pa, X, qa) || !Model::project(pb, X, qb))
            continue;
        sum += (qa - qb).squaredNorm();
        ++count;
    }
    return count ? std::sqrt(sum / count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
