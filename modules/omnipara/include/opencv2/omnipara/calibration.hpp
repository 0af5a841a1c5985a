// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_CALIBRATION_HPP
#define OPENCV_OMNIPARA_CALIBRATION_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief Flags of calibrateParacatadioptric. Combine with `|`. */
enum CalibrationFlags {
    /** @brief Start from the camera matrix passed in K: the values it holds are kept for the
    parameters that CALIB_FIX_ASPECT_RATIO and CALIB_FIX_SKEW fix. Without this flag the fixed
    aspect ratio is 1 and the fixed skew is 0. */
    CALIB_USE_INTRINSIC_GUESS = 1 << 0,
    /** @brief Do not estimate the aspect ratio. */
    CALIB_FIX_ASPECT_RATIO = 1 << 1,
    /** @brief Do not estimate the skew. */
    CALIB_FIX_SKEW = 1 << 2,
    /** @brief Run the paper's algorithm with its algebraic distances unchanged: Kasa circle fits
    (eqs. 6 to 8), an unweighted sum of circle residuals for the aspect ratio and skew, and
    spheres weighted in units of \f$r^2 - d^2\f$. It cannot use straight line images and
    throws when one is given. Without this flag the closed form uses the hyper-accurate circle
    fit and weights every residual so that it approximates a distance in pixels; see
    calibrateParacatadioptric. */
    CALIB_PAPER_ALGEBRAIC = 1 << 3,
    /** @brief Stop after the closed form: no maximum-likelihood refinement (and so no
    stdDeviations: that output is left empty). With CALIB_PAPER_ALGEBRAIC this is the paper's algorithm alone. */
    CALIB_CLOSED_FORM = 1 << 4,
    /** @brief Reject point sets that are not line images (arcs of other circles, the mirror
    rim): RANSAC over line images, then refinement with Huber's loss, with each set tested by
    a chi-square test of its invariant (one degree of freedom, at 99.9 %) to be dropped or
    readmitted. inlierMask tells which sets were kept. Needs the refinement for the test;
    with CALIB_CLOSED_FORM only RANSAC's distance test applies. */
    CALIB_ROBUST = 1 << 5,
    /** @brief Estimate the mirror parameter \f$\xi\f$ of the unified model (1 for a perfect
    paraboloid seen by a telecentric lens; see projectPoints). Only with the overload that takes
    D and xi. Without this flag xi is fixed at 1, or at the xi passed in with
    CALIB_USE_INTRINSIC_GUESS. */
    CALIB_ESTIMATE_XI = 1 << 6,
    /** @brief Estimate the radial distortion \f$(k_1, k_2)\f$ of cv::omnidir's model. Only with
    the overload that takes D and xi; without it k1 = k2 = 0, or the values of D passed in with
    CALIB_USE_INTRINSIC_GUESS. */
    CALIB_RADIAL_DISTORTION = 1 << 7,
    /** @brief Estimate the tangential distortion \f$(p_1, p_2)\f$ of cv::omnidir's model. Only
    with the overload that takes D and xi. With CALIB_RADIAL_DISTORTION: all four coefficients. */
    CALIB_TANGENTIAL_DISTORTION = 1 << 8
};

/** @brief Calibrates a paracatadioptric camera from the images of three or more 3D lines,
with no metric information (section 3.1 of @cite Geyer2002), refined to the maximum-likelihood
estimate.

The closed form is the paper's:
1. Aspect ratio and skew. The affine map \f$T\f$ with \f$\det T = 1\f$ that turns the line
   images (ellipses with parallel axes and equal eccentricity) into circles minimises the sum
   \f$\chi\f$ of algebraic circle residuals. \f$\chi\f$ is a quadratic form in the entries of
   \f$Q = T^{-T} T^{-1}\f$, minimised under \f$\det Q = 1\f$ by a 3x3 generalised eigenproblem:
   a global, closed-form solution, with skew or without. With the skew fixed at 0,
   \f$\chi(\alpha) = A/\alpha^4 + B + C\alpha^4\f$ and \f$\alpha^8 = A/C\f$ (the paper's "linear
   in \f$\alpha^{1/8}\f$" is a misprint). With one of the two fixed at another value, the
   minimum is a root of a polynomial of degree at most 8.
2. A circle fit to each line image in the corrected frame.
3. Mirror center and focal length: the sphere whose equator is a line image passes through
   \f$(\xi_x, \xi_y, \pm 2f)\f$ (Corollary 1). With the circles written homogeneously,
   \f$A(x^2 + y^2) + Dx + Ey + F = 0\f$, every sphere gives one linear equation
   \f$A w + D\xi_x + E\xi_y + F = 0\f$ in \f$(\xi_x, \xi_y, w = \|\xi\|^2 + 4f^2)\f$, and a
   straight line image (\f$A = 0\f$) the constraint that it passes through \f$\xi\f$. Their
   least-squares solution gives \f$\xi\f$ and \f$f = \sqrt{w - \|\xi\|^2}/2\f$.

By default the circles are fitted with CIRCLE_FIT_HYPER, each circle's residual in step 1 is
divided by its radius, and each sphere's equation in step 3 is normalised by
\f$\sqrt{D^2 + E^2 - 4AF}\f$ and then weighted by its variance as the circle fit propagates it,
so that short arcs count for less: near-straight arcs do not dominate and straight line images
are ordinary inputs. When the aspect ratio or skew is estimated, a second linear pass
estimates them with the invariant, \f$(q - \xi)^T Q (q - \xi) - m_i^T (q - \xi) - 4f^2 = 0\f$
being linear in \f$Q\f$ and in each line's \f$m_i\f$; it runs from the first estimate and from
the fixed values (1 and 0, or the guess), and the better fitting result is kept, since with few
line images the first estimate can land in another basin. CALIB_PAPER_ALGEBRAIC keeps the
paper's weights and skips this pass.

The refinement (unless CALIB_CLOSED_FORM) minimises the sum of squared pixel distances of the
points to their line images over the estimated intrinsics and the plane of every line (two
angles each): the maximum-likelihood estimate under isotropic Gaussian pixel noise. Every
point has a latent angle along its line, so the distance is exact for elliptical line images
too (aspect ratio or skew not 1 and 0). Levenberg-Marquardt eliminates the latent angles and
the lines' angles block by block.

@param lineImagePoints The points of each line image: a vector of Nx2 single-channel or Nx1 /
1xN 2-channel arrays, CV_32F or CV_64F, in pixels. At least 3 line images; each needs at least
3 points, 5 when the aspect ratio or the skew is estimated; all coordinates finite; no point
repeated within a line image.
@param K Input/output camera matrix (see composeCameraMatrix). Read only with
CALIB_USE_INTRINSIC_GUESS, for the parameters that are fixed; always written, 3x3 CV_64F
(CV_32F into a fixed-type float matrix such as Matx33f).
@param flags A combination of CalibrationFlags. The default estimates the mirror center and the
focal length only, with aspect ratio 1 and skew 0. CALIB_ESTIMATE_XI, CALIB_RADIAL_DISTORTION
and CALIB_TANGENTIAL_DISTORTION need the overload with D and xi and are refused here.
@param criteria Termination of the refinement: at most maxCount iterations (COUNT; 100 without
it), and stop when an undamped iteration lowers the cost by less than the fraction epsilon
(EPS; 1e-12 without it). maxCount = 0 stops at the starting point of the refinement.
@param stdDeviations Optional output, 5x1 CV_64F: the standard deviations of
\f$(f, c_x, c_y, a, \beta)\f$ from the final Jacobian and the noise level estimated from the
residuals (zero for fixed parameters, NaN when no measurement is redundant). They come from
the refinement: with CALIB_CLOSED_FORM the output is released (left empty).
@param perLineErrors Optional output, n x 1 CV_64F: the RMS distance in pixels of each line
image's points to its line image fitted with the estimated intrinsics (for rejected line
images too).
@param inlierMask Optional output, n x 1 CV_8U: 1 for the line images used, 0 for those
CALIB_ROBUST rejected.
@return The RMS over the points of the line images used of their distances in pixels to their
fitted line images: the paper's measure of fit (Table 1).

Bad input throws cv::Exception with a message that names the line image at fault: too few line
images or points, NaN or Inf, repeated points. So do the configurations that do not determine
the intrinsics, detected from the conditioning of the linear systems: coaxal line images (their
planes share one line through the viewpoint, as for parallel 3D lines), line images that are
all straight when the aspect ratio or skew is estimated, and data whose spheres meet below the
image plane (no real focal length).
 */
CV_EXPORTS_W double calibrateParacatadioptric(
        InputArrayOfArrays lineImagePoints, InputOutputArray K,
        // Qualified: OpenCV's Python bindings copy the default into code that sees both
        // cv::CALIB_FIX_ASPECT_RATIO (calib3d) and this one.
        int flags = omnipara::CALIB_FIX_ASPECT_RATIO | omnipara::CALIB_FIX_SKEW,
        TermCriteria criteria = TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 100, 1e-10),
        OutputArray stdDeviations = noArray(), OutputArray perLineErrors = noArray(),
        OutputArray inlierMask = noArray());

/** @brief Calibrates a real paracatadioptric camera, whose mirror and lens are not perfect:
the unified model of cv::omnidir with xi and lens distortion, from line images alone.

The model is the one of projectPoints: a ray \f$X\f$ goes to
\f$m = (x, y) / (z + \xi \|X\|)\f$, then to \f$d = m (1 + k_1 r^2 + k_2 r^4) +
(2 p_1 m_x m_y + p_2 (r^2 + 2 m_x^2), p_1 (r^2 + 2 m_y^2) + 2 p_2 m_x m_y)\f$ with
\f$r = \|m\|\f$, then through K to a pixel; \f$\xi = 1\f$ and \f$D = 0\f$ is the ideal camera
of the overload without D and xi, which this overload then computes exactly.

The start is the ideal closed form (the distortion and xi at their fixed values or their
guesses), and the maximum-likelihood refinement then estimates the free parameters with the
rest: the points' distances to their line images stay exact, through a latent position of
every point along its 3D line, although the line images of a distorted camera are no circles.
CALIB_ROBUST runs RANSAC with the ideal closed form, then the robust refinement with the free
xi and distortion, its tests measured after the estimated distortion is undone.

What line images determine (their Cramer-Rao bounds: computeCramerRaoBound; omnipara_accuracy
--distortion tabulates them over simulated scenes):
- the radial distortion with f and the center: yes, at a price in f, which k1 and k2 are
  strongly correlated with: k1 is told from f only by how the line images bend towards the
  rim, so the line images must reach it.
- the tangential distortion with the center: yes, at a small price in the center, with which
  (p1, p2) are moderately correlated.
- xi with f (no radial distortion): yes, strongly correlated with f.
- xi with the radial distortion: no. At xi = 1 and D = 0 a change of xi is, to first order,
  exactly one of f and k1 (\f$\partial \log r / \partial \xi = -(1 + r^2)/2\f$ with r the
  normalised radius), so the Fisher information is singular, and elsewhere nearly so. The
  function refuses CALIB_ESTIMATE_XI | CALIB_RADIAL_DISTORTION: fix xi (at 1, or at a value
  known from elsewhere with CALIB_USE_INTRINSIC_GUESS) and estimate the distortion,
  cv::omnidir's usual choice for a paraboloid.
Beyond these combinations: when at the solution the Fisher information of the free parameters,
scaled to unit diagonal, has a reciprocal condition number below 1e-12, the function throws a
cv::Exception that names the parameters of the unresolved combination rather than return
deviations that mean nothing (with the radial distortion free, noisy short line images can
lead the estimate along the valley of f and k1 to such a point).

@param lineImagePoints As in the overload without D and xi.
@param K Input/output camera matrix, as in the overload without D and xi.
@param D Input/output distortion \f$(k_1, k_2, p_1, p_2)\f$. Read only with
CALIB_USE_INTRINSIC_GUESS: 4 values of CV_32F or CV_64F in any layout, or empty for no
distortion; the fixed coefficients keep these values, the free ones start from them. Always
written, 1x4 CV_64F.
@param xi Input/output mirror parameter (finite, >= 0). Read only with
CALIB_USE_INTRINSIC_GUESS, as D; always written. In Python an argument and a returned value.
@param flags CalibrationFlags: those of the overload without D and xi, and CALIB_ESTIMATE_XI,
CALIB_RADIAL_DISTORTION, CALIB_TANGENTIAL_DISTORTION. CALIB_CLOSED_FORM is the ideal model's:
it refuses these three, and an ideal camera's guess that is not ideal.
@param criteria Termination of the refinement, as in the overload without D and xi.
@param stdDeviations Optional output, 10x1 CV_64F: the standard deviations of
\f$(f, c_x, c_y, a, \beta, \xi, k_1, k_2, p_1, p_2)\f$, zero for fixed parameters; released with
CALIB_CLOSED_FORM.
@param perLineErrors Optional output, as in the overload without D and xi, with the distorted
camera.
@param inlierMask Optional output, as in the overload without D and xi.
@return The RMS distance in pixels of the points of the line images used to their line images.

Bad input throws cv::Exception as in the overload without D and xi, and also for a D that is
not 4 values or a xi that is NaN, infinite or negative (with CALIB_USE_INTRINSIC_GUESS).
 */
CV_EXPORTS_W double calibrateParacatadioptric(
        InputArrayOfArrays lineImagePoints, InputOutputArray K, InputOutputArray D,
        CV_IN_OUT double& xi,
        int flags = omnipara::CALIB_FIX_ASPECT_RATIO | omnipara::CALIB_FIX_SKEW,
        TermCriteria criteria = TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 100, 1e-10),
        OutputArray stdDeviations = noArray(), OutputArray perLineErrors = noArray(),
        OutputArray inlierMask = noArray());

/** @brief The Cramer-Rao bound of the intrinsics for a scene: the smallest covariance that an
unbiased estimator can reach from its line images under isotropic Gaussian pixel noise.

It is the inverse Fisher information of the intrinsics, with the lines' planes and the points'
positions along them as nuisance parameters: the covariance of calibrateParacatadioptric's
refinement to first order.

@param noiseFreeLineImagePoints The true pixels of each line image, as in
calibrateParacatadioptric (at least 3 line images of at least 2 points).
@param K The true camera matrix.
@param sigma Standard deviation of the noise on each pixel coordinate (> 0).
@param flags CALIB_FIX_ASPECT_RATIO and CALIB_FIX_SKEW: the parameters taken as known.
@param stdDeviations Output, 5x1 CV_64F: the square roots of the bound's diagonal for
\f$(f, c_x, c_y, a, \beta)\f$, zero for known parameters.
@param covariance Optional output, 5x5 CV_64F: the bound itself.
 */
CV_EXPORTS_W void computeCramerRaoBound(InputArrayOfArrays noiseFreeLineImagePoints, InputArray K,
                                        double sigma, int flags, OutputArray stdDeviations,
                                        OutputArray covariance = noArray());

/** @brief The Cramer-Rao bound of the unified model's parameters, xi and distortion included,
for a scene.

As the overload without D and xi, for the camera (K, D, xi) of projectPoints and the
parameters that flags free.

@param noiseFreeLineImagePoints The true pixels of each line image (at least 3 line images of
at least 2 points).
@param K The true camera matrix.
@param D The true distortion \f$(k_1, k_2, p_1, p_2)\f$: 4 values or empty (none).
@param xi The true mirror parameter (finite, >= 0).
@param sigma Standard deviation of the noise on each pixel coordinate (> 0).
@param flags CALIB_FIX_ASPECT_RATIO and CALIB_FIX_SKEW (the parameters taken as known), and
CALIB_ESTIMATE_XI, CALIB_RADIAL_DISTORTION and CALIB_TANGENTIAL_DISTORTION (those estimated).
@param stdDeviations Output, 10x1 CV_64F: the square roots of the bound's diagonal for
\f$(f, c_x, c_y, a, \beta, \xi, k_1, k_2, p_1, p_2)\f$, zero for known parameters.
@param covariance Optional output, 10x10 CV_64F: the bound itself.

Throws cv::Exception, naming the parameters, when the scene does not determine a combination
of the free parameters (the Fisher information, scaled to unit diagonal, has a reciprocal
condition number below 1e-12): CALIB_ESTIMATE_XI with CALIB_RADIAL_DISTORTION at xi = 1 and
D = 0, for instance.
 */
CV_EXPORTS_W void computeCramerRaoBound(InputArrayOfArrays noiseFreeLineImagePoints, InputArray K,
                                        InputArray D, double xi, double sigma, int flags,
                                        OutputArray stdDeviations,
                                        OutputArray covariance = noArray());

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_CALIBRATION_HPP
