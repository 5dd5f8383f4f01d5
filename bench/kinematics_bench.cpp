/// Micro-benchmarks of the kinematics stage: q → F (and x, ∇F, J_Fᵀ P) for 200 / 1000 / 10000 samples with
/// 4 influences each, affine and quadratic frames; and building the map (the precomputation).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "framesim/kinematics/linear_map.hpp"

namespace {

using namespace framesim;
using kinematics::FrameType;
using kinematics::MapOrder;

constexpr int FRAMES = 50;
constexpr int INFLUENCES = 4;

struct Setup {
  std::vector<Eigen::Vector3d> frames;
  std::vector<kinematics::PointInfluences> points;
};

/// `count` random samples in the unit cube, each influenced by 4 random frames with partition-of-unity weights.
Setup setup(int count) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Setup s;
  s.frames.resize(FRAMES);
  for (auto& c : s.frames)
    c = {u(rng), u(rng), u(rng)};
  std::vector<std::int32_t> ids(FRAMES);
  std::iota(ids.begin(), ids.end(), 0);
  s.points.resize(static_cast<std::size_t>(count));
  for (auto& p : s.points) {
    p.rest_position = {u(rng), u(rng), u(rng)};
    std::shuffle(ids.begin(), ids.end(), rng);
    for (int k = 0; k < INFLUENCES; ++k) {
      shape_functions::Influence inf;
      inf.frame = ids[static_cast<std::size_t>(k)];
      inf.weight = 1.0 / INFLUENCES;
      inf.gradient = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
      inf.hessian = Eigen::Matrix3d::Identity() * (u(rng) - 0.5);
      p.influences.push_back(inf);
    }
  }
  return s;
}

Eigen::VectorXd perturbed_rest(FrameType type, const Setup& s) {
  Eigen::VectorXd q = kinematics::rest_dofs(type, s.frames);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 0.01);
  for (Eigen::Index j = 0; j < q.size(); ++j)
    q[j] += n(rng);
  return q;
}

void set_counters(benchmark::State& state) {
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}

void deformation_gradients(benchmark::State& state, FrameType type) {
  const Setup s = setup(static_cast<int>(state.range(0)));
  const kinematics::LinearMap map(type, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT);
  const Eigen::VectorXd q = perturbed_rest(type, s);
  for (auto _ : state) {
    auto F = map.deformation_gradients(q);
    benchmark::DoNotOptimize(F.data());
  }
  set_counters(state);
}

void BM_affine_F(benchmark::State& state) {
  deformation_gradients(state, FrameType::AFFINE);
}
void BM_quadratic_F(benchmark::State& state) {
  deformation_gradients(state, FrameType::QUADRATIC);
}

void BM_affine_points(benchmark::State& state) {
  const Setup s = setup(static_cast<int>(state.range(0)));
  const kinematics::LinearMap map(FrameType::AFFINE, s.frames, s.points, MapOrder::POINT);
  const Eigen::VectorXd q = perturbed_rest(FrameType::AFFINE, s);
  for (auto _ : state) {
    auto x = map.points(q);
    benchmark::DoNotOptimize(x.data());
  }
  set_counters(state);
}

void BM_affine_grad_F(benchmark::State& state) {
  const Setup s = setup(static_cast<int>(state.range(0)));
  const kinematics::LinearMap map(FrameType::AFFINE, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
  const Eigen::VectorXd q = perturbed_rest(FrameType::AFFINE, s);
  for (auto _ : state) {
    auto dF = map.deformation_gradient_derivatives(q);
    benchmark::DoNotOptimize(dF.data());
  }
  set_counters(state);
}

/// J_Fᵀ P over all samples: the elastic force assembly's kinematic half.
void BM_affine_F_transpose(benchmark::State& state) {
  const Setup s = setup(static_cast<int>(state.range(0)));
  const kinematics::LinearMap map(FrameType::AFFINE, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT);
  const std::vector<Eigen::Matrix3d> P(map.point_count(), Eigen::Matrix3d::Identity());
  for (auto _ : state) {
    Eigen::VectorXd g = map.deformation_gradients_transpose_times(P);
    benchmark::DoNotOptimize(g.data());
  }
  set_counters(state);
}

void BM_affine_build_map(benchmark::State& state) {
  const Setup s = setup(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const kinematics::LinearMap map(FrameType::AFFINE, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT);
    benchmark::DoNotOptimize(&map);
  }
  set_counters(state);
}

void BM_affine_F_sparse_matrix(benchmark::State& state) {
  const Setup s = setup(static_cast<int>(state.range(0)));
  const kinematics::LinearMap map(FrameType::AFFINE, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT);
  for (auto _ : state) {
    auto J = map.deformation_gradient_matrix();
    benchmark::DoNotOptimize(J.valuePtr());
  }
  set_counters(state);
}

} // namespace

BENCHMARK(BM_affine_F)->Arg(200)->Arg(1000)->Arg(10000);
BENCHMARK(BM_quadratic_F)->Arg(200)->Arg(1000)->Arg(10000);
BENCHMARK(BM_affine_points)->Arg(200)->Arg(1000)->Arg(10000);
BENCHMARK(BM_affine_grad_F)->Arg(200)->Arg(1000)->Arg(10000);
BENCHMARK(BM_affine_F_transpose)->Arg(200)->Arg(1000)->Arg(10000);
BENCHMARK(BM_affine_build_map)->Arg(200)->Arg(1000)->Arg(10000);
BENCHMARK(BM_affine_F_sparse_matrix)->Arg(200)->Arg(1000)->Arg(10000);
BENCHMARK_MAIN();
