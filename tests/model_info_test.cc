#include "annotate/model_info.h"

#include <gtest/gtest.h>

#include <random>

namespace gtforge {
namespace {

double BruteForceDiameter(const std::vector<Eigen::Vector3f>& p) {
  double best = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) best = std::max(best, (p[i].cast<double>() - p[j].cast<double>()).norm());
  return best;
}

TEST(ModelInfo, BoxDiameterIsTheSpaceDiagonal) {
  const Eigen::Vector3f size(0.1f, 0.2f, 0.3f);
  TriangleMesh box = MakeBox(size);
  box.Translate(Eigen::Vector3f(1, -2, 0.5f));
  const ModelInfo info = ComputeModelInfo(box);
  EXPECT_NEAR(info.diameter, size.cast<double>().norm(), 1e-6);
  EXPECT_NEAR((info.size - size.cast<double>()).norm(), 0, 1e-6);
  EXPECT_NEAR((info.min - Eigen::Vector3d(0.95, -2.1, 0.35)).norm(), 0, 1e-6);
}

TEST(ModelInfo, SphereDiameterIsTwiceTheRadius) {
  const ModelInfo info = ComputeModelInfo(MakeUvSphere(0.25f, 32, 64));
  EXPECT_NEAR(info.diameter, 0.5, 1e-6);  // the poles are vertices
}

TEST(ModelInfo, HullDiameterEqualsBruteForce) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 1500; ++i) pts.emplace_back(g(rng), 0.5f * g(rng), 0.2f * g(rng));
    EXPECT_DOUBLE_EQ(Diameter(pts), BruteForceDiameter(pts));
  }
}

TEST(ModelInfo, DegenerateInputs) {
  const TriangleMesh plane = MakePlane(3, 4);  // coplanar
  EXPECT_NEAR(ComputeModelInfo(plane).diameter, 5.0, 1e-6);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Eigen::Vector3f> flat, line;
  for (int i = 0; i < 300; ++i) {
    flat.emplace_back(u(rng), u(rng), 0.25f);
    const float t = u(rng);
    line.emplace_back(t, 2 * t, -t);
  }
  EXPECT_DOUBLE_EQ(Diameter(flat), BruteForceDiameter(flat));
  EXPECT_DOUBLE_EQ(Diameter(line), BruteForceDiameter(line));
  EXPECT_EQ(Diameter({Eigen::Vector3f(1, 2, 3)}), 0.0);
  EXPECT_THROW(ComputeModelInfo(TriangleMesh()), std::invalid_argument);
}

TEST(ModelInfo, CentringComposesWithPoses) {
  TriangleMesh box = MakeBox(Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  box.Translate(Eigen::Vector3f(0.5f, -1, 2));
  EXPECT_TRUE(BoundingBoxCentre(box).isApprox(Eigen::Vector3f(0.5f, -1, 2)));
  const TriangleMesh centred = Centred(box);
  EXPECT_LT(BoundingBoxCentre(centred).norm(), 1e-6f);
  const Rigid3 model_from_centred = CentringOffset(box);
  const Rigid3 cam_from_model(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                              Eigen::Vector3d(0.1, 0.2, 1.5));
  const Rigid3 cam_from_centred = cam_from_model * model_from_centred;
  for (size_t i = 0; i < box.vertices.size(); ++i) {
    const Eigen::Vector3d a = cam_from_model * box.vertices[i].cast<double>();
    const Eigen::Vector3d b = cam_from_centred * centred.vertices[i].cast<double>();
    EXPECT_LT((a - b).norm(), 1e-6);
  }
  const ModelInfo info = ComputeModelInfo(centred);
  EXPECT_LT((info.min + info.size / 2).norm(), 1e-6);
}

}  // namespace
}  // namespace gtforge
