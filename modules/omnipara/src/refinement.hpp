// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_REFINEMENT_HPP
#define OPENCV_OMNIPARA_REFINEMENT_HPP

#include <string>
#include <vector>

#include "input_arrays.hpp"
#include "intrinsics.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// Which intrinsics are free, in the parameter order of ParacatadioptricModel (f, cx, cy, a,
/// beta, xi, k1, k2, p1, p2); f and the center always are.
struct FreeIntrinsics
{
    bool aspect = false;
    bool skew = false;
    bool xi = false;
    bool radial = false;      ///< k1, k2
    bool tangential = false;  ///< p1, p2

    /// Whether a parameter beyond the ideal model's five is free.
    bool extended() const { return xi || radial || tangential; }
    /// The positions of the free parameters, in increasing order.
    std::vector<int> indices() const;
};

/// The parameters that CalibrationFlags free: CALIB_FIX_ASPECT_RATIO, CALIB_FIX_SKEW,
/// CALIB_ESTIMATE_XI, CALIB_RADIAL_DISTORTION, CALIB_TANGENTIAL_DISTORTION.
FreeIntrinsics freeIntrinsicsOf(int flags);

/// The parameters' covariance, in the order of ParacatadioptricModel.
using Covariance = Eigen::Matrix<double, 10, 10>;

/// The maximum-likelihood problem for Gaussian pixel noise: every measured pixel q_ij is the
/// image of a ray X_ij = R_i (cos phi_ij, sin phi_ij, 0) in the plane of line i, plus noise.
/// The unknowns are the free intrinsics, two angles per line (the normal R_i e_z, updated by
/// rotations about R_i e_x and R_i e_y) and one latent angle phi_ij per point: the residual
/// project(X_ij) - q_ij is then the exact geometric error, whatever the aspect ratio, skew, xi
/// and distortion (line images are then no circles, nor conics). Levenberg-Marquardt
/// eliminates the latent angles point by point and the line angles line by line, so that each
/// iteration solves one system of at most 10 unknowns (5 in the ideal model).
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
    /// Covariance of the 10 parameters at the solution, from the final Jacobian and sigma; the
    /// rows and columns of fixed parameters are zero.
    Covariance covariance = Covariance::Zero();
    /// Covariance of the 10 parameters with the lines as independent clusters: the sandwich
    /// S^-1 (sum_i b_i b_i^T) S^-1 n / (n - k) of the reduced normal matrix S and each line's
    /// reduced gradient b_i (its latent and plane angles eliminated), k the free parameters.
    /// Unlike `covariance` it does not assume that the points of a line err independently:
    /// errors shared along a detected edge, and a model that fits some lines worse than
    /// others, widen it. NaN where n <= k.
    Covariance lineCovariance = Covariance::Zero();
    /// The free parameters' Fisher information at the solution, up to sigma^2, in the order of
    /// FreeIntrinsics::indices(): what identifiability is judged on.
    Eigen::MatrixXd information;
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
/// `information`, when given, receives the free parameters' Fisher information times sigma^2.
Covariance cramerRaoBound(const std::vector<Points2d>& sets, const Intrinsics& intrinsics,
                          double sigma, const FreeIntrinsics& free,
                          Eigen::MatrixXd* information = nullptr);

/// A combination of free parameters that the data do not determine: the free parameters'
/// Fisher information, scaled to unit diagonal, has a smallest eigenvalue below `tolerance`
/// times its largest. Returns an empty string when it is determined, else the names of the
/// parameters of the unresolved direction (the eigenvector of the smallest eigenvalue, its
/// entries of at least a tenth of the largest), e.g. "f, xi, k1".
std::string unresolvedCombination(const Eigen::MatrixXd& information, const FreeIntrinsics& free,
                                  double tolerance);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_REFINEMENT_HPP
