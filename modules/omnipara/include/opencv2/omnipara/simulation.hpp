// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_SIMULATION_HPP
#define OPENCV_OMNIPARA_SIMULATION_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief The scene of the paper's simulations (section 4.1); the defaults are the paper's. */
struct CV_EXPORTS_W_SIMPLE SimulationParams
{
    CV_WRAP SimulationParams()
        : numLines(20),
          pointsPerLine(20),
          focalLength(120),
          centerRange(240),
          aspectRatio(1),
          skew(0),
          fieldOfView(180),
          noiseSigma(1),
          subtendedMean(90),
          subtendedStddev(28),
          subtendedMin(45),
          subtendedMax(180),
          seed(0),
          xi(1),
          distortion(0, 0, 0, 0)
    {
    }

    CV_PROP_RW int numLines;         //!< Number of line images.
    CV_PROP_RW int pointsPerLine;    //!< Points on each line image.
    CV_PROP_RW double focalLength;   //!< f in pixels.
    /** @brief The mirror center is drawn uniformly from \f$[-c, c]^2\f$ with this c. */
    CV_PROP_RW double centerRange;
    CV_PROP_RW double aspectRatio;   //!< a = alpha^2 of the true camera.
    CV_PROP_RW double skew;          //!< beta of the true camera.
    /** @brief Full field of view in degrees, in (0, 360): rays within half of it from the
    mirror axis \f$(0, 0, 1)\f$ are visible. 180 is a hemisphere. */
    CV_PROP_RW double fieldOfView;
    /** @brief Standard deviation in pixels of the Gaussian noise added to each coordinate. */
    CV_PROP_RW double noiseSigma;
    CV_PROP_RW double subtendedMean; //!< Mean of the maximum subtended angle, degrees.
    CV_PROP_RW double subtendedStddev; //!< Its standard deviation, degrees.
    CV_PROP_RW double subtendedMin;  //!< Lower truncation of the angle, degrees.
    CV_PROP_RW double subtendedMax;  //!< Upper truncation of the angle, degrees.
    CV_PROP_RW int seed;             //!< Seed of the random generator.
    /** @brief The mirror parameter of the true camera, finite and >= 0 (1: the ideal
    paraboloid; see projectPoints). */
    CV_PROP_RW double xi;
    /** @brief The lens distortion \f$(k_1, k_2, p_1, p_2)\f$ of the true camera, as cv::omnidir's
    (0: none). */
    CV_PROP_RW Vec4d distortion;
};

/** @brief Simulates line images with the protocol of section 4.1 of @cite Geyer2002.

For each line: a plane normal uniform on the sphere, redrawn while the visible part of its line
image (the rays within the field of view) subtends less than `subtendedMin`; a maximum
subtended angle from the truncated normal distribution, clipped to the visible part; a central
ray uniform on the visible part; rays at angles uniform within half the maximum subtended
angle of it, redrawn while outside the field of view; projection with the true camera
(eqs. 1 and 2, or the unified model with xi and distortion, as projectPoints) and Gaussian
noise. The field of view is in ray space whatever xi and the distortion. The same seed gives
the same scene (xi and the distortion change the pixels, not the rays).

Throws cv::Exception when the true camera is not one-to-one over the field of view: xi such
that rays within it do not project or fold over (\f$\cos\theta + \xi > 0\f$ and
\f$1 + \xi\cos\theta > 0\f$ are needed for every angle \f$\theta\f$ from the axis within it), or
a distortion that folds the image over within it (its Jacobian determinant not positive
somewhere on the disc of the field's undistorted coordinates).

@param params The scene.
@param lineImagePoints Output: numLines arrays of pointsPerLine x 2 CV_64F noisy pixels.
@param K Output: the true camera matrix, 3x3 CV_64F (xi and the distortion are the params').
@param normals Output: numLines x 3 CV_64F, the true unit normals of the lines' planes
through the viewpoint, \f$n_z \ge 0\f$.
@param noiseFreePoints Optional output: the same points before the noise is added.
 */
CV_EXPORTS_W void simulateLineImages(const SimulationParams& params,
                                       OutputArrayOfArrays lineImagePoints, OutputArray K,
                                       OutputArray normals,
                                       OutputArrayOfArrays noiseFreePoints = noArray());

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_SIMULATION_HPP
