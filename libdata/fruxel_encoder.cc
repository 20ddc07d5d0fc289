#include "libdata/fruxel_encoder.h"

#include <stdexcept>
#include <string>

#include "libdata/fruxel_convert.h"

namespace gtforge {

namespace {

const char* LabelsOf(FruxelLabels l) {
  switch (l) {
    case FruxelLabels::kOccupancy: return "occupancy";
    case FruxelLabels::kInstance: return "instance";
    case FruxelLabels::kClass: return "class";
    case FruxelLabels::kFraction: return "fraction";
  }
  return "occupancy";
}

std::vector<float> Flat(const Eigen::Matrix3d& k) {
  std::vector<float> v(9);
  for (int r = 0; r < 9; ++r) v[r] = static_cast<float>(k(r / 3, r % 3));
  return v;
}

}  // namespace

void EncodeFruxel(const BopFrame& f, const FruxelEncoderOptions& o, Batch& batch) {
  if (!f.fruxel) throw std::invalid_argument("fruxel encoder: the frame has no fruxel volume");
  const FruxelVolume& v = *f.fruxel;
  const FruxelGrid& g = v.grid;
  if (g.camera.width != f.width || g.camera.height != f.height || (g.camera.K() - f.K).cwiseAbs().maxCoeff() > 1e-6)
    throw std::invalid_argument("fruxel encoder: the volume's grid is not aligned with the frame's image and K");
  if (f.rgb.empty() || f.rgb.channels != 3) throw std::invalid_argument("fruxel encoder: the frame has no RGB image");
  const size_t H = g.height(), W = g.width(), D = g.slices;
  batch.Add("image", {size_t(f.height), size_t(f.width), 3}, f.rgb.data);
  if (o.target == FruxelEncoderOptions::Target::kOccupancy) {
    const uint16_t on = v.kind == FruxelLabels::kFraction ? 128 : 1;
    std::vector<uint8_t> occ(v.labels.size());
    for (size_t c = 0; c < occ.size(); ++c) occ[c] = v.labels[c] >= on;
    batch.Add("fruxel", {H, W, D}, std::move(occ));
  } else {
    batch.Add("fruxel", {H, W, D}, v.labels);
  }
  batch.Add("front_depth", {H, W}, FruxelDepth(v).data);
  batch.Add("K", {3, 3}, Flat(f.K));
  batch.Add("fruxel_K", {3, 3}, Flat(g.ColumnCamera().K()));
  batch.Add("fruxel_range", {3}, std::vector<float>{float(g.z_near), float(g.z_far), float(g.slice_thickness())});
  batch.info.emplace_back("labels", LabelsOf(v.kind));
  batch.info.emplace_back("target", o.target == FruxelEncoderOptions::Target::kOccupancy ? "occupancy" : "labels");
  batch.info.emplace_back("mirrored", f.mirrored ? "1" : "0");
}

}  // namespace gtforge
