// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "refinement.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "intrinsics.hpp"
#include "line_image_fit.hpp"
#include "paracatadioptric_model.hpp"

namespace cv {
namespace omnipara {
namespace detail {

namespace {

using Model = ParacatadioptricModel<double>;

/// Marquardt's damping at the start, relative to the diagonal of the normal equations.
const double kInitialDamping = 1e-4;

const char* const kParameterNames[Model::kNumParams] = {"f", "cx", "cy", "aspect ratio", "skew",
                                                        "xi", "k1", "k2", "p1", "p2"};

/// A rotation whose third column is n and whose first is the in-plane direction closest to
/// the mirror axis.
Eigen::Matrix3d rotationWithNormal(const Eigen::Vector3d& n)
{
    Eigen::Vector3d e1 = Eigen::Vector3d::UnitZ() - n.z() * n;
    e1 = e1.norm() > 1e-9 ? Eigen::Vector3d(e1.normalized()) : n.unitOrthogonal();
    Eigen::Matrix3d R;
    R << e1, n.cross(e1), n;
    return R;
}

Eigen::Vector3d rayOf(const Eigen::Matrix3d& R, double phi)
{
    return std::cos(phi) * R.col(0) + std::sin(phi) * R.col(1);
}

/// Huber's loss of the residual norm s and its IRLS weight; no threshold means least squares.
struct Loss
{
    double threshold = 0;

    double cost(double s) const
    {
        return threshold <= 0 || s <= threshold ? s * s : 2 * threshold * s - threshold * threshold;
    }

    double weight(double s) const
    {
        return threshold <= 0 || s <= threshold ? 1.0 : threshold / s;
    }
};

/// The sum of the losses, or infinity when some ray no longer projects.
double totalCost(const LineImageBundle& b, const std::vector<Points2d>& sets, const Loss& loss)
{
    const Model::Params params = b.intrinsics.params();
    double cost = 0;
    for (size_t i = 0; i < sets.size(); ++i)
        for (size_t j = 0; j < sets[i].size(); ++j)
        {
            Eigen::Vector2d pixel;
            if (!Model::project(params, rayOf(b.rotations[i], b.phi[i][j]), pixel))
                return std::numeric_limits<double>::infinity();
            cost += loss.cost((pixel - sets[i][j]).norm());
        }
    return cost;
}

// The blocks below are sized for N free parameters at most, of which the first k are used:
// N = 5 when only the ideal model's parameters are free (the ideal model's speed, unchanged),
// N = 10 otherwise.

/// One point's share of the normal equations after its latent angle is eliminated.
template <int N>
struct PointBlock
{
    Eigen::Matrix<double, N, 1> vc;  ///< J_c^T w J_phi (first k entries)
    Eigen::Vector2d vd;              ///< J_d^T w J_phi
    double gp = 0;                   ///< J_phi^T w r
    double hpp = 1;                  ///< damped J_phi^T w J_phi
};

/// One line's share after its two angles are eliminated, kept for the back-substitution.
template <int N>
struct LineBlock
{
    Eigen::Matrix<double, N, 2> Hcd;
    Eigen::Matrix2d HddInv;
    Eigen::Vector2d gd;
    std::vector<PointBlock<N>> points;
    Eigen::Matrix<double, N, N> S;  ///< the line's share of the reduced system
    Eigen::Matrix<double, N, 1> b;
};

/// The Gauss-Newton system reduced to the free intrinsics, with Marquardt's damping mu on
/// every diagonal block: S dc = -b.
template <int N>
struct ReducedSystem
{
    using VecN = Eigen::Matrix<double, N, 1>;
    using MatN = Eigen::Matrix<double, N, N>;
    int k = 0;
    MatN S = MatN::Zero();
    VecN b = VecN::Zero();
    std::vector<LineBlock<N>> lines;
};

template <int N>
ReducedSystem<N> linearize(const LineImageBundle& bundle, const std::vector<Points2d>& sets,
                           const std::vector<int>& idx, const Loss& loss, double mu)
{
    using VecN = Eigen::Matrix<double, N, 1>;
    using MatN = Eigen::Matrix<double, N, N>;
    const Model::Params params = bundle.intrinsics.params();
    ReducedSystem<N> sys;
    sys.k = static_cast<int>(idx.size());
    const int k = sys.k;
    CV_DbgAssert(k <= N);
    VecN diagCC = VecN::Zero();
    sys.lines.resize(sets.size());
    for (size_t i = 0; i < sets.size(); ++i)
    {
        const Eigen::Matrix3d& R = bundle.rotations[i];
        const Eigen::Vector3d n = R.col(2);
        LineBlock<N>& line = sys.lines[i];
        line.points.resize(sets[i].size());
        MatN Hcc = MatN::Zero();
        Eigen::Matrix<double, N, 2> Hcd = Eigen::Matrix<double, N, 2>::Zero();
        Eigen::Matrix2d Hdd = Eigen::Matrix2d::Zero();
        VecN gc = VecN::Zero();
        Eigen::Vector2d gd = Eigen::Vector2d::Zero();
        Eigen::Vector2d diagDD = Eigen::Vector2d::Zero();
        for (size_t j = 0; j < sets[i].size(); ++j)
        {
            const double phi = bundle.phi[i][j];
            const double c = std::cos(phi), s = std::sin(phi);
            Eigen::Vector2d pixel;
            Model::Mat23 dX;
            Model::Mat2P dP;
            Model::project(params, c * R.col(0) + s * R.col(1), pixel, &dX, &dP);
            const Eigen::Vector2d r = pixel - sets[i][j];
            const double w = loss.weight(r.norm());

            Eigen::Matrix<double, 2, N> Jc = Eigen::Matrix<double, 2, N>::Zero();
            for (int m = 0; m < k; ++m)
                Jc.col(m) = dP.col(idx[m]);
            // Rotating the plane by d about R e_x and R e_y moves the ray by n (d_x s - d_y c).
            const Eigen::Vector2d dn = dX * n;
            Eigen::Matrix2d Jd;
            Jd << s * dn, -c * dn;
            const Eigen::Vector2d Jp = dX * (-s * R.col(0) + c * R.col(1));

            Hcc += w * Jc.transpose() * Jc;
            Hcd += w * Jc.transpose() * Jd;
            Hdd += w * Jd.transpose() * Jd;
            gc += w * Jc.transpose() * r;
            gd += w * Jd.transpose() * r;

            PointBlock<N>& p = line.points[j];
            const double hpp = w * Jp.squaredNorm();
            p.hpp = std::max(hpp * (1 + mu), 1e-300);
            p.vc = w * Jc.transpose() * Jp;
            p.vd = w * Jd.transpose() * Jp;
            p.gp = w * Jp.dot(r);
            // Eliminate the latent angle.
            Hcc -= p.vc * p.vc.transpose() / p.hpp;
            Hcd -= p.vc * p.vd.transpose() / p.hpp;
            Hdd -= p.vd * p.vd.transpose() / p.hpp;
            gc -= p.vc * (p.gp / p.hpp);
            gd -= p.vd * (p.gp / p.hpp);
            diagCC += w * Jc.colwise().squaredNorm().transpose();
            diagDD += w * Jd.colwise().squaredNorm().transpose();
        }
        // Eliminate the line's angles.
        Hdd.diagonal() += mu * diagDD;
        line.HddInv = Hdd.inverse();
        line.Hcd = Hcd;
        line.gd = gd;
        line.S = Hcc - Hcd * line.HddInv * Hcd.transpose();
        line.b = gc - Hcd * (line.HddInv * gd);
        sys.S += line.S;
        sys.b += line.b;
    }
    sys.S.diagonal() += mu * diagCC;
    return sys;
}

/// Whether the parameters are a camera: f and the aspect ratio positive, xi not negative.
bool isCamera(const Model::Params& params)
{
    return params[Model::kF] > 0 && params[Model::kAspect] > 0 && params[Model::kXi] >= 0 &&
           params.allFinite();
}

/// Solves the reduced system and applies the step to a copy of the bundle.
template <int N>
LineImageBundle step(const LineImageBundle& bundle, const ReducedSystem<N>& sys,
                     const std::vector<int>& idx, bool& ok)
{
    const int k = sys.k;
    const Eigen::MatrixXd S = sys.S.topLeftCorner(k, k);
    const Eigen::VectorXd dc = -S.ldlt().solve(sys.b.head(k));
    ok = dc.allFinite();
    LineImageBundle next = bundle;
    if (!ok)
        return next;
    Model::Params params = bundle.intrinsics.params();
    for (int m = 0; m < k; ++m)
        params[idx[m]] += dc[m];
    next.intrinsics.setParams(params);
    ok = isCamera(params);

    Eigen::Matrix<double, N, 1> dcN = Eigen::Matrix<double, N, 1>::Zero();
    dcN.head(k) = dc;
    for (size_t i = 0; i < sys.lines.size(); ++i)
    {
        const LineBlock<N>& line = sys.lines[i];
        const Eigen::Vector2d dd = -line.HddInv * (line.gd + line.Hcd.transpose() * dcN);
        for (size_t j = 0; j < line.points.size(); ++j)
        {
            const PointBlock<N>& p = line.points[j];
            next.phi[i][j] -= (p.gp + p.vc.dot(dcN) + p.vd.dot(dd)) / p.hpp;
        }
        const Eigen::Vector3d axis = bundle.rotations[i] * Eigen::Vector3d(dd.x(), dd.y(), 0);
        const double angle = axis.norm();
        if (angle > 0)
            next.rotations[i] = Eigen::AngleAxisd(angle, axis / angle).toRotationMatrix() *
                                bundle.rotations[i];
    }
    return next;
}

/// The free parameters' reduced normal matrix (the Fisher information up to sigma^2).
template <int N>
Eigen::MatrixXd informationOf(const ReducedSystem<N>& sys)
{
    return sys.S.topLeftCorner(sys.k, sys.k);
}

/// A covariance of the free parameters in the layout of the 10 parameters, zero for the fixed.
Covariance scattered(const Eigen::MatrixXd& free, const std::vector<int>& idx)
{
    const int k = static_cast<int>(idx.size());
    Covariance cov = Covariance::Zero();
    for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b)
            cov(idx[a], idx[b]) = free(a, b);
    return cov;
}

/// sigma^2 S^-1 in the layout of the 10 parameters.
Covariance covarianceOf(const Eigen::MatrixXd& information, const std::vector<int>& idx,
                        double sigma2)
{
    return scattered(sigma2 * information.inverse(), idx);
}

/// The cluster-robust covariance of RefinementResult::lineCovariance, in the layout of the
/// 10 parameters.
template <int N>
Covariance lineCovarianceOf(const ReducedSystem<N>& sys, const std::vector<int>& idx)
{
    const int k = sys.k;
    const int n = static_cast<int>(sys.lines.size());
    Covariance cov = Covariance::Zero();
    if (n <= k)
    {
        cov.setConstant(std::numeric_limits<double>::quiet_NaN());
        return cov;
    }
    Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(k, k);
    for (const LineBlock<N>& line : sys.lines)
    {
        const Eigen::VectorXd bi = line.b.head(k);
        meat += bi * bi.transpose();
    }
    const Eigen::MatrixXd inv = informationOf(sys).inverse();
    const Eigen::MatrixXd sandwich = inv * meat * inv * (static_cast<double>(n) / (n - k));
    return scattered(sandwich, idx);
}

/// The Levenberg-Marquardt loop for N free parameters at most.
template <int N>
RefinementResult refineWith(LineImageBundle& bundle, const std::vector<Points2d>& sets,
                            const std::vector<int>& idx, const TermCriteria& criteria,
                            const Loss& loss)
{
    const int maxIterations = (criteria.type & TermCriteria::COUNT) ? criteria.maxCount : 100;
    const double epsilon = (criteria.type & TermCriteria::EPS) ? criteria.epsilon : 1e-12;

    RefinementResult result;
    double cost = totalCost(bundle, sets, loss);
    double mu = kInitialDamping;
    for (int it = 0; it < maxIterations && cost > 0; ++it)
    {
        bool ok = false;
        const LineImageBundle next = step<N>(bundle, linearize<N>(bundle, sets, idx, loss, mu), idx, ok);
        const double nextCost = ok ? totalCost(next, sets, loss) : std::numeric_limits<double>::infinity();
        if (nextCost < cost)
        {
            const double decrease = (cost - nextCost) / cost;
            const bool gaussNewton = mu <= kInitialDamping;
            bundle = next;
            cost = nextCost;
            mu = std::max(mu / 3, 1e-12);
            // A small decrease after a heavily damped step says little about convergence;
            // after a (nearly) Gauss-Newton one it means the minimum.
            if (decrease < epsilon && gaussNewton)
                break;
        }
        else
        {
            mu *= 4;
            if (mu > 1e12)
                break;  // no step lowers the cost: a minimum to working precision
        }
    }
    result.cost = cost;

    // Residual degrees of freedom: two per point, less one latent angle per point, two angles
    // per line and the free intrinsics.
    size_t points = 0;
    for (const Points2d& set : sets)
        points += set.size();
    const double dof = static_cast<double>(points) - 2.0 * sets.size() - idx.size();
    result.sigma = dof > 0 ? std::sqrt(cost / dof) : std::numeric_limits<double>::quiet_NaN();
    const ReducedSystem<N> last = linearize<N>(bundle, sets, idx, loss, 0);
    result.information = informationOf(last);
    result.covariance = covarianceOf(result.information, idx, result.sigma * result.sigma);
    result.lineCovariance = lineCovarianceOf(last, idx);
    return result;
}

/// The free parameters' reduced normal matrix at the bundle, undamped.
Eigen::MatrixXd informationAt(const LineImageBundle& bundle, const std::vector<Points2d>& sets,
                              const FreeIntrinsics& free, const Loss& loss)
{
    const std::vector<int> idx = free.indices();
    return free.extended() ? informationOf(linearize<10>(bundle, sets, idx, loss, 0))
                           : informationOf(linearize<5>(bundle, sets, idx, loss, 0));
}

/// The leave-one-out statistics of leaveOneOutCosts for N free parameters at most.
template <int N>
std::vector<double> leaveOneOutWith(const LineImageBundle& bundle, const std::vector<Points2d>& sets,
                                    const std::vector<int>& idx, const Loss& loss)
{
    const ReducedSystem<N> sys = linearize<N>(bundle, sets, idx, loss, 0);
    const int k = sys.k;
    const Model::Params params = bundle.intrinsics.params();
    std::vector<double> increase(sets.size());
    for (size_t i = 0; i < sets.size(); ++i)
    {
        double own = 0;
        for (size_t j = 0; j < sets[i].size(); ++j)
        {
            Eigen::Vector2d pixel;
            Model::project(params, rayOf(bundle.rotations[i], bundle.phi[i][j]), pixel);
            own += loss.cost((pixel - sets[i][j]).norm());
        }
        // Without line i the others' gradient is -b_i; one Gauss-Newton step on their system
        // S - S_i lowers their cost by b_i^T (S - S_i)^-1 b_i.
        const LineBlock<N>& line = sys.lines[i];
        const Eigen::MatrixXd others = (sys.S - line.S).topLeftCorner(k, k);
        const Eigen::VectorXd bi = line.b.head(k);
        increase[i] = own + bi.dot(others.ldlt().solve(bi));
    }
    return increase;
}

}  // namespace

LineImageBundle LineImageBundle::initialize(const std::vector<Points2d>& sets,
                                            const Intrinsics& intrinsics)
{
    LineImageBundle b;
    b.intrinsics = intrinsics;
    const Model::Params params = intrinsics.params();
    Intrinsics ideal = intrinsics;
    ideal.xi = 1;
    ideal.distortion.setZero();
    const Model::Params idealParams = ideal.params();
    for (const Points2d& set : sets)
    {
        const Eigen::Matrix3d R = rotationWithNormal(fitLineImage(set, intrinsics));
        std::vector<double> phi(set.size());
        for (size_t j = 0; j < set.size(); ++j)
        {
            Eigen::Vector3d X = Model::unproject(params, set[j]);
            // A start only: a pixel that a distorted guess does not back-project takes the
            // ideal camera's ray, which every pixel has.
            if (!X.allFinite())
                X = Model::unproject(idealParams, set[j]);
            phi[j] = std::atan2(X.dot(R.col(1)), X.dot(R.col(0)));
        }
        b.rotations.push_back(R);
        b.phi.push_back(std::move(phi));
    }
    return b;
}

std::vector<int> FreeIntrinsics::indices() const
{
    std::vector<int> idx = {Model::kF, Model::kCx, Model::kCy};
    if (aspect)
        idx.push_back(Model::kAspect);
    if (skew)
        idx.push_back(Model::kSkew);
    if (xi)
        idx.push_back(Model::kXi);
    if (radial)
    {
        idx.push_back(Model::kK1);
        idx.push_back(Model::kK2);
    }
    if (tangential)
    {
        idx.push_back(Model::kP1);
        idx.push_back(Model::kP2);
    }
    return idx;
}

FreeIntrinsics freeIntrinsicsOf(int flags)
{
    FreeIntrinsics free;
    free.aspect = !(flags & CALIB_FIX_ASPECT_RATIO);
    free.skew = !(flags & CALIB_FIX_SKEW);
    free.xi = (flags & CALIB_ESTIMATE_XI) != 0;
    free.radial = (flags & CALIB_RADIAL_DISTORTION) != 0;
    free.tangential = (flags & CALIB_TANGENTIAL_DISTORTION) != 0;
    return free;
}

RefinementResult refine(LineImageBundle& bundle, const std::vector<Points2d>& sets,
                        const FreeIntrinsics& free, const TermCriteria& criteria,
                        double huberThreshold)
{
    Loss loss;
    loss.threshold = huberThreshold;
    const std::vector<int> idx = free.indices();
    return free.extended() ? refineWith<10>(bundle, sets, idx, criteria, loss)
                           : refineWith<5>(bundle, sets, idx, criteria, loss);
}

std::vector<double> lineResidualRms(const LineImageBundle& bundle, const std::vector<Points2d>& sets)
{
    const Model::Params params = bundle.intrinsics.params();
    std::vector<double> rms(sets.size(), 0.0);
    for (size_t i = 0; i < sets.size(); ++i)
    {
        double sum2 = 0;
        for (size_t j = 0; j < sets[i].size(); ++j)
        {
            Eigen::Vector2d pixel;
            Model::project(params, rayOf(bundle.rotations[i], bundle.phi[i][j]), pixel);
            sum2 += (pixel - sets[i][j]).squaredNorm();
        }
        rms[i] = std::sqrt(sum2 / sets[i].size());
    }
    return rms;
}

std::vector<double> leaveOneOutCosts(const LineImageBundle& bundle, const std::vector<Points2d>& sets,
                                     const FreeIntrinsics& free, double huberThreshold)
{
    Loss loss;
    loss.threshold = huberThreshold;
    const std::vector<int> idx = free.indices();
    return free.extended() ? leaveOneOutWith<10>(bundle, sets, idx, loss)
                           : leaveOneOutWith<5>(bundle, sets, idx, loss);
}

Covariance cramerRaoBound(const std::vector<Points2d>& sets, const Intrinsics& intrinsics,
                          double sigma, const FreeIntrinsics& free, Eigen::MatrixXd* information)
{
    const LineImageBundle bundle = LineImageBundle::initialize(sets, intrinsics);
    const Eigen::MatrixXd fisher = informationAt(bundle, sets, free, Loss());
    if (information)
        *information = fisher;
    return covarianceOf(fisher, free.indices(), sigma * sigma);
}

std::string unresolvedCombination(const Eigen::MatrixXd& information, const FreeIntrinsics& free,
                                  double tolerance)
{
    const std::vector<int> idx = free.indices();
    const int k = static_cast<int>(idx.size());
    CV_Assert(information.rows() == k && information.cols() == k);
    const Eigen::VectorXd diagonal = information.diagonal();
    if (!information.allFinite() || !(diagonal.minCoeff() > 0))
    {
        // A parameter that no pixel depends on.
        std::string names;
        for (int a = 0; a < k; ++a)
            if (!(diagonal[a] > 0))
                names += (names.empty() ? "" : ", ") + std::string(kParameterNames[idx[a]]);
        return names.empty() ? std::string("all parameters") : names;
    }
    // Scaled to unit diagonal, the information's conditioning does not depend on the units.
    const Eigen::VectorXd scale = diagonal.cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd scaled = scale.asDiagonal() * information * scale.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
    const Eigen::VectorXd values = eigen.eigenvalues();  // increasing
    if (values[0] > tolerance * values[k - 1])
        return std::string();
    const Eigen::VectorXd v = eigen.eigenvectors().col(0).cwiseAbs();
    std::string names;
    for (int a = 0; a < k; ++a)
        if (v[a] >= 0.1 * v.maxCoeff())
            names += (names.empty() ? "" : ", ") + std::string(kParameterNames[idx[a]]);
    return names;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
