#include "libdata/augment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gtforge {

void AugmentOptions::Check() const {
  auto in = [](double v, double lo, double hi, const char* name) {
    if (!(v >= lo && v <= hi))
      throw std::invalid_argument(std::string("augment: ") + name + " must be in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "], got " + std::to_string(v));
  };
  in(flip, 0, 1, "flip");
  in(scale_min, 0.1, 10, "scale_min");
  in(scale_max, scale_min, 10, "scale_max");
  in(shift, 0, 1, "shift");
  in(brightness, 0, 1, "brightness");
  in(contrast, 0, 1, "contrast");
  in(saturation, 0, 1, "saturation");
}

PixelMap AugmentDraw::Map(int width, int height) const {
  const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1);
  PixelMap m{scale, scale, cx - scale * cx + shift_x, cy - scale * cy + shift_y};
  if (flip) m = PixelMap{-1, 1, width - 1.0, 0}.After(m);
  return m;
}

AugmentDraw DrawAugment(const AugmentOptions& o, int width, int height, Random& rng) {
  AugmentDraw d;
  const double r[7] = {rng.Uniform(), rng.Uniform(), rng.Uniform(), rng.Uniform(),
                       rng.Uniform(), rng.Uniform(), rng.Uniform()};
  d.scale = o.scale_min + (o.scale_max - o.scale_min) * r[0];
  d.shift_x = o.shift * width * (2 * r[1] - 1);
  d.shift_y = o.shift * height * (2 * r[2] - 1);
  d.flip = r[3] < o.flip;
  d.brightness = 1 + o.brightness * (2 * r[4] - 1);
  d.contrast = 1 + o.contrast * (2 * r[5] - 1);
  d.saturation = 1 + o.saturation * (2 * r[6] - 1);
  return d;
}

void ColourJitter(Image8& rgb, double brightness, double contrast, double saturation) {
  if (brightness == 1 && contrast == 1 && saturation == 1) return;
  if (rgb.channels < 3) throw std::invalid_argument("colour jitter: expected an RGB image");
  const size_t n = static_cast<size_t>(rgb.width) * rgb.height;
  const int c = rgb.channels;
  uint8_t* d = rgb.data.data();
  // The three steps are linear: out_k = A v_k + B grey(v) + C with A = s c b, B = (1 - s) c b,
  // C = (1 - c) mean, mean = b * mean grey(v) (the mean grey after the brightness step).
  double grey_sum = 0;
  for (size_t p = 0; p < n; ++p) grey_sum += 0.299 * d[p * c] + 0.587 * d[p * c + 1] + 0.114 * d[p * c + 2];
  const double mean = n ? brightness * grey_sum / n : 0;
  const float A = static_cast<float>(saturation * contrast * brightness),
              B = static_cast<float>((1 - saturation) * contrast * brightness), C = static_cast<float>((1 - contrast) * mean);
  for (size_t p = 0; p < n; ++p) {
    uint8_t* q = d + p * c;
    const float y = B * (0.299f * q[0] + 0.587f * q[1] + 0.114f * q[2]) + C;
    for (int k = 0; k < 3; ++k) q[k] = static_cast<uint8_t>(std::clamp(A * q[k] + y, 0.f, 255.f) + 0.5f);
  }
}

void ApplyAugment(const AugmentDraw& d, BopFrame& f) {
  const int w = f.width, h = f.height;
  const PixelMap m = d.Map(w, h);
  const bool identity = m.sx == 1 && m.sy == 1 && m.tx == 0 && m.ty == 0;
  if (!identity) {
    if (f.fruxel && (d.scale != 1 || d.shift_x != 0 || d.shift_y != 0))
      throw std::invalid_argument("augment: a zoom or shift would resample the fruxel volume's columns; "
                                  "only flips and colour jitter keep fruxel targets exact");
    if (!f.rgb.empty()) f.rgb = WarpBilinear(f.rgb, m, w, h);
    if (!f.depth_mm.empty()) f.depth_mm = WarpNearest(f.depth_mm, m, w, h);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    if (d.flip) D(0, 0) = -1;
    f.K = m.Matrix() * f.K * D;
    for (FrameObject& o : f.objects) {
      if (!o.mask.empty()) o.mask = WarpNearest(o.mask, m, w, h);
      o.bbox_obj = m.Apply(o.bbox_obj);
      if (!o.mask_visib.empty()) {
        o.mask_visib = WarpNearest(o.mask_visib, m, w, h);
        o.bbox_visib = MaskBox(o.mask_visib);
      } else {
        o.bbox_visib = ClipBox(m.Apply(o.bbox_visib), w, h);
      }
      if (d.flip) o.cam_from_model = Rigid3(D * o.cam_from_model.rotation * D, D * o.cam_from_model.translation);
    }
    if (f.fruxel && d.flip) {
      FruxelVolume& v = *f.fruxel;
      const int W = v.grid.width(), H = v.grid.height(), D_slices = v.grid.slices;
      for (int j = 0; j < H; ++j)
        for (int i = 0; i < W / 2; ++i)
          for (int k = 0; k < D_slices; ++k) std::swap(v.at(i, j, k), v.at(W - 1 - i, j, k));
      v.grid.camera = PinholeCamera::FromK(f.K, w, h);
    }
    if (d.flip) f.mirrored = !f.mirrored;
  }
  if (!f.rgb.empty()) ColourJitter(f.rgb, d.brightness, d.contrast, d.saturation);
}

}  // namespace gtforge
