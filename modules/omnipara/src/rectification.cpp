// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
//
// Plane rectification (§3.2 of the paper) on the sphere of directions: a line image is the
// unit normal n of its plane through the viewpoint (fitLineImage), a set of parallel lines with
// direction u has n . u = 0 for all its line images (their circles are coaxal and meet at the
// vanishing points, the images of +-u), and the plane's normal N is perpendicular to every u
// (the horizon is the line image of N). The paper's steps in pixels (the line through the
// circles' centers, the vanishing points on it, the circle through them) are these same fits
// written in the image; on the sphere they stay finite when a line image is a straight line
// (n_z = 0) or a vanishing point lies far outside the image.
#include "precomp.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "input_arrays.hpp"
#include "intrinsics.hpp"
#include "line_image_fit.hpp"
#include "paracatadioptric_model.hpp"

namespace cv {
namespace omnipara {

namespace {

using detail::Intrinsics;
using detail::Points2d;
using Model = detail::ParacatadioptricModel<double>;
using Eigen::Vector3d;

/// Normals of one set that span less than this angle (radians) leave its axis undetermined.
const double kMinAxisSpread = 1e-5;
/// Directions of two sets closer than this (radians) give no horizon.
const double kMinDirectionAngle = 0.1 * CV_PI / 180;

Vector3d readNormal(InputArray normal, const char* function)
{
    const Mat m = normal.getMat();
    if (m.total() * m.channels() != 3 || (m.depth() != CV_32F && m.depth() != CV_64F))
        CV_Error(Error::StsBadArg, cv::format("%s: normal must have 3 values, CV_32F or CV_64F",
                                              function));
    Mat d;
    m.reshape(1, 3).convertTo(d, CV_64F);
    const Vector3d n(d.at<double>(0), d.at<double>(1), d.at<double>(2));
    if (!std::isfinite(n.norm()) || !(n.norm() > 0))
        CV_Error(Error::StsBadArg, cv::format("%s: normal must be finite and not zero", function));
    return n.normalized();
}

/// The unit vector closest to perpendicular to all of `vs` (least squares), and the spread of
/// `vs` about it: the square roots of the two larger eigenvalues over the largest.
Vector3d leastPerpendicular(const std::vector<Vector3d>& vs, double* spread = nullptr,
                            double* residual = nullptr)
{
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (const Vector3d& v : vs)
        S += v * v.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
    const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);
    if (spread)
        *spread = lambda[2] > 0 ? std::sqrt(lambda[1] / lambda[2]) : 0.0;
    if (residual)
        *residual = lambda[0];
    return eig.eigenvectors().col(0);
}

/// Any unit vector perpendicular to v.
Vector3d perpendicular(const Vector3d& v)
{
    const Vector3d a = std::abs(v.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
    return v.cross(a).normalized();
}

/// What the fit needs of one point: the residual of eq. 5 in normalised coordinates is h . n
/// and its gradient in pixels M n (see fitLineImage).
struct PointTerm
{
    Vector3d h;
    Eigen::Matrix<double, 2, 3> M;
};

/// The unit ray of a pixel and its derivative in the pixel (3x2), for a camera with distortion
/// or xi != 1: on the unit sphere dX = B a for a tangent basis B, d(pixel) = (J B) a with J the
/// projection's dPixel/dX, so dX/d(pixel) = B (J B)^-1. False where the pixel does not
/// back-project.
bool rayAndDerivative(const Model::Params& params, const Eigen::Vector2d& pixel, Vector3d& ray,
                      Eigen::Matrix<double, 3, 2>& dray_dpixel)
{
    ray = Model::unproject(params, pixel);
    Eigen::Vector2d reprojected;
    Model::Mat23 dPixel_dX;
    if (!ray.allFinite() || !Model::project(params, ray, reprojected, &dPixel_dX))
        return false;
    const Vector3d b1 = ray.unitOrthogonal(), b2 = ray.cross(b1);
    Eigen::Matrix<double, 3, 2> B;
    B << b1, b2;
    const Eigen::Matrix2d JB = dPixel_dX * B;
    if (!(std::abs(JB.determinant()) > 0))
        return false;
    dray_dpixel = B * JB.inverse();
    return dray_dpixel.allFinite();
}

std::vector<PointTerm> pointTerms(const Points2d& pixels, const Intrinsics& intrinsics)
{
    const Model::Params params = intrinsics.params();
    std::vector<PointTerm> terms;
    terms.reserve(pixels.size());
    if (!intrinsics.isIdeal())
    {
        // The residual is n . ray(pixel) (eq. 5 is its ideal form, h = -(1 + |m|^2) ray),
        // with its exact gradient in pixels; the pixels that do not back-project are left out.
        for (const Eigen::Vector2d& pixel : pixels)
        {
            Vector3d ray;
            Eigen::Matrix<double, 3, 2> dray;
            if (!rayAndDerivative(params, pixel, ray, dray))
                continue;
            PointTerm t;
            t.h = -ray;
            t.M = -dray.transpose();
            terms.push_back(t);
        }
        return terms;
    }
    const Eigen::Matrix2d dm_dpixel = (2 * intrinsics.f * intrinsics.affine()).inverse();
    for (const Eigen::Vector2d& pixel : pixels)
    {
        const Eigen::Vector2d m = Model::normalize(params, pixel);
        PointTerm t;
        t.h = Vector3d(-2 * m.x(), -2 * m.y(), m.squaredNorm() - 1);
        Eigen::Matrix<double, 2, 3> G;
        G << -2, 0, 2 * m.x(), 0, -2, 2 * m.y();
        t.M = dm_dpixel.transpose() * G;
        terms.push_back(t);
    }
    return terms;
}

/// Sampson distance of a point to the line image of n, and optionally its gradient in n.
double sampson(const PointTerm& t, const Vector3d& n, Vector3d* d_dn = nullptr)
{
    const Eigen::Vector2d grad = t.M * n;
    const double g = t.h.dot(n);
    const double len2 = std::max(grad.squaredNorm(), 1e-300);
    const double len = std::sqrt(len2);
    if (d_dn)
        *d_dn = t.h / len - g / (len2 * len) * (t.M.transpose() * grad);
    return g / len;
}

/// The model of the refinement: the plane's normal, one direction per set in the plane, one
/// line-image normal per line about its set's direction.
struct PlaneModel
{
    Vector3d N;
    std::vector<Vector3d> u;  ///< per set, perpendicular to N
    std::vector<Vector3d> n;  ///< per line, perpendicular to its set's u
};

/// The local parametrisation around a model: (dN1, dN2) on the sphere of N, dphi_g turns u_g
/// about N, dtheta_j turns n_j about u_g.
struct LocalFrame
{
    Vector3d e1, e2;
};

Vector3d localN(const PlaneModel& m, const LocalFrame& fr, double d1, double d2)
{
    return (m.N + d1 * fr.e1 + d2 * fr.e2).normalized();
}

Vector3d localU(const Vector3d& u0, const Vector3d& N, double dphi)
{
    const Vector3d ubar = (u0 - u0.dot(N) * N).normalized();
    return std::cos(dphi) * ubar + std::sin(dphi) * N.cross(ubar);
}

Vector3d localLine(const Vector3d& n0, const Vector3d& u0, const Vector3d& u, double dtheta)
{
    const Vector3d w0 = u0.cross(n0);
    const Vector3d t = std::cos(dtheta) * n0 + std::sin(dtheta) * w0;
    return (t - t.dot(u) * u).normalized();
}

/// n_j as a function of its four local parameters (dN1, dN2, dphi_g, dtheta_j).
Vector3d lineNormal(const PlaneModel& m, const LocalFrame& fr, int g, int j, const double p[4])
{
    const Vector3d N = localN(m, fr, p[0], p[1]);
    const Vector3d u = localU(m.u[g], N, p[2]);
    return localLine(m.n[j], m.u[g], u, p[3]);
}

PlaneModel applyStep(const PlaneModel& m, const LocalFrame& fr, const std::vector<int>& setOf,
                     const Eigen::VectorXd& step)
{
    const int G = static_cast<int>(m.u.size());
    PlaneModel out = m;
    out.N = localN(m, fr, step[0], step[1]);
    for (int g = 0; g < G; ++g)
        out.u[g] = localU(m.u[g], out.N, step[2 + g]);
    for (size_t j = 0; j < m.n.size(); ++j)
        out.n[j] = localLine(m.n[j], m.u[setOf[j]], out.u[setOf[j]], step[2 + G + j]);
    return out;
}

double sumOfSquares(const PlaneModel& m, const std::vector<std::vector<PointTerm>>& terms)
{
    double sum = 0;
    for (size_t j = 0; j < terms.size(); ++j)
        for (const PointTerm& t : terms[j])
            sum += std::pow(sampson(t, m.n[j]), 2);
    return sum;
}

/// Gauss-Newton normal equations at m: H = J^T J, b = J^T r.
void normalEquations(const PlaneModel& m, const LocalFrame& fr, const std::vector<int>& setOf,
                     const std::vector<std::vector<PointTerm>>& terms, Eigen::MatrixXd& H,
                     Eigen::VectorXd& b)
{
    const int G = static_cast<int>(m.u.size());
    const int L = static_cast<int>(m.n.size());
    const int P = 2 + G + L;
    H.setZero(P, P);
    b.setZero(P);
    const double h = 1e-7;
    for (int j = 0; j < L; ++j)
    {
        const int g = setOf[j];
        // dn_j / d(dN1, dN2, dphi_g, dtheta_j) by central differences: a 3x4 matrix per line,
        // exact to ~1e-13, chained below with the analytic gradient in n of each point.
        Eigen::Matrix<double, 3, 4> dn;
        for (int k = 0; k < 4; ++k)
        {
            double plus[4] = {0, 0, 0, 0}, minus[4] = {0, 0, 0, 0};
            plus[k] = h;
            minus[k] = -h;
            dn.col(k) = (lineNormal(m, fr, g, j, plus) - lineNormal(m, fr, g, j, minus)) / (2 * h);
        }
        const int cols[4] = {0, 1, 2 + g, 2 + G + j};
        Eigen::Matrix4d Hj = Eigen::Matrix4d::Zero();
        Eigen::Vector4d bj = Eigen::Vector4d::Zero();
        for (const PointTerm& t : terms[j])
        {
            Vector3d d_dn;
            const double r = sampson(t, m.n[j], &d_dn);
            const Eigen::Vector4d row = dn.transpose() * d_dn;
            Hj += row * row.transpose();
            bj += row * r;
        }
        for (int a = 0; a < 4; ++a)
        {
            b[cols[a]] += bj[a];
            for (int c = 0; c < 4; ++c)
                H(cols[a], cols[c]) += Hj(a, c);
        }
    }
}

LocalFrame frameAt(const PlaneModel& m)
{
    LocalFrame fr;
    fr.e1 = perpendicular(m.N);
    fr.e2 = m.N.cross(fr.e1);
    return fr;
}

/// Levenberg-Marquardt from m; returns the covariance of N (3x3, up to the noise variance)
/// through `covN` and the final sum of squares.
double refine(PlaneModel& m, const std::vector<int>& setOf,
              const std::vector<std::vector<PointTerm>>& terms, const TermCriteria& criteria,
              Eigen::Matrix3d* covN)
{
    const int maxIter = (criteria.type & TermCriteria::COUNT) ? criteria.maxCount : 100;
    const double eps = (criteria.type & TermCriteria::EPS) ? criteria.epsilon : 0.0;
    double cost = sumOfSquares(m, terms);
    double lambda = 1e-3;
    Eigen::MatrixXd H;
    Eigen::VectorXd b;
    for (int iter = 0; iter < maxIter; ++iter)
    {
        const LocalFrame fr = frameAt(m);
        normalEquations(m, fr, setOf, terms, H, b);
        bool improved = false;
        for (int attempt = 0; attempt < 20 && !improved; ++attempt)
        {
            Eigen::MatrixXd A = H;
            A.diagonal() += lambda * (H.diagonal().array() + 1e-12).matrix();
            const Eigen::VectorXd step = A.ldlt().solve(-b);
            if (!step.allFinite())
            {
                lambda *= 10;
                continue;
            }
            const PlaneModel next = applyStep(m, fr, setOf, step);
            const double nextCost = sumOfSquares(next, terms);
            if (nextCost <= cost)
            {
                const double decrease = cost - nextCost;
                m = next;
                improved = true;
                lambda = std::max(lambda / 10, 1e-12);
                const bool converged = decrease <= eps * std::max(cost, 1e-300) ||
                                       step.lpNorm<Eigen::Infinity>() < 1e-14;
                cost = nextCost;
                if (converged)
                    iter = maxIter;
            }
            else
                lambda *= 10;
        }
        if (!improved)
            break;
    }
    if (covN)
    {
        const LocalFrame fr = frameAt(m);
        normalEquations(m, fr, setOf, terms, H, b);
        // The covariance of (dN1, dN2) is the upper-left block of H^-1.
        const Eigen::MatrixXd Hinv = H.completeOrthogonalDecomposition().pseudoInverse();
        Eigen::Matrix<double, 3, 2> E;
        E.col(0) = fr.e1;
        E.col(1) = fr.e2;
        *covN = E * Hinv.topLeftCorner<2, 2>() * E.transpose();
    }
    return cost;
}

void writeVec3(const Vector3d& v, OutputArray out)
{
    Mat(3, 1, CV_64F, const_cast<double*>(v.data())).copyTo(out);
}

}  // namespace

LineGroupingParams::LineGroupingParams() : angleTolerance(0.5), minLines(3), maxGroups(0) {}

namespace {

/// Refuses grouping parameters outside their ranges.
void checkGroupingParams(const LineGroupingParams& params)
{
    if (!(params.angleTolerance > 0) || !(params.angleTolerance < 90))
        CV_Error(Error::StsOutOfRange, "groupParallelLineImages: params.angleTolerance must be "
                                       "in (0, 90) degrees");
    if (params.minLines < 3)
        CV_Error(Error::StsOutOfRange, "groupParallelLineImages: params.minLines must be at "
                                       "least 3 (any two line images share a pair of points)");
    if (params.maxGroups < 0)
        CV_Error(Error::StsOutOfRange, "groupParallelLineImages: params.maxGroups is negative");
}

/// Line images grouped greedily by a common direction: line image k, the unit normal n_k of
/// its plane, is parallel to u when |n_k . u| < tol (the sine of the angle tolerance).
class ParallelSets
{
public:
    ParallelSets(const std::vector<Vector3d>& normals, double tol)
        : n_(normals), label_(normals.size(), -1), tol_(tol)
    {
    }

    /// The line images of no set yet that are parallel to u.
    std::vector<int> members(const Vector3d& u) const
    {
        std::vector<int> in;
        for (int k = 0; k < size(); ++k)
            if (label_[k] < 0 && std::abs(n_[k].dot(u)) < tol_)
                in.push_back(k);
        return in;
    }

    /// The common direction of the pair of free line images that the most free line images
    /// share, ties going to the smaller sum of |n . u|; `count` is how many share it (0: none).
    Vector3d mostSharedDirection(int& count) const
    {
        const int L = size();
        int bestCount = 0;
        double bestSum = 0;
        Vector3d best;
        for (int i = 0; i < L; ++i)
        {
            if (label_[i] >= 0)
                continue;
            for (int j = i + 1; j < L; ++j)
            {
                if (label_[j] >= 0)
                    continue;
                const Vector3d c = n_[i].cross(n_[j]);
                // Nearly the same plane: the direction is noise.
                if (c.norm() < tol_)
                    continue;
                const Vector3d u = c.normalized();
                int shared = 0;
                double sum = 0;
                for (int k = 0; k < L; ++k)
                {
                    const double e = std::abs(n_[k].dot(u));
                    if (label_[k] < 0 && e < tol_)
                    {
                        ++shared;
                        sum += e;
                    }
                }
                if (shared > bestCount || (shared == bestCount && sum < bestSum))
                {
                    bestCount = shared;
                    bestSum = sum;
                    best = u;
                }
            }
        }
        count = bestCount;
        return best;
    }

    /// The direction refitted on its members (the axis fit) until the members settle, for at
    /// most five passes or until they would drop under minLines; `in` is the members kept.
    Vector3d refine(Vector3d u, int minLines, std::vector<int>& in) const
    {
        in = members(u);
        for (int pass = 0; pass < 5; ++pass)
        {
            std::vector<Vector3d> vs;
            for (int k : in)
                vs.push_back(n_[k]);
            u = leastPerpendicular(vs);
            std::vector<int> next = members(u);
            if (next == in || static_cast<int>(next.size()) < minLines)
                break;
            in = next;
        }
        return u;
    }

    /// Puts the line images `in` into set `set`.
    void assign(const std::vector<int>& in, int set)
    {
        for (int k : in)
            label_[k] = set;
    }

    /// Each line image's set, -1 for none.
    const std::vector<int>& labels() const { return label_; }

private:
    int size() const { return static_cast<int>(n_.size()); }

    std::vector<Vector3d> n_;
    std::vector<int> label_;
    double tol_;
};

/// The unit normal of each line image's plane (eq. 9).
std::vector<Vector3d> lineNormals(const std::vector<Points2d>& sets, const Intrinsics& intrinsics)
{
    std::vector<Vector3d> n(sets.size());
    for (size_t j = 0; j < sets.size(); ++j)
        n[j] = detail::fitLineImage(sets[j], intrinsics);
    return n;
}

/// Writes the sets' directions as a Gx1 CV_64FC3 where they are asked for.
void writeDirections(const std::vector<Vector3d>& dirs, OutputArray directions)
{
    if (!directions.needed())
        return;
    Mat d(static_cast<int>(dirs.size()), 1, CV_64FC3);
    for (size_t g = 0; g < dirs.size(); ++g)
        d.at<Vec3d>(static_cast<int>(g)) = Vec3d(dirs[g].x(), dirs[g].y(), dirs[g].z());
    d.copyTo(directions);
}

int groupLineImages(InputArrayOfArrays lineImagePoints, const Intrinsics& intrinsics,
                    OutputArray groups, OutputArray directions, const LineGroupingParams& params)
{
    checkGroupingParams(params);
    const std::vector<Points2d> sets = detail::readLineImageSets(lineImagePoints, 0, 2, true,
                                                                 "groupParallelLineImages");
    ParallelSets grouping(lineNormals(sets, intrinsics),
                          std::sin(params.angleTolerance * CV_PI / 180));
    std::vector<Vector3d> dirs;
    while (params.maxGroups == 0 || static_cast<int>(dirs.size()) < params.maxGroups)
    {
        int count = 0;
        const Vector3d start = grouping.mostSharedDirection(count);
        if (count < params.minLines)
            break;
        std::vector<int> in;
        const Vector3d u = grouping.refine(start, params.minLines, in);
        if (static_cast<int>(in.size()) < params.minLines)
            break;
        grouping.assign(in, static_cast<int>(dirs.size()));
        dirs.push_back(u.z() < 0 ? Vector3d(-u) : u);
    }
    Mat(grouping.labels(), true).copyTo(groups);
    writeDirections(dirs, directions);
    return static_cast<int>(dirs.size());
}

/// Refuses unknown flags and a negative iteration count.
void checkPlaneArguments(int flags, const TermCriteria& criteria)
{
    if (flags & ~PLANE_CLOSED_FORM)
        CV_Error(Error::StsBadFlag, cv::format("estimatePlaneOrientation: unknown flags 0x%x",
                                               flags & ~PLANE_CLOSED_FORM));
    if ((criteria.type & TermCriteria::COUNT) && criteria.maxCount < 0)
        CV_Error(Error::StsOutOfRange, "estimatePlaneOrientation: criteria.maxCount is negative");
}

/// The line images of each set, the sets in increasing order of label (a negative label is
/// no set); refuses a set of one line image and fewer than two sets.
std::map<int, std::vector<int>> setsOfLabels(InputArray groups, int L)
{
    Mat labelsMat = groups.getMat();
    if (labelsMat.empty() || static_cast<int>(labelsMat.total()) != L ||
        labelsMat.channels() != 1)
        CV_Error(Error::StsBadSize, cv::format("estimatePlaneOrientation: groups must hold one "
                                               "label per line image (%d), got %d values", L,
                                               static_cast<int>(labelsMat.total() *
                                                                labelsMat.channels())));
    Mat labels;
    labelsMat.reshape(1, L).convertTo(labels, CV_32S);

    std::map<int, std::vector<int>> byLabel;
    for (int j = 0; j < L; ++j)
        if (labels.at<int>(j) >= 0)
            byLabel[labels.at<int>(j)].push_back(j);
    for (const auto& kv : byLabel)
        if (kv.second.size() < 2)
            CV_Error(Error::StsBadArg, cv::format("estimatePlaneOrientation: set %d has one line "
                                                  "image; each set of parallel lines needs at "
                                                  "least two", kv.first));
    if (byLabel.size() < 2)
        CV_Error(Error::StsBadArg, cv::format("estimatePlaneOrientation: need at least two sets "
                                              "of at least two parallel lines, got %d set(s)",
                                              static_cast<int>(byLabel.size())));
    return byLabel;
}

/// The line images that the plane's model is fitted to, in the order of model.n: each one's
/// points, the terms of its points and its set.
struct PlaneLines
{
    std::vector<const Points2d*> points;
    std::vector<std::vector<PointTerm>> terms;
    std::vector<int> setOf;
};

/// The paper's steps 2 and 3: a line image fitted to each set of points (eq. 9), into model.n
/// and `lines`, and each set's axis of coaxal circles, the direction u_g in every one of its
/// line images' planes (its images are the vanishing points), into model.u.
void fitLinesAndAxes(const std::vector<Points2d>& sets,
                     const std::map<int, std::vector<int>>& byLabel, const Intrinsics& intrinsics,
                     PlaneModel& model, PlaneLines& lines)
{
    for (const auto& kv : byLabel)
    {
        const int g = static_cast<int>(model.u.size());
        std::vector<Vector3d> ns;
        for (int j : kv.second)
        {
            ns.push_back(detail::fitLineImage(sets[j], intrinsics));
            model.n.push_back(ns.back());
            lines.setOf.push_back(g);
            lines.terms.push_back(pointTerms(sets[j], intrinsics));
            lines.points.push_back(&sets[j]);
        }
        double spread = 0;
        Vector3d u = leastPerpendicular(ns, &spread);
        if (spread < kMinAxisSpread)
            CV_Error(Error::StsBadArg, cv::format("estimatePlaneOrientation: the line images of "
                                                  "set %d coincide, so the axis of its circles "
                                                  "(its vanishing points) is undetermined",
                                                  kv.first));
        model.u.push_back(u.z() < 0 ? Vector3d(-u) : u);
    }
}

/// The paper's step 4: the horizon, the great circle through all the vanishing points, whose
/// pole is model.N; refuses sets whose directions coincide.
void fitHorizon(PlaneModel& model)
{
    const int G = static_cast<int>(model.u.size());
    double minAngle = CV_PI;
    for (int a = 0; a < G; ++a)
        for (int c = a + 1; c < G; ++c)
            minAngle = std::min(minAngle, std::asin(std::min(1.0, model.u[a].cross(model.u[c]).norm())));
    double dirSpread = 0;
    model.N = leastPerpendicular(model.u, &dirSpread);
    if (dirSpread < std::sin(kMinDirectionAngle) || (G == 2 && minAngle < kMinDirectionAngle))
        CV_Error(Error::StsBadArg, cv::format("estimatePlaneOrientation: the directions of the "
                                              "sets coincide (within %.2g degrees): their "
                                              "vanishing points are the same and give no horizon",
                                              kMinDirectionAngle * 180 / CV_PI));
}

/// Makes the closed form a model of the refinement: each u_g into the horizon's plane, each
/// n_j through its set's u_g.
void constrainModel(PlaneModel& model, const std::vector<int>& setOf)
{
    for (size_t g = 0; g < model.u.size(); ++g)
        model.u[g] = (model.u[g] - model.u[g].dot(model.N) * model.N).normalized();
    for (int j = 0; j < static_cast<int>(model.n.size()); ++j)
    {
        const Vector3d& u = model.u[setOf[j]];
        Vector3d nj = model.n[j] - model.n[j].dot(u) * u;
        model.n[j] = nj.norm() > 0 ? Vector3d(nj.normalized()) : perpendicular(u);
    }
}

/// The maximum-likelihood refinement of the model; returns the covariance of N scaled by the
/// residual noise (the final sum of squares over the degrees of freedom).
Eigen::Matrix3d refineModel(PlaneModel& model, const PlaneLines& lines,
                            const TermCriteria& criteria)
{
    Eigen::Matrix3d covN = Eigen::Matrix3d::Zero();
    const double cost = refine(model, lines.setOf, lines.terms, criteria, &covN);
    size_t count = 0;
    for (const auto& t : lines.terms)
        count += t.size();
    const int G = static_cast<int>(model.u.size());
    const int dof = static_cast<int>(count) - (2 + G + static_cast<int>(model.n.size()));
    covN *= dof > 0 ? cost / dof : 0.0;
    return covN;
}

/// The sign of N: the plane faces the viewpoint, N . X < 0 for the rays of its points.
void faceTheViewpoint(PlaneModel& model, const PlaneLines& lines, const Intrinsics& intrinsics)
{
    double side = 0;
    const Model::Params params = intrinsics.params();
    for (const Points2d* set : lines.points)
        for (const Eigen::Vector2d& p : *set)
        {
            const Vector3d X = Model::unproject(params, p);
            if (X.allFinite())
                side += model.N.dot(X);
        }
    if (side > 0)
        model.N = -model.N;
}

/// The RMS distance in pixels of the points to the model's line images.
double pointRms(const PlaneModel& model, const PlaneLines& lines, const Intrinsics& intrinsics)
{
    double sum2 = 0;
    size_t count = 0;
    for (size_t j = 0; j < lines.points.size(); ++j)
        for (double d : detail::lineImageDistances(*lines.points[j], model.n[j], intrinsics))
            if (std::isfinite(d))  // NaN where a pixel does not back-project
            {
                sum2 += d * d;
                ++count;
            }
    return std::sqrt(sum2 / std::max<size_t>(count, 1));
}

/// Writes each set's two vanishing points, the images of +u_g and -u_g, as a (2G)x1 CV_64FC2
/// (NaN where a direction does not project) where they are asked for.
void writeVanishingPoints(const PlaneModel& model, const Intrinsics& intrinsics,
                          OutputArray vanishingPoints)
{
    if (!vanishingPoints.needed())
        return;
    const int G = static_cast<int>(model.u.size());
    Mat vp(2 * G, 1, CV_64FC2);
    for (int g = 0; g < G; ++g)
    {
        const Vector3d u = model.u[g].z() < 0 ? Vector3d(-model.u[g]) : model.u[g];
        for (int s = 0; s < 2; ++s)
        {
            Eigen::Vector2d pixel(std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::quiet_NaN());
            Model::project(intrinsics.params(), s == 0 ? u : Vector3d(-u), pixel);
            vp.at<Vec2d>(2 * g + s) = Vec2d(pixel.x(), pixel.y());
        }
    }
    vp.copyTo(vanishingPoints);
}

/// Writes the 3x3 pixel conic of the horizon, the line image of N, where it is asked for; for
/// a camera with distortion or xi != 1, where the horizon is no conic, leaves it empty.
void writeHorizon(const PlaneModel& model, const Intrinsics& intrinsics, OutputArray horizon)
{
    if (!horizon.needed())
        return;
    if (intrinsics.isIdeal())
        Mat(lineImageConic(Vec3d(model.N.x(), model.N.y(), model.N.z()),
                           intrinsics.cameraMatrix())).copyTo(horizon);
    else
        horizon.release();
}

double planeOrientation(InputArrayOfArrays lineImagePoints, InputArray groups,
                        const Intrinsics& intrinsics, OutputArray normal,
                        OutputArray stdDeviations, OutputArray vanishingPoints,
                        OutputArray horizon, int flags, TermCriteria criteria)
{
    checkPlaneArguments(flags, criteria);
    const bool refineMl = !(flags & PLANE_CLOSED_FORM);
    const std::vector<Points2d> sets = detail::readLineImageSets(lineImagePoints, 0, 3, true,
                                                                 "estimatePlaneOrientation");
    const std::map<int, std::vector<int>> byLabel =
            setsOfLabels(groups, static_cast<int>(sets.size()));

    // The paper's closed form (steps 2 to 4), then the maximum likelihood from it.
    PlaneModel model;
    PlaneLines lines;
    fitLinesAndAxes(sets, byLabel, intrinsics, model, lines);
    fitHorizon(model);
    constrainModel(model, lines.setOf);
    const Eigen::Matrix3d covN = refineMl ? refineModel(model, lines, criteria)
                                          : Eigen::Matrix3d::Zero();
    faceTheViewpoint(model, lines, intrinsics);

    const double rms = pointRms(model, lines, intrinsics);
    // The normal is reported in the scene frame (the camera frame with y reversed), where the
    // views of planeViewRotation and initRectifyMaps take it.
    writeVec3(Vector3d(model.N.x(), -model.N.y(), model.N.z()), normal);
    if (stdDeviations.needed())
    {
        if (refineMl)
            writeVec3(covN.diagonal().cwiseMax(0.0).cwiseSqrt(), stdDeviations);
        else
            stdDeviations.release();
    }
    writeVanishingPoints(model, intrinsics, vanishingPoints);
    writeHorizon(model, intrinsics, horizon);
    return rms;
}

}  // namespace

int groupParallelLineImages(InputArrayOfArrays lineImagePoints, InputArray K, OutputArray groups,
                            OutputArray directions, const LineGroupingParams& params)
{
    return groupLineImages(lineImagePoints,
                           Intrinsics::fromCameraMatrix(K, "groupParallelLineImages"), groups,
                           directions, params);
}

int groupParallelLineImages(InputArrayOfArrays lineImagePoints, InputArray K, InputArray D,
                            double xi, OutputArray groups, OutputArray directions,
                            const LineGroupingParams& params)
{
    return groupLineImages(lineImagePoints,
                           Intrinsics::fromCamera(K, D, xi, "groupParallelLineImages"), groups,
                           directions, params);
}

double estimatePlaneOrientation(InputArrayOfArrays lineImagePoints, InputArray groups,
                                InputArray K, OutputArray normal, OutputArray stdDeviations,
                                OutputArray vanishingPoints, OutputArray horizon, int flags,
                                TermCriteria criteria)
{
    return planeOrientation(lineImagePoints, groups,
                            Intrinsics::fromCameraMatrix(K, "estimatePlaneOrientation"), normal,
                            stdDeviations, vanishingPoints, horizon, flags, criteria);
}

double estimatePlaneOrientation(InputArrayOfArrays lineImagePoints, InputArray groups,
                                InputArray K, InputArray D, double xi, OutputArray normal,
                                OutputArray stdDeviations, OutputArray vanishingPoints,
                                OutputArray horizon, int flags, TermCriteria criteria)
{
    return planeOrientation(lineImagePoints, groups,
                            Intrinsics::fromCamera(K, D, xi, "estimatePlaneOrientation"), normal,
                            stdDeviations, vanishingPoints, horizon, flags, criteria);
}

Matx33d planeViewRotation(InputArray normal, double angle)
{
    if (!std::isfinite(angle))
        CV_Error(Error::StsBadArg, "planeViewRotation: angle must be finite");
    const Vector3d N = readNormal(normal, "planeViewRotation");
    const Vector3d z = -N;
    Vector3d x = Vector3d::UnitX() - Vector3d::UnitX().dot(z) * z;
    if (x.norm() < 1e-6)
        x = Vector3d::UnitY() - Vector3d::UnitY().dot(z) * z;
    x.normalize();
    const Vector3d y = z.cross(x);
    const double a = angle * CV_PI / 180;
    const Vector3d xr = std::cos(a) * x + std::sin(a) * y;
    const Vector3d yr = z.cross(xr);
    return Matx33d(xr.x(), xr.y(), xr.z(), yr.x(), yr.y(), yr.z(), z.x(), z.y(), z.z());
}

void initRectifyMaps(InputArray K, InputArray D, double xi, InputArray normal, Size size,
                     double scale, int m1type, OutputArray map1, OutputArray map2, double angle,
                     Point2d offset, double fieldOfView, OutputArray newK, OutputArray R)
{
    if (!(scale > 0) || !std::isfinite(scale))
        CV_Error(Error::StsOutOfRange, "initRectifyMaps: scale must be positive and finite");
    if (!std::isfinite(offset.x) || !std::isfinite(offset.y))
        CV_Error(Error::StsBadArg, "initRectifyMaps: offset must be finite");
    const Matx33d rotation = planeViewRotation(normal, angle);
    const Matx33d view(scale, 0, (size.width - 1) / 2.0 - scale * offset.x,
                       0, scale, (size.height - 1) / 2.0 - scale * offset.y,
                       0, 0, 1);
    initUnwarpMaps(K, D, xi, rotation, view, size, m1type, map1, map2, VIEW_PERSPECTIVE,
                   fieldOfView);
    if (newK.needed())
        Mat(view).copyTo(newK);
    if (R.needed())
        Mat(rotation).copyTo(R);
}

void initRectifyMaps(InputArray K, InputArray normal, Size size, double scale, int m1type,
                     OutputArray map1, OutputArray map2, double angle, Point2d offset,
                     double fieldOfView, OutputArray newK, OutputArray R)
{
    initRectifyMaps(K, noArray(), 1.0, normal, size, scale, m1type, map1, map2, angle, offset,
                    fieldOfView, newK, R);
}

}  // namespace omnipara
}  // namespace cv
