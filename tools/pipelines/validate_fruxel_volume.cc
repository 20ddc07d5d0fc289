// validate, fruxel: one volume against its grid, its frame's labels, masks and depth.
//
// Silhouette and front depth compare only columns whose image block, widened by one pixel, lies
// wholly inside or wholly outside the masks (so sampling conventions at outlines do not count):
// inside the union of `mask` (all annotated objects, occluded parts included) with its visible
// depth in [z_near, z_far) a column must be occupied; outside every mask it must be empty; and
// inside the union of `mask_visib` the frontmost occupied slice's centre must lie within one
// slice of the stored depth range of the block.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/npz.h"
#include "libdata/bop_checks.h"
#include "libdata/fruxel_convert.h"
#include "tools/pipelines/validate_fruxel.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

std::string Fmt(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[300];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// Union of the frame's masks of one folder ("mask" / "mask_visib"), 0/1, and the gt of each pixel
// (-1 none); nullopt when a mask is missing or unreadable.
std::optional<Image8> MaskUnion(const FruxelScene& s, int im, bool visib, int W, int H, ImageI* owner) {
  const DatasetPaths paths(fs::path(), DatasetLayout::kBop);
  Image8 u(W, H, 1, 0);
  if (owner) *owner = ImageI(W, H, 1, -1);
  for (size_t g = 0; g < s.gt.at(im).size(); ++g) {
    const fs::path p = visib ? paths.MaskVisibPath(s.dir, im, static_cast<int>(g)) : paths.MaskPath(s.dir, im, static_cast<int>(g));
    if (!fs::exists(p)) return std::nullopt;
    Image8 m;
    try {
      m = MaskToBinary(ReadPng8(p));
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (m.width != W || m.height != H || m.channels != 1) return std::nullopt;
    for (size_t i = 0; i < m.data.size(); ++i)
      if (m.data[i]) u.data[i] = 1, owner ? (owner->data[i] = static_cast<int>(g)) : 0;
  }
  return u;
}

struct Region {
  int all_in = 1, any_in = 0, owner = -2;  // owner: the one gt of mask_visib over the region (-1 mixed)
  double dmin = INFINITY, dmax = 0;
};

// Column colours of the report's map (legend in kMapLegend).
const uint8_t kAgreeEmpty[3] = {40, 40, 40}, kAgreeFull[3] = {60, 170, 60}, kLooseEmpty[3] = {90, 90, 90},
              kLooseFull[3] = {30, 100, 30}, kShouldFill[3] = {230, 30, 30}, kShouldEmpty[3] = {40, 90, 240},
              kLabelOff[3] = {230, 0, 230}, kDepthOff[3] = {250, 210, 0};
const char* kMapLegend =
    "Left: the volume's columns (scaled to the image): green occupied inside the masks, dark grey empty outside, dimmer "
    "where the column is not clear-cut; red empty inside the masks, blue occupied outside every mask, magenta front "
    "label not the visible GT's, yellow front slice more than one slice from the stored depth. Right: the stored RGB.";


}  // namespace

long long CheckFruxelVolume(const FruxelScene& s, const VolumeJob& job, FindingSink& sink, Image8* map) {
  const std::string file = (fs::path(s.rel) / job.file.lexically_relative(s.dir)).generic_string();
  FruxelGrid g = s.grid;
  const auto cam = s.cameras.find(job.im_id);
  if (cam == s.cameras.end()) return 0;  // ids
  g.camera = PinholeCamera::FromK(cam->second.K, s.image_width, s.image_height);
  NpyArray a;
  try {
    a = ReadNpyOrNpz(job.file, job.file.extension() == ".npz" ? "fruxel" : "");
  } catch (const std::exception& e) {
    sink.Items("dtype_shape");
    sink.Add(MakeFinding("dtype_shape", file, e.what()));
    return 0;
  }
  const auto labels = FruxelLabelsOf(a, file, {static_cast<size_t>(g.height()), static_cast<size_t>(g.width()),
                                       static_cast<size_t>(g.slices)}, s.dtype, sink);
  if (!labels) return 0;
  FruxelVolume v{g, FruxelLabels::kOccupancy, *labels};
  const std::vector<GtPose>& gt = s.gt.at(job.im_id);
  std::set<int> allowed;
  if (s.labels == "occupancy") allowed = {0, 1};
  if (s.labels == "instance") for (size_t k = 0; k <= gt.size(); ++k) allowed.insert(static_cast<int>(k));
  if (s.labels == "class") { allowed.insert(0); for (const GtPose& p : gt) allowed.insert(p.obj_id); }
  sink.Items("values");
  if (!allowed.empty()) {
    std::map<int, long long> bad;
    for (uint16_t l : v.labels) if (!allowed.count(l)) ++bad[l];
    if (!bad.empty()) {
      Finding f = MakeFinding("values", file, std::to_string(bad.begin()->second) + " cell(s) hold " +
                                                  std::to_string(bad.begin()->first) + ", not a " + s.labels + " label of this frame" +
                                                  (s.labels == "occupancy" ? " (expected 0/1)" : ""));
      f.im_id = job.im_id;
      sink.Add(std::move(f));
      return 0;
    }
  }
  // Masks and depth of the frame.
  const int W = s.image_width, H = s.image_height;
  ImageI owner;
  const std::optional<Image8> visib = MaskUnion(s, job.im_id, true, W, H, &owner);
  std::optional<Image8> full = MaskUnion(s, job.im_id, false, W, H, nullptr);
  if (!full) full = visib;
  if (!full) return 0;  // no masks: nothing to compare with (said by the BOP check)
  std::optional<Image16> depth;
  const fs::path depth_path = DatasetPaths(fs::path(), DatasetLayout::kBop).DepthPath(s.dir, job.im_id);
  try {
    if (fs::exists(depth_path)) depth = ReadPng16(depth_path);
    if (depth && (depth->width != W || depth->height != H)) depth.reset();
  } catch (const std::exception&) {
    depth.reset();
  }
  const ImageI front = FruxelFrontLabel(v);
  const ImageF front_depth = FruxelDepth(v);
  const int f = g.downsample;
  long long should_fill = 0, should_empty = 0, depth_off = 0, label_off = 0, compared = 0, depth_compared = 0;
  double worst_slices = 0;
  if (map) *map = Image8(W, H, 3, 0);
  auto paint = [&](int i, int j, const uint8_t* rgb) {
    if (!map) return;
    for (int y = f * j; y < f * j + f; ++y)
      for (int x = f * i; x < f * i + f; ++x)
        for (int c = 0; c < 3; ++c) map->at(x, y, c) = rgb[c];
  };
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      Region r;
      for (int y = std::max(0, f * j - 1); y <= std::min(H - 1, f * j + f); ++y)
        for (int x = std::max(0, f * i - 1); x <= std::min(W - 1, f * i + f); ++x) {
          const bool in = full->at(x, y) != 0;
          r.all_in &= in;
          r.any_in |= in;
          const int o = visib ? owner.at(x, y) : -1;
          r.owner = r.owner == -2 ? o : r.owner == o ? o : -1;
          if (depth) {
            const double d = depth->at(x, y) * cam->second.depth_scale / 1000.0;
            if (d > 0) r.dmin = std::min(r.dmin, d), r.dmax = std::max(r.dmax, d);
          }
        }
      const bool occupied = front.at(i, j) != 0;
      const bool in_range = depth ? r.dmin >= g.z_near && r.dmax < g.z_far : true;
      const bool clear = !r.any_in || (r.all_in && in_range);
      compared += clear;
      paint(i, j, occupied ? (clear ? kAgreeFull : kLooseFull) : (clear ? kAgreeEmpty : kLooseEmpty));
      if (!r.any_in && occupied) ++should_empty, paint(i, j, kShouldEmpty);
      if (r.all_in && in_range && r.owner >= 0 && !occupied) ++should_fill, paint(i, j, kShouldFill);
      if (!occupied || r.owner < 0) continue;
      if ((s.labels == "instance" && front.at(i, j) != r.owner + 1) ||
          (s.labels == "class" && front.at(i, j) != gt[static_cast<size_t>(r.owner)].obj_id))
        ++label_off, paint(i, j, kLabelOff);
      if (!depth || !in_range) continue;
      ++depth_compared;
      const double z = front_depth.at(i, j), s_z = g.slice_thickness();
      const double off = std::max({0.0, r.dmin - s_z - z, z - r.dmax - s_z}) / s_z;
      worst_slices = std::max(worst_slices, off);
      if (off > 0) ++depth_off, paint(i, j, kDepthOff);
    }
  sink.Items("silhouette");
  sink.Observe("silhouette", static_cast<double>(should_fill + should_empty + label_off),
               std::to_string(should_fill + should_empty + label_off) + " column(s) disagree at " + file);
  if (should_fill + should_empty + label_off > 0) {
    Finding fnd = MakeFinding("silhouette", file,
                              std::to_string(should_fill) + " column(s) empty inside the masks (depth within the grid), " +
                                  std::to_string(should_empty) + " occupied outside every mask" +
                                  (label_off ? ", " + std::to_string(label_off) + " whose front label is not the visible gt's" : "") +
                                  ", of " + std::to_string(compared) + " clear-cut columns");
    fnd.im_id = job.im_id;
    fnd.numbers = {{"empty_inside", should_fill}, {"occupied_outside", should_empty}, {"front_label_off", label_off},
                   {"compared_columns", compared}};
    sink.Add(std::move(fnd));
  }
  const long long disagree = should_fill + should_empty + label_off + depth_off;
  if (!depth) return disagree;
  sink.Items("front_depth");
  sink.Observe("front_depth", worst_slices, Fmt("%.2f slice(s) beyond the one-slice tolerance", worst_slices) + " at " + file);
  if (depth_off > 0) {
    Finding fnd = MakeFinding("front_depth", file,
                              std::to_string(depth_off) + " of " + std::to_string(depth_compared) +
                                  " column(s) have their frontmost occupied slice more than one slice (" +
                                  Fmt("%.4g m", g.slice_thickness()) + ") from the stored depth");
    fnd.im_id = job.im_id;
    fnd.numbers = {{"columns_off", depth_off}, {"compared_columns", depth_compared}};
    sink.Add(std::move(fnd));
  }
  return disagree;
}

ReportFigure FruxelVolumeFigure(const FruxelScene& s, const VolumeJob& job, Image8 map) {
  ReportFigure fig;
  fig.file = (fs::path(s.rel) / job.file.lexically_relative(s.dir)).generic_string();
  fig.title = fig.file;
  fig.legend = kMapLegend;
  fig.images.push_back({"fruxel columns", std::move(map)});
  for (const char* ext : {"png", "jpg"}) {
    const fs::path rgb = DatasetPaths(fs::path(), DatasetLayout::kBop).RgbPath(s.dir, job.im_id, ext);
    if (!fs::exists(rgb)) continue;
    try {
      fig.images.push_back({"stored RGB", ReadPng8(rgb)});
    } catch (const std::exception&) {
      // said by the BOP checks
    }
    break;
  }
  return fig;
}

}  // namespace gtforge
