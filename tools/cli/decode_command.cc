// gtforge decode DATASET (--maps DIR | --from-gt) -o results.csv: keypoint maps -> voting -> PnP
// -> ICP with depth -> BOP19 results CSV (tools/pipelines/decode.h).
#include <algorithm>
#include <cstdio>
#include <vector>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/decode.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

struct DecodeArgs {
  std::string dataset, maps, output, show, keypoints, split = "train_pbr", decoder = "distance", pnp = "epnp";
  bool from_gt = false, no_icp = false, unweighted = false, overwrite = false, quiet = false;
  double noise_px = 0, outliers = 0;
  unsigned long long seed = 0;
  int threads = DefaultThreadCount(), min_pixels = 30;
  VotingOptions voting;
};

double Median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int RunDecodeCommand(const DecodeArgs& a) {
  DecodeOptions o;
  o.dataset = a.dataset;
  o.maps_dir = a.maps;
  o.output = a.output;
  o.show_dir = a.show;
  o.keypoints_path = a.keypoints;
  o.split = a.split;
  o.decoder = a.decoder;
  o.pnp = a.pnp;
  o.from_gt = a.from_gt;
  o.noise = {a.noise_px, a.outliers, a.seed};
  o.icp = !a.no_icp;
  o.weighted_pnp = !a.unweighted;
  o.voting = a.voting;
  o.voting.seed = a.seed;
  o.min_pixels = a.min_pixels;
  o.threads = a.threads;
  o.overwrite = a.overwrite;
  ProgressBar progress("decode", a.quiet);
  const DecodeSummary s = RunDecode(o, progress);
  std::vector<double> kp, te_pnp, te;
  int correct = 0, icp_used = 0;
  for (const DecodedInstance& r : s.instances) {
    if (!r.skipped.empty()) continue;
    kp.push_back(r.keypoint_error_px);
    te_pnp.push_back(r.te_pnp_mm);
    te.push_back(r.te_mm);
    correct += r.add < 0.1 * r.diameter;
    icp_used += r.icp_pairs > 0;
  }
  int skipped = 0;
  for (const auto& [reason, n] : s.skipped) skipped += n;
  std::printf("decoded %d of %zu instances (%d skipped), %s voting, %s + LM%s\n", s.decoded, s.instances.size(), skipped,
              a.decoder.c_str(), a.pnp.c_str(), o.icp ? " + ICP" : "");
  if (s.decoded > 0) {
    std::printf("median keypoint error %.3f px; median translation error %.2f mm after PnP, %.2f mm final "
                "(ICP on %d); ADD < 0.1 d: %.1f %%\n",
                Median(kp), Median(te_pnp), Median(te), icp_used, 100.0 * correct / s.decoded);
  }
  std::printf("wrote %s and %s%s%s\n", s.results.c_str(), s.diagnostics.c_str(), s.show.empty() ? "" : " and overlays in ",
              s.show.c_str());
  return 0;
}

}  // namespace

void AddDecodeCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "decode",
      "Keypoint maps -> 6D poses: distance voting (seed 002) or vector voting (PVNet), EPnP/SQPnP + LM, "
      "point-to-plane ICP with depth; writes a BOP19 results CSV for `gtforge eval pose`.");
  cmd->footer(
      "Maps (--maps DIR), one float32 npy per instance (docs/decode.md):\n"
      "  DIR/{scene_id:06d}/{im_id:06d}_{gt_id:06d}.npy, shape (H, W, 1 + N) for --decoder distance\n"
      "  (channel 0 the mask > 0.5, then the distance in px to each keypoint) or (H, W, 1 + 2N) for\n"
      "  --decoder vector (then du, dv of the unit vector to each keypoint); N = K FPS keypoints + the\n"
      "  centre, in models/keypoints.json order (`gtforge keypoints DATASET`; computed when absent).\n"
      "--from-gt builds the maps from the GT and mask_visib with seeded noise: --noise-px sigma\n"
      "  (distance + N(0, sigma^2); vectors towards the keypoint moved by N(0, sigma^2 I)) and\n"
      "  --outliers f (that share of values replaced by uniform garbage).\n"
      "Outputs: OUT (scene_id,im_id,obj_id,score,R,t,time; score = mean keypoint confidence, time = decode\n"
      "  seconds of the image) and OUT's stem + _diagnostics.csv (keypoint errors, inliers, PnP RMS, ICP\n"
      "  residuals, translation errors before/after ICP, ADD, skips with their reason).\n"
      "Examples:\n"
      "  gtforge decode out/demo --from-gt --noise-px 2 --outliers 0.2 -o est.csv --show show\n"
      "  gtforge decode out/demo --maps net_out --decoder vector -o est.csv\n"
      "  gtforge eval pose --dataset out/demo --split train_pbr --pred est.csv -o eval\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  auto a = std::make_shared<DecodeArgs>();
  cmd->add_option("dataset", a->dataset, "BOP dataset folder")->required();
  cmd->add_option("--maps", a->maps, "folder of per-instance npy maps (the network's output)");
  cmd->add_flag("--from-gt", a->from_gt, "build the maps from the ground truth (with --noise-px / --outliers)");
  cmd->add_option("-o,--output", a->output, "results CSV (BOP19)")->required();
  cmd->add_option("--split", a->split, "split folder (default train_pbr)");
  cmd->add_option("--decoder", a->decoder, "distance (seed 002) or vector (PVNet)")
      ->check(CLI::IsMember({"distance", "vector"}));
  cmd->add_option("--pnp", a->pnp, "epnp or sqpnp (then Levenberg-Marquardt)")->check(CLI::IsMember({"epnp", "sqpnp"}));
  cmd->add_option("--keypoints", a->keypoints, "keypoints.json (default DATASET/models/keypoints.json)");
  cmd->add_option("--noise-px", a->noise_px, "--from-gt: Gaussian noise sigma in px")->check(CLI::NonNegativeNumber);
  cmd->add_option("--outliers", a->outliers, "--from-gt: outlier share [0, 1]")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--seed", a->seed, "seed of the noise and of the voting");
  cmd->add_option("--pairs", a->voting.pairs, "pixel pairs per keypoint (vector voting: per RANSAC round)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--score-pixels", a->voting.score_pixels, "pixels scoring each hypothesis (0: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tolerance", a->voting.tolerance, "distance voting: relative agreement of an inlier")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--inlier-cos", a->voting.inlier_cos, "vector voting: inlier cosine threshold");
  cmd->add_option("--min-pixels", a->min_pixels, "skip instances with fewer mask pixels")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-icp", a->no_icp, "no ICP refinement with depth");
  cmd->add_flag("--unweighted-pnp", a->unweighted, "ignore the keypoint covariances in the PnP refinement");
  cmd->add_option("--show", a->show, "folder for PNG overlays (votes, keypoints, model at the decoded pose)");
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace outputs gtforge wrote");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a, &exit_code] { exit_code = RunDecodeCommand(*a); });
}

}  // namespace gtforge
