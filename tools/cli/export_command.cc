// gtforge export pvnet DATASET --scene S --obj-id N -o OUT: one object of a BOP scene in
// clean-pvnet's custom layout (tools/pipelines/pvnet_export.h).
#include <cstdio>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/pipelines/pvnet_export.h"

namespace gtforge {

void AddExportCommand(CLI::App& app, int& exit_code) {
  auto* exp = app.add_subcommand("export", "Convert a gtforge/BOP dataset to other training layouts.");
  exp->require_subcommand(1);
  auto* cmd = exp->add_subcommand(
      "pvnet", "One object of one BOP scene -> clean-pvnet's custom layout (model.ply, camera.txt, diameter.txt, "
               "rgb/{i}.jpg, mask/{i}.png, pose/pose{i}.npy; metres), plus fps.txt and corners.txt.");
  cmd->footer(
      "Images are numbered 0, 1, ... in im_id order over those where the object is annotated and visible\n"
      "(px_count_visib > 0); images where it is absent or invisible are skipped and counted. Images with several\n"
      "instances of the object are skipped (--several skip, the default: PVNet's layout has one instance per\n"
      "image) or export the instance with the most visible pixels (--several most-visible).\n"
      "fps.txt holds K FPS keypoints on the model vertices (PVNet init-centre), corners.txt the 8 bbox corners\n"
      "(clean-pvnet get_model_corners order), both in metres.\n"
      "Example:\n"
      "  gtforge export pvnet out/demo --split train_pbr --scene 0 --obj-id 1 -o out/pvnet_obj1\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args {
    PvnetExportOptions o;
    std::string several = "skip";
  };
  auto args = std::make_shared<Args>();
  args->o.threads = DefaultThreadCount();
  cmd->add_option("dataset", args->o.dataset, "BOP dataset folder")->required();
  cmd->add_option("--split", args->o.split, "split folder (default train_pbr)");
  cmd->add_option("--scene", args->o.scene_id, "scene_id")->required()->check(CLI::NonNegativeNumber);
  cmd->add_option("--obj-id", args->o.obj_id, "obj_id of the object to export")->required()->check(CLI::NonNegativeNumber);
  cmd->add_option("-o,--output", args->o.output, "output folder (created; absent, empty, or an export gtforge wrote with --overwrite)")->required();
  cmd->add_option("-k,--keypoints", args->o.keypoints, "FPS keypoints in fps.txt")->check(CLI::PositiveNumber);
  cmd->add_option("--jpeg-quality", args->o.jpeg_quality, "quality for PNG rgb re-encoded as JPEG")->check(CLI::Range(0, 100));
  cmd->add_option("-j,--threads", args->o.threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_option("--several", args->several, "images with several instances: skip or most-visible")
      ->check(CLI::IsMember({"skip", "most-visible"}));
  cmd->add_flag("--overwrite", args->o.overwrite, "replace an output folder gtforge wrote (never one holding other files)");
  cmd->callback([args, &exit_code] {
    args->o.most_visible_of_several = args->several == "most-visible";
    const PvnetExportOptions& o = args->o;
    const PvnetExportSummary r = RunPvnetExport(o);
    const PvnetExportPlan& plan = r.plan;
    const double diameter = r.diameter;
    std::printf("wrote %s: %zu image(s) 0..%zu of %d in scene %d (skipped: %d without obj %d, %d with several "
                "instances, %d not visible; %d with several, most visible exported); diameter %.6f m\n",
                o.output.string().c_str(), plan.frames.size(), plan.frames.size() - 1, plan.images, o.scene_id,
                plan.skipped_absent, o.obj_id, plan.skipped_several, plan.skipped_invisible, plan.picked_several, diameter);
    exit_code = 0;
  });
}

}  // namespace gtforge
