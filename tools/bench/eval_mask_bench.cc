// gtforge bench eval-mask: on a BOP-test-sized random problem in memory, the IoU of mask pairs on
// RLE runs against the naive per-pixel loop over unpacked bitmaps (what bop_toolkit's
// pycoco_utils.compute_ious does with numpy) in the same run; the whole scoring (per-instance
// IoU, AP70, COCOeval, tools/pipelines/eval_mask.h) beside it; RLE encoding alone.
#include <cstdio>
#include <memory>
#include <random>

#include "libdata/mask_rle.h"
#include "libdata/parallel.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/pipelines/eval_mask.h"

namespace gtforge {

namespace {

struct EvalMaskBenchArgs {
  int images = 200, width = 640, height = 480, gts = 8, dets = 20, repeats = 5;
  int threads = DefaultThreadCount();
};

// Random elliptic objects (later ones occlude earlier ones), detections = shifted GTs and false
// positives, 4 objects, scores with ties.
MaskEvalInputs RandomInputs(const EvalMaskBenchArgs& a) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  MaskEvalInputs in;
  in.pred_format = "coco_rle";
  in.width = a.width;
  in.height = a.height;
  in.obj_ids = {1, 2, 3, 4};
  const size_t n = static_cast<size_t>(a.width) * a.height;
  auto ellipse = [&](std::vector<uint8_t>& m, std::vector<int>* owner, int label) {
    const double cx = u(rng) * a.width, cy = u(rng) * a.height, rx = 10 + u(rng) * 60, ry = 10 + u(rng) * 60;
    for (int y = std::max(0, static_cast<int>(cy - ry)); y < std::min(a.height, static_cast<int>(cy + ry) + 1); ++y)
      for (int x = std::max(0, static_cast<int>(cx - rx)); x < std::min(a.width, static_cast<int>(cx + rx) + 1); ++x)
        if ((x - cx) * (x - cx) / (rx * rx) + (y - cy) * (y - cy) / (ry * ry) <= 1) {
          if (owner) (*owner)[y * a.width + x] = label;
          else m[y * a.width + x] = 1;
        }
  };
  for (int i = 0; i < a.images; ++i) {
    MaskEvalImage im;
    im.im_id = i;
    std::vector<int> owner(n, -1);
    std::vector<uint8_t> unused;
    for (int g = 0; g < a.gts; ++g) ellipse(unused, &owner, g);
    std::vector<std::vector<uint8_t>> gt_bits(a.gts, std::vector<uint8_t>(n, 0));
    for (size_t p = 0; p < n; ++p)
      if (owner[p] >= 0) gt_bits[owner[p]][p] = 1;
    for (int g = 0; g < a.gts; ++g) {
      MaskEvalGt gt;
      gt.gt_id = g;
      gt.obj_id = 1 + g % 4;
      gt.target = true;
      gt.mask = RleFromRowMajor(gt_bits[g].data(), a.width, a.height);
      gt.area = RleArea(gt.mask);
      im.gts.push_back(std::move(gt));
    }
    for (int d = 0; d < a.dets; ++d) {
      std::vector<uint8_t> m(n, 0);
      int obj = 1 + static_cast<int>(rng() % 4);
      if (d < a.gts) {  // a GT shifted by a few pixels
        const int dx = static_cast<int>(rng() % 7) - 3, dy = static_cast<int>(rng() % 7) - 3;
        for (int y = 0; y < a.height; ++y)
          for (int x = 0; x < a.width; ++x) {
            const int sx = x - dx, sy = y - dy;
            m[y * a.width + x] = sx >= 0 && sy >= 0 && sx < a.width && sy < a.height && gt_bits[d][sy * a.width + sx];
          }
        obj = 1 + d % 4;
      } else {
        ellipse(m, nullptr, 0);
      }
      MaskEvalDetection det;
      det.obj_id = obj;
      det.score = 0.05 * (1 + rng() % 20);
      det.mask = RleFromRowMajor(m.data(), a.width, a.height);
      det.area = RleArea(det.mask);
      det.source = d;
      im.dets.push_back(std::move(det));
    }
    in.images.push_back(std::move(im));
  }
  return in;
}

// IoUs of every same-object pair of `im` on the RLEs.
void RleIous(const MaskEvalImage& im, double& sink) {
  for (const MaskEvalDetection& d : im.dets)
    for (const MaskEvalGt& g : im.gts)
      if (d.obj_id == g.obj_id) sink += RleIou(d.mask, d.area, g.mask, g.area);
}

// Seconds of the same IoUs by the per-pixel loop over bitmaps unpacked beforehand (not timed).
double NaiveIouSeconds(const MaskEvalImage& im, double& sink) {
  std::vector<std::vector<uint8_t>> gt_bits, det_bits;
  for (const MaskEvalGt& g : im.gts) gt_bits.push_back(RleToRowMajor(g.mask));
  for (const MaskEvalDetection& d : im.dets) det_bits.push_back(RleToRowMajor(d.mask));
  return SecondsOf([&] {
    for (size_t d = 0; d < im.dets.size(); ++d)
      for (size_t g = 0; g < im.gts.size(); ++g) {
        if (im.dets[d].obj_id != im.gts[g].obj_id) continue;
        const std::vector<uint8_t>&x = det_bits[d], &y = gt_bits[g];
        long long inter = 0, uni = 0;
        for (size_t p = 0; p < x.size(); ++p) {
          inter += x[p] & y[p];
          uni += x[p] | y[p];
        }
        sink += uni ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
      }
  });
}

int BenchEvalMask(const EvalMaskBenchArgs& a) {
  const MaskEvalInputs in = RandomInputs(a);
  long long pairs = 0;  // detection-GT pairs of one object in one image
  for (const MaskEvalImage& im : in.images)
    for (const MaskEvalDetection& d : im.dets)
      for (const MaskEvalGt& g : im.gts) pairs += d.obj_id == g.obj_id;
  std::printf("eval mask: %d images %dx%d, %d GT + %d detections each, 4 objects, %lld same-object pairs; medians of %d\n",
              a.images, a.width, a.height, a.gts, a.dets, pairs, a.repeats);
  std::printf("(one thread unless said; compare the ratios, measured in the same run)\n");
  double sink = 0;
  std::vector<double> rle_t, naive_t, score_t;
  for (int r = 0; r < a.repeats; ++r) {
    rle_t.push_back(SecondsOf([&] {
      for (const MaskEvalImage& im : in.images) RleIous(im, sink);
    }));
    double naive = 0;
    for (const MaskEvalImage& im : in.images) naive += NaiveIouSeconds(im, sink);
    naive_t.push_back(naive);
    score_t.push_back(SecondsOf([&] { sink += ScoreMaskEval(in).coco.ap; }));
  }
  const double rle_s = Median(rle_t), naive_s = Median(naive_t), score_s = Median(score_t);
  std::printf("  IoU of a mask pair: gtforge (RLE runs) %.0f pairs/s, naive per-pixel loop over bitmaps %.0f pairs/s: "
              "%.1fx\n", pairs / rle_s, pairs / naive_s, naive_s / rle_s);
  std::printf("  whole scoring (per-instance IoU + AP70 + COCOeval AP/AR): %.1f images/s (%.3f s; it computes each "
              "pair's IoU twice, %.3f s of per-pixel loops for the same pairs once)\n",
              a.images / score_s, score_s, naive_s);
  if (a.threads > 1) {
    const double score_j = MedianSeconds(a.repeats, [&] { sink += ScoreMaskEval(in, a.threads).coco.ap; });
    std::printf("  whole scoring on %d threads: %.1f images/s (%.3f s, %.2fx of 1 thread; same output)\n", a.threads,
                a.images / score_j, score_j, score_s / score_j);
  }
  std::vector<uint8_t> bits = RleToRowMajor(in.images[0].gts[0].mask);
  const int n = 200;
  const double enc_s = MedianSeconds(a.repeats, [&] {
    for (int k = 0; k < n; ++k) sink += RleFromRowMajor(bits.data(), a.width, a.height).counts.size();
  });
  std::printf("  RLE encoding of a %dx%d bitmap: %.0f masks/s\n", a.width, a.height, n / enc_s);
  return sink == 12345.678 ? 1 : 0;  // keeps the work observable
}

}  // namespace

void AddEvalMaskBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand(
      "eval-mask", "Mask IoU pairs/s and the whole eval mask scoring against per-pixel IoU loops, same run.");
  cmd->footer("Example:\n  gtforge bench eval-mask --images 200 --repeats 5");
  auto a = std::make_shared<EvalMaskBenchArgs>();
  cmd->add_option("--images", a->images, "random images (default 200)")->check(CLI::PositiveNumber);
  cmd->add_option("--width", a->width, "image width (default 640)")->check(CLI::Range(16, 8192));
  cmd->add_option("--height", a->height, "image height (default 480)")->check(CLI::Range(16, 8192));
  cmd->add_option("--gts", a->gts, "GT instances per image (default 8)")->check(CLI::Range(1, 100));
  cmd->add_option("--dets", a->dets, "detections per image (default 20)")->check(CLI::Range(1, 1000));
  cmd->add_option("--repeats", a->repeats, "timed repeats; medians (default 5)")->check(CLI::PositiveNumber);
  cmd->add_option("-j,--threads", a->threads, "threads of the threaded scoring run (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->callback([a, &exit_code] { exit_code = BenchEvalMask(*a); });
}

}  // namespace gtforge
