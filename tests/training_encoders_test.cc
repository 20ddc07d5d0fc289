// libdata's pose and fruxel encoders and the augmentations, against independent computations: a
// frame of box objects whose silhouettes are exact (tests/bop_fixture.h) and whose image codes
// each pixel's own coordinates (R = u, G = v), so a warped image says where its pixels came from.
#include <gtest/gtest.h>

#include <cmath>

#include "libdata/augment.h"
#include "libdata/fruxel_convert.h"
#include "libdata/fruxel_encoder.h"
#include "libdata/pose_encoder.h"
#include "tests/bop_fixture.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

using testing::BoxObject;
using testing::ErrorOf;

std::vector<BoxObject> Objects() {
  std::vector<BoxObject> o(2);
  o[0].cam_from_model = Rigid3(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix(), {-0.06, -0.01, 0.5});
  o[1].obj_id = 2;
  o[1].size = {0.03, 0.05, 0.04};
  o[1].cam_from_model = Rigid3(Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.3, -1, 1).normalized()).toRotationMatrix(), {0.07, 0.02, 0.6});
  return o;
}

// Exact projected extent of the box corners (the box a pose implies).
PixelBox CornerBox(const PinholeCamera& cam, const BoxObject& o) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& c : testing::BoxCorners(o.size)) {
    const Eigen::Vector2d p = cam.Project(o.cam_from_model * c);
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

BopFrame MakeFrame(const std::vector<BoxObject>& objs) {
  const PinholeCamera cam = testing::FixtureCamera();
  BopFrame f;
  f.width = cam.width;
  f.height = cam.height;
  f.K = cam.K();
  f.rgb = Image8(cam.width, cam.height, 3);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) f.rgb.at(x, y, 0) = x, f.rgb.at(x, y, 1) = y, f.rgb.at(x, y, 2) = 7;
  f.depth_mm = ImageF(cam.width, cam.height, 1, 500.f);
  for (size_t g = 0; g < objs.size(); ++g) {
    FrameObject o;
    o.obj_id = objs[g].obj_id;
    o.gt_id = static_cast<int>(g);
    o.cam_from_model = objs[g].cam_from_model;
    o.mask = o.mask_visib = testing::BoxSilhouette(cam, objs[g]);
    o.bbox_visib = MaskBox(o.mask_visib);
    o.bbox_obj = CornerBox(cam, objs[g]);
    o.visib_fract = 1;
    f.objects.push_back(o);
  }
  return f;
}

std::map<int, ObjectModel> Models(const std::vector<BoxObject>& objs) {
  std::map<int, ObjectModel> m;
  for (const BoxObject& o : objs)
    for (const auto& c : testing::BoxCorners(o.size)) m[o.obj_id].points.push_back(c.cast<float>());
  return m;
}

// Points well inside each box (corners pulled 40% towards the centre), model frame.
std::vector<Eigen::Vector3d> Inner(const BoxObject& o) {
  std::vector<Eigen::Vector3d> p;
  for (const auto& c : testing::BoxCorners(o.size)) p.push_back(0.6 * c);
  p.push_back(Eigen::Vector3d::Zero());
  return p;
}

Eigen::Vector2d ProjectK(const Eigen::Matrix3d& K, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = K * p;
  return {q.x() / q.z(), q.y() / q.z()};
}

Eigen::Matrix3d Mat3(const std::vector<float>& v, size_t n) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 9; ++r) m(r / 3, r % 3) = v[9 * n + r];
  return m;
}

Rigid3 Pose(const std::vector<float>& v, size_t n) {
  Rigid3 p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.rotation(r, c) = v[12 * n + 4 * r + c];
    p.translation(r) = v[12 * n + 4 * r + 3];
  }
  return p;
}

TEST(ImageWarp, FlipAndScaleAgainstIndexArithmetic) {
  Image8 im(5, 3, 1);
  for (size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<uint8_t>(10 * i);
  const Image8 f = WarpNearest(im, PixelMap{-1, 1, 4, 0}, 5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_EQ(f.at(x, y), im.at(4 - x, y));
  EXPECT_EQ(WarpBilinear(im, PixelMap{-1, 1, 4, 0}, 5, 3).data, f.data);
  // Twice the size, pixel centres aligned as cv::resize does: u' = 2u + 0.5.
  const Image8 b = WarpBilinear(im, PixelMap{2, 2, 0.5, 0.5}, 10, 6);
  // (3, 2) samples (1.25, 0.75): rows 0 and 1 at 12.5 and 62.5, 0.75 of the way: 50.
  EXPECT_EQ(b.at(3, 2), 50);
  EXPECT_EQ(b.at(3, 0), 13);  // (1.25, -0.25): the border row extends, 12.5 rounds away from 0
  EXPECT_EQ(WarpNearest(im, PixelMap{1, 1, 3, 0}, 5, 3).at(2, 1), 0);  // from u = -1: outside
}

TEST(PoseEncoder, CropKAgreesWithTheCropsPixelsAndMasks) {
  const auto objs = Objects();
  const BopFrame f = MakeFrame(objs);
  PoseEncoderOptions o;
  o.crop_size = 64;
  o.points = 5;
  Batch b;
  EncodePose(f, Models(objs), o, b);
  ASSERT_EQ(b.Find("rgb")->shape, (std::vector<size_t>{2, 64, 64, 3}));
  const auto& rgb = b.Get<uint8_t>("rgb");
  const auto& mask = b.Get<uint8_t>("mask_visib");
  const auto& K = b.Get<float>("K");
  const auto& pose = b.Get<float>("pose");
  const auto& box = b.Get<float>("box");
  for (size_t n = 0; n < 2; ++n) {
    // The crop map recomputed from the documented rule.
    const PixelBox vb = f.objects[n].bbox_visib;
    const double side = 1.5 * (std::max(vb[2], vb[3]) + 1), s = 64 / side;
    const Eigen::Matrix3d k = Mat3(K, n);
    const Rigid3 p = Pose(pose, n);
    EXPECT_LT((p.translation - objs[n].cam_from_model.translation).norm(), 1e-6);
    int inside = 0;
    for (const Eigen::Vector3d& x : Inner(objs[n])) {
      const Eigen::Vector2d uv = ProjectK(f.K, objs[n].cam_from_model * x), c = ProjectK(k, p * x);
      EXPECT_NEAR(c.x(), s * (uv.x() - (vb[0] + vb[2] / 2)) + 31.5, 1e-3);
      EXPECT_NEAR(c.y(), s * (uv.y() - (vb[1] + vb[3] / 2)) + 31.5, 1e-3);
      const int i = static_cast<int>(std::lround(c.x())), j = static_cast<int>(std::lround(c.y()));
      ASSERT_TRUE(i >= 0 && j >= 0 && i < 64 && j < 64);
      const size_t at = (n * 64 + j) * 64 + i;
      inside += mask[at];
      EXPECT_NEAR(rgb[3 * at], uv.x(), 0.5 / s + 0.51);  // the crop pixel came from that image point
      EXPECT_NEAR(rgb[3 * at + 1], uv.y(), 0.5 / s + 0.51);
      EXPECT_GE(c.x(), box[4 * n] - 1e-4);
      EXPECT_LE(c.x(), box[4 * n] + box[4 * n + 2] + 1e-4);
      EXPECT_GE(c.y(), box[4 * n + 1] - 1e-4);
      EXPECT_LE(c.y(), box[4 * n + 1] + box[4 * n + 3] + 1e-4);
    }
    EXPECT_EQ(inside, 9);
  }
  EXPECT_EQ(b.Get<int32_t>("obj_id"), (std::vector<int32_t>{1, 2}));
  EXPECT_EQ(b.Find("model_points")->shape, (std::vector<size_t>{2, 5, 3}));
  EXPECT_FLOAT_EQ(b.Get<float>("model_points")[3 * 4], static_cast<float>(testing::BoxCorners(objs[0].size)[8 * 4 / 5].x()));
  EXPECT_EQ(b.Find("keypoints_3d"), nullptr);  // the models have none
  // Depth crops (wide ones, reaching past the frame): 500 mm inside the frame, 0 outside.
  o.padding = 8;
  Batch wide;
  EncodePose(f, Models(objs), o, wide);
  const auto& depth = wide.Get<float>("depth");
  const auto& maps = wide.Get<float>("crop_from_image");
  int zeros = 0, full = 0;
  for (size_t n = 0; n < 2; ++n)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const double u = (i - maps[6 * n + 2]) / maps[6 * n], v = (j - maps[6 * n + 5]) / maps[6 * n + 4];
        const bool inside = u >= -0.5 && v >= -0.5 && u <= f.width - 0.5 && v <= f.height - 0.5;
        const bool edge = std::abs(u + 0.5) < 1e-3 || std::abs(v + 0.5) < 1e-3 || std::abs(u - f.width + 0.5) < 1e-3 ||
                          std::abs(v - f.height + 0.5) < 1e-3;
        const float d = depth[(n * 64 + j) * 64 + i];
        if (!edge) {
          EXPECT_EQ(d, inside ? 500.f : 0.f);
        }
        zeros += d == 0, full += d == 500.f;
      }
  EXPECT_GT(zeros, 100);
  EXPECT_GT(full, 100);
}

TEST(PoseEncoder, SkipsInvisibleObjectsAndNamesAMissingModel) {
  const auto objs = Objects();
  BopFrame f = MakeFrame(objs);
  std::fill(f.objects[0].mask_visib.data.begin(), f.objects[0].mask_visib.data.end(), 0);
  f.objects[0].bbox_visib = MaskBox(f.objects[0].mask_visib);
  Batch b;
  EncodePose(f, Models(objs), {}, b);
  EXPECT_EQ(b.Get<int32_t>("gt_id"), std::vector<int32_t>{1});
  auto models = Models(objs);
  models.erase(2);
  Batch c;
  EXPECT_NE(ErrorOf([&] { EncodePose(f, models, {}, c); }).find("no model for obj_id 2"), std::string::npos);
  PoseEncoderOptions bad;
  bad.crop_size = 0;
  EXPECT_NE(ErrorOf([&] { bad.Check(); }).find("crop size"), std::string::npos);
}

// Augmented frames: boxes contain the corners' projections, poses (mirrored under a flip)
// reproject model points onto the warped masks, and the pixels there came from those points.
TEST(Augment, FlippedAndZoomedFramesKeepTheirGeometry) {
  const auto objs = Objects();
  AugmentOptions o;
  o.flip = 0.5;
  o.scale_min = 0.8;
  o.scale_max = 1.3;
  o.shift = 0.08;
  int flips = 0;
  for (uint64_t seed = 0; seed < 24; ++seed) {
    BopFrame f = MakeFrame(objs);
    Random rng(seed);
    const AugmentDraw d = DrawAugment(o, f.width, f.height, rng);
    ApplyAugment(d, f);
    flips += f.mirrored;
    EXPECT_EQ(f.mirrored, d.flip);
    EXPECT_GT(f.K(0, 0), 0);
    const double mirror = f.mirrored ? -1 : 1;
    for (size_t g = 0; g < objs.size(); ++g) {
      const FrameObject& obj = f.objects[g];
      EXPECT_LT(RotationError(obj.cam_from_model.rotation), 1e-9);
      const PixelBox& bb = obj.bbox_obj;
      for (const auto& c : testing::BoxCorners(objs[g].size)) {
        const Eigen::Vector3d m(mirror * c.x(), c.y(), c.z());
        const Eigen::Vector2d p = ProjectK(f.K, obj.cam_from_model * m);
        EXPECT_GE(p.x(), bb[0] - 1e-6);
        EXPECT_LE(p.x(), bb[0] + bb[2] + 1e-6);
        EXPECT_GE(p.y(), bb[1] - 1e-6);
        EXPECT_LE(p.y(), bb[1] + bb[3] + 1e-6);
      }
      for (const Eigen::Vector3d& x : Inner(objs[g])) {
        const Eigen::Vector3d m(mirror * x.x(), x.y(), x.z());
        const Eigen::Vector2d p = ProjectK(f.K, obj.cam_from_model * m);
        const Eigen::Vector2d orig = ProjectK(testing::FixtureCamera().K(), objs[g].cam_from_model * x);
        const int i = static_cast<int>(std::lround(p.x())), j = static_cast<int>(std::lround(p.y()));
        if (i < 0 || j < 0 || i >= f.width || j >= f.height) continue;  // zoomed out of view
        EXPECT_EQ(obj.mask_visib.at(i, j), 1) << "seed " << seed << " object " << g;
        EXPECT_NEAR(f.rgb.at(i, j, 0), orig.x(), 0.5 / d.scale + 0.51) << "seed " << seed;
        EXPECT_NEAR(f.rgb.at(i, j, 1), orig.y(), 0.5 / d.scale + 0.51) << "seed " << seed;
        EXPECT_GE(p.x(), obj.bbox_visib[0] - 1);
        EXPECT_LE(p.x(), obj.bbox_visib[0] + obj.bbox_visib[2] + 1);
      }
    }
  }
  EXPECT_GT(flips, 4);
  EXPECT_LT(flips, 20);
}

TEST(Augment, DrawsAreSeededAndJitterIsThePlainFormula) {
  AugmentOptions o;
  o.brightness = 0.3;
  Random a(5), b(5);
  const AugmentDraw da = DrawAugment(o, 10, 10, a), db = DrawAugment(o, 10, 10, b);
  EXPECT_EQ(da.brightness, db.brightness);
  Random c(5);
  for (int i = 0; i < 7; ++i) c.NextU64();  // seven draws whatever the options
  EXPECT_EQ(a.NextU64(), c.NextU64());
  Image8 im(2, 1, 3);
  im.data = {100, 50, 10, 200, 0, 0};
  ColourJitter(im, 1.1, 1, 1);
  EXPECT_EQ(im.data, (std::vector<uint8_t>{110, 55, 11, 220, 0, 0}));
  ColourJitter(im, 1, 1, 0);  // no saturation: grey
  EXPECT_EQ(im.data[0], std::lround(0.299 * 110 + 0.587 * 55 + 0.114 * 11));
  EXPECT_EQ(im.data[0], im.data[2]);
  // Contrast, step by step as documented: v = g + c (v - g), g the image's mean grey.
  Image8 two(2, 1, 3);
  two.data = {200, 100, 0, 20, 40, 60};
  const double g = 0.5 * ((0.299 * 200 + 0.587 * 100) + (0.299 * 20 + 0.587 * 40 + 0.114 * 60));
  ColourJitter(two, 1, 0.5, 1);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(two.data[k], std::lround(g + 0.5 * (std::vector<int>{200, 100, 0, 20, 40, 60}[k] - g))) << k;
  o.scale_max = 0.5;
  EXPECT_NE(ErrorOf([&] { o.Check(); }).find("scale_max"), std::string::npos);
}

FruxelVolume SmallVolume(const BopFrame& f) {
  FruxelVolume v;
  v.grid.z_near = 0.4;
  v.grid.z_far = 0.8;
  v.grid.slices = 8;
  v.grid.downsample = 4;
  v.grid.camera = PinholeCamera::FromK(f.K, f.width, f.height);
  v.kind = FruxelLabels::kInstance;
  v.labels.assign(v.grid.cell_count(), 0);
  v.at(3, 5, 2) = 2;
  v.at(3, 5, 6) = 1;
  v.at(20, 1, 7) = 1;
  return v;
}

TEST(FruxelEncoder, OccupancyLabelsAndAFlipThatMirrorsTheCells) {
  BopFrame f = MakeFrame(Objects());
  f.fruxel = SmallVolume(f);
  Batch b;
  EncodeFruxel(f, {}, b);
  ASSERT_EQ(b.Find("fruxel")->shape, (std::vector<size_t>{18, 24, 8}));
  const auto& occ = b.Get<uint8_t>("fruxel");
  EXPECT_EQ(occ[(5 * 24 + 3) * 8 + 2], 1);
  EXPECT_EQ(std::count(occ.begin(), occ.end(), 1), 3);
  EXPECT_FLOAT_EQ(b.Get<float>("front_depth")[5 * 24 + 3], static_cast<float>(0.4 + 2.5 * 0.05));
  // fruxel_K's pixel (i, j) is column (i, j): its ray is the column centre's.
  const Eigen::Matrix3d fk = Mat3(b.Get<float>("fruxel_K"), 0);
  const Eigen::Vector2d c = ProjectK(fk, f.fruxel->grid.CellCentre(3, 5, 2));
  EXPECT_NEAR(c.x(), 3, 1e-4);
  EXPECT_NEAR(c.y(), 5, 1e-4);
  Batch l;
  FruxelEncoderOptions lo;
  lo.target = FruxelEncoderOptions::Target::kLabels;
  EncodeFruxel(f, lo, l);
  EXPECT_EQ(l.Get<uint16_t>("fruxel")[(5 * 24 + 3) * 8 + 2], 2);

  // A flip: the cell's centre in the new grid is the old centre mirrored (x -> -x).
  const Eigen::Vector3d before = f.fruxel->grid.CellCentre(3, 5, 2);
  AugmentDraw d;
  d.flip = true;
  ApplyAugment(d, f);
  EXPECT_EQ(f.fruxel->at(24 - 1 - 3, 5, 2), 2);
  EXPECT_EQ(f.fruxel->at(3, 5, 2), 0);
  const Eigen::Vector3d after = f.fruxel->grid.CellCentre(20, 5, 2);
  EXPECT_LT((after - Eigen::Vector3d(-before.x(), before.y(), before.z())).norm(), 1e-9);
  Batch fb;
  EXPECT_NO_THROW(EncodeFruxel(f, {}, fb));
  d.flip = false;
  d.scale = 1.2;
  EXPECT_NE(ErrorOf([&] { ApplyAugment(d, f); }).find("fruxel"), std::string::npos);
  BopFrame none = MakeFrame(Objects());
  EXPECT_NE(ErrorOf([&] { EncodeFruxel(none, {}, fb); }).find("no fruxel volume"), std::string::npos);
}

}  // namespace
}  // namespace gtforge
