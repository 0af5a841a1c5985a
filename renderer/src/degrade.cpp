// What real devices add to the ideal image, in the order light meets them: defocus of the
// lens, vignetting, then the sensor's shot and read noise.
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {

bool Degradations::any() const
{
    return defocusRadius > 0 || vignetting > 0 || photons > 0;
}

namespace {

/// The defocus kernel: a disc of the given radius, each cell weighted by the part of it that
/// the disc covers (8 x 8 samples a cell), normalised to sum 1.
Mat discKernel(double radius)
{
    const int half = static_cast<int>(std::ceil(radius));
    Mat kernel = Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
    const int sub = 8;
    for (int y = -half; y <= half; ++y)
        for (int x = -half; x <= half; ++x)
        {
            int inside = 0;
            for (int j = 0; j < sub; ++j)
                for (int i = 0; i < sub; ++i)
                {
                    const double px = x - 0.5 + (i + 0.5) / sub, py = y - 0.5 + (j + 0.5) / sub;
                    inside += px * px + py * py <= radius * radius;
                }
            kernel.at<float>(y + half, x + half) = static_cast<float>(inside) / (sub * sub);
        }
    return kernel / sum(kernel)[0];
}

}  // namespace

Mat degrade(const Mat& radiance, const Device& device, const Degradations& d)
{
    device.validate();
    if (radiance.depth() != CV_32F || radiance.size() != device.imageSize)
        CV_Error(Error::StsBadArg, "degrade: the image must be CV_32F of the device's size");
    if (!(d.defocusRadius >= 0 && d.defocusRadius <= 50))
        CV_Error(Error::StsBadArg, "degrade: defocusRadius must be in [0, 50] pixels");
    if (!(d.vignetting >= 0 && d.vignetting <= 1))
        CV_Error(Error::StsBadArg, "degrade: vignetting must be in [0, 1]");
    if (!(d.photons >= 0) || !std::isfinite(d.photons) || !(d.readNoise >= 0) ||
        !std::isfinite(d.readNoise))
        CV_Error(Error::StsBadArg, "degrade: photons and readNoise must be non-negative");
    if (d.readNoise > 0 && d.photons == 0)
        CV_Error(Error::StsBadArg, "degrade: readNoise is in photons: it needs photons > 0");

    Mat image = radiance.clone();
    if (d.defocusRadius > 0)
        filter2D(image, image, -1, discKernel(d.defocusRadius), Point(-1, -1), 0, BORDER_REFLECT);

    if (d.vignetting > 0)
    {
        // Gain 1 - v (|m| / m_rim)^2 on the normalised plane, so that it is v at the rim.
        const Matx33d Kinv = device.cameraMatrix().inv();
        const double rim = std::tan(device.fov * CV_PI / 720);
        const int channels = image.channels();
        for (int y = 0; y < image.rows; ++y)
        {
            float* row = image.ptr<float>(y);
            for (int x = 0; x < image.cols; ++x)
            {
                const Vec3d m = Kinv * Vec3d(x, y, 1);
                const double rho2 = (m[0] * m[0] + m[1] * m[1]) / (rim * rim);
                const float gain = static_cast<float>(std::max(0.0, 1 - d.vignetting * rho2));
                for (int c = 0; c < channels; ++c)
                    row[x * channels + c] *= gain;
            }
        }
    }

    if (d.photons > 0)
    {
        // Photon counts are Poisson with mean radiance * photons; read noise is Gaussian.
        std::mt19937_64 rng(d.seed);
        std::normal_distribution<double> read(0, d.readNoise > 0 ? d.readNoise : 1);
        Mat flat = image.reshape(1);
        for (int y = 0; y < flat.rows; ++y)
        {
            float* row = flat.ptr<float>(y);
            for (int x = 0; x < flat.cols; ++x)
            {
                const double mean = std::max(0.0f, row[x]) * d.photons;
                double count = mean > 0 ? std::poisson_distribution<long>(mean)(rng) : 0;
                if (d.readNoise > 0)
                    count += read(rng);
                row[x] = static_cast<float>(count / d.photons);
            }
        }
    }
    return image;
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
