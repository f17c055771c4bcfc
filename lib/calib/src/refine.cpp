// The joint refinement: both cameras (intrinsics + distortion), the stereo extrinsics and
// every board pose in one sparse least-squares problem, board poses eliminated by Schur.
#include "refine.hpp"

#include <ceres/ceres.h>

#include <memory>

#include "model.hpp"

namespace spinstrike::calib::internal {
namespace {

template <int N>
struct LeftCost {
  LeftCost(const cv::Point3f& x, const cv::Point2f& uv) : x_{x.x, x.y, x.z}, uv_{uv.x, uv.y} {}
  template <typename T>
  bool operator()(const T* intr, const T* dist, const T* pose, T* residual) const {
    const T x[3] = {T(x_[0]), T(x_[1]), T(x_[2])};
    T p[3], uv[2];
    TransformPoint(pose, x, p);
    ProjectCam(intr, dist, N, p, uv);
    residual[0] = uv[0] - T(uv_[0]);
    residual[1] = uv[1] - T(uv_[1]);
    return true;
  }
  double x_[3], uv_[2];
};

template <int N>
struct RightCost {
  RightCost(const cv::Point3f& x, const cv::Point2f& uv) : x_{x.x, x.y, x.z}, uv_{uv.x, uv.y} {}
  template <typename T>
  bool operator()(const T* intr, const T* dist, const T* rig, const T* pose, T* residual) const {
    const T x[3] = {T(x_[0]), T(x_[1]), T(x_[2])};
    T p[3], q[3], uv[2];
    TransformPoint(pose, x, p);
    TransformPoint(rig, p, q);
    ProjectCam(intr, dist, N, q, uv);
    residual[0] = uv[0] - T(uv_[0]);
    residual[1] = uv[1] - T(uv_[1]);
    return true;
  }
  double x_[3], uv_[2];
};

template <int N>
void AddResiduals(ceres::Problem& problem, const std::vector<StereoView>& views, const std::vector<cv::Point3f>& object,
                  RigParams& params, ceres::LossFunction* loss) {
  for (size_t v = 0; v < views.size(); ++v) {
    double* pose = params.left_from_board[v].data();
    for (size_t k = 0; k < object.size(); ++k) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LeftCost<N>, 2, 4, N, 6>(
                                   new LeftCost<N>(object[k], views[v].left[k])),
                               loss, params.intr[0].data(), params.dist[0].data(), pose);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RightCost<N>, 2, 4, N, 6, 6>(
                                   new RightCost<N>(object[k], views[v].right[k])),
                               loss, params.intr[1].data(), params.dist[1].data(), params.right_from_left.data(), pose);
    }
  }
}

}  // namespace

RefineResult RefineRig(const std::vector<StereoView>& views, const std::vector<cv::Point3f>& object,
                       RigParams& params, const RefineSettings& settings, RigSigmas* sigmas) {
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::unique_ptr<ceres::LossFunction> loss;
  if (settings.loss == RobustLoss::kHuber) loss = std::make_unique<ceres::HuberLoss>(settings.robust_scale_px);
  if (settings.loss == RobustLoss::kCauchy) loss = std::make_unique<ceres::CauchyLoss>(settings.robust_scale_px);
  const size_t n = params.dist[0].size();
  if (n == 5) AddResiduals<5>(problem, views, object, params, loss.get());
  else AddResiduals<8>(problem, views, object, params, loss.get());

  double* shared[5] = {params.intr[0].data(), params.dist[0].data(), params.intr[1].data(), params.dist[1].data(),
                       params.right_from_left.data()};
  if (settings.fix_cameras)
    for (double* b : shared) problem.SetParameterBlockConstant(b);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_SCHUR;
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE))
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  else
    options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (auto& pose : params.left_from_board) ordering->AddElementToGroup(pose.data(), 0);
  for (double* b : shared) ordering->AddElementToGroup(b, 1);
  options.linear_solver_ordering = ordering;
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  // One thread: Ceres' multi-threaded Schur elimination adds into the reduced system in
  // thread order, so the same input gave results differing in the last bits from run to run
  // (and so, downstream, a different pipeline). Parallelism is across refits instead.
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  RefineResult result;
  result.cost = summary.final_cost;
  result.iterations = static_cast<int>(summary.iterations.size());
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.message = summary.BriefReport();
  result.linear_solver = std::string(ceres::LinearSolverTypeToString(summary.linear_solver_type_used)) + " (" +
                         ceres::SparseLinearAlgebraLibraryTypeToString(options.sparse_linear_algebra_library_type) + ")";
  if (!summary.IsSolutionUsable()) return result;

  if (settings.covariance && sigmas && !settings.fix_cameras) {
    ceres::Covariance::Options cov_options;
    cov_options.algorithm_type = ceres::SPARSE_QR;
    cov_options.num_threads = options.num_threads;
    std::vector<std::pair<const double*, const double*>> blocks;
    for (double* b : shared) blocks.emplace_back(b, b);
    auto covariance_ptr = std::make_unique<ceres::Covariance>(cov_options);
    if (!covariance_ptr->Compute(blocks, &problem)) {
      // Near-degenerate models (the rational one trades numerator against denominator)
      // defeat the sparse QR's rank test; the SVD still gives the (large) sd's.
      cov_options.algorithm_type = ceres::DENSE_SVD;
      cov_options.min_reciprocal_condition_number = 1e-14;
      cov_options.null_space_rank = -1;  // drop directions the data does not determine
      covariance_ptr = std::make_unique<ceres::Covariance>(cov_options);
      if (!covariance_ptr->Compute(blocks, &problem)) covariance_ptr.reset();
      sigmas->truncated = true;
    }
    const int n_residuals = summary.num_residuals_reduced;
    const int n_params = summary.num_effective_parameters_reduced;
    const double dof = std::max(1, n_residuals - n_params);
    const double variance = 2.0 * summary.final_cost / dof;
    if (covariance_ptr) {
      ceres::Covariance& covariance = *covariance_ptr;
      auto diag = [&](const double* b, int size, double* out) {
        std::vector<double> m(static_cast<size_t>(size * size));
        covariance.GetCovarianceBlock(b, b, m.data());
        for (int i = 0; i < size; ++i) out[i] = std::sqrt(std::max(0.0, m[static_cast<size_t>(i * size + i)] * variance));
      };
      for (int c = 0; c < 2; ++c) {
        diag(params.intr[c].data(), 4, sigmas->intr[c].data());
        sigmas->dist[c].assign(n, 0.0);
        diag(params.dist[c].data(), static_cast<int>(n), sigmas->dist[c].data());
      }
      diag(params.right_from_left.data(), 6, sigmas->right_from_left.data());
      sigmas->ok = true;
    }
  }
  return result;
}

void ViewResiduals(const StereoView& view, const std::vector<cv::Point3f>& object, const RigParams& params,
                   size_t view_index, std::vector<cv::Point2d>* left, std::vector<cv::Point2d>* right) {
  const int n = static_cast<int>(params.dist[0].size());
  const double* pose = params.left_from_board[view_index].data();
  for (size_t k = 0; k < object.size(); ++k) {
    const double x[3] = {object[k].x, object[k].y, object[k].z};
    double p[3], q[3], uv[2];
    TransformPoint(pose, x, p);
    ProjectCam(params.intr[0].data(), params.dist[0].data(), n, p, uv);
    if (left) left->emplace_back(uv[0] - view.left[k].x, uv[1] - view.left[k].y);
    TransformPoint(params.right_from_left.data(), p, q);
    ProjectCam(params.intr[1].data(), params.dist[1].data(), n, q, uv);
    if (right) right->emplace_back(uv[0] - view.right[k].x, uv[1] - view.right[k].y);
  }
}

}  // namespace spinstrike::calib::internal
