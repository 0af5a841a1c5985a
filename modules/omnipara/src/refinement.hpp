// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_REFINEMENT_HPP
#define OPENCV_OMNIPARA_REFINEMENT_HPP

#include <vector>

#include "input_arrays.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// Which intrinsics (f, cx, cy, a, beta) are free.
struct FreeIntrinsics
{
    bool aspect = false;
    bool skew = false;
};

/// The maximum-likelihood problem for Gaussian pixel noise: every measured pixel q_ij is the
/// image of a ray X_ij = R_i (cos phi_ij, sin phi_ij, 0) in the plane of line i, plus noise.
/// The unknowns are the free intrinsics, two angles per line (the normal R_i e_z, updated by
/// rotations about R_i e_x and R_i e_y) and one latent angle phi_ij per point: the residual
/// project(X_ij) - q_ij is then the exact geometric error, whatever the aspect ratio and skew.
/// Levenberg-Marquardt eliminates the latent angles point by point and the line angles line
/// by line, so that each iteration solves one system of at most 5 unknowns.
struct LineImageBundle
{
    Intrinsics intrinsics;
    std::vector<Eigen::Matrix3d> rotations;  ///< R_i; the normal of line i is its third column
    std::vector<std::vector<double>> phi;     ///< latent angles, phi[i][j]

    /// Starts from intrinsics and, for each line, the plane fitted by fitLineImage and the
    /// angles of the back-projected pixels in it.
    static LineImageBundle initialize(const std::vector<Points2d>& sets, const Intrinsics& intrinsics);
};

struct RefinementResult
{
    double cost = 0;           ///< sum of (robustified) squared pixel residuals
    double sigma = 0;          ///< noise estimated from the residuals and the degrees of freedom
    /// Covariance of (f, cx, cy, a, beta) at the solution, from the final Jacobian and sigma;
    /// the rows and columns of fixed intrinsics are zero.
    Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();
};

/// Refines `bundle` in place. huberThreshold > 0 replaces the squared residual norm with
/// Huber's loss at that many pixels.
RefinementResult refine(LineImageBundle& bundle, const std::vector<Points2d>& sets,
                        const FreeIntrinsics& free, const TermCriteria& criteria,
                        double huberThreshold = 0);

/// The RMS pixel residual of each line of the bundle (its points' geometric distances to its
/// line image, at the latent angles of the bundle).
std::vector<double> lineResidualRms(const LineImageBundle& bundle, const std::vector<Points2d>& sets);

/// For each line of a refined bundle, how much the total cost exceeds that of the best fit
/// without the line: the line's own cost plus what the other lines regain once the camera no
/// longer has to serve it, to first order (one Gauss-Newton step from the joint optimum).
/// A likelihood-ratio statistic of the line, at the price of one linearisation for all lines.
std::vector<double> leaveOneOutCosts(const LineImageBundle& bundle, const std::vector<Points2d>& sets,
                                     const FreeIntrinsics& free, double huberThreshold = 0);

/// The inverse of the Fisher information of the free intrinsics for the noise-free pixels
/// `sets` of a camera `intrinsics` and pixel noise sigma, the other unknowns being nuisance
/// parameters: the Cramer-Rao bound, in the layout of RefinementResult::covariance.
Eigen::Matrix<double, 5, 5> cramerRaoBound(const std::vector<Points2d>& sets,
                                           const Intrinsics& intrinsics, double sigma,
                                           const FreeIntrinsics& free);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_REFINEMENT_HPP
