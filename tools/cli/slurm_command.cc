// gtforge slurm render SPEC -o OUT --tasks N: the sharded render as a Slurm job array plus a
// dependent merge job (tools/pipelines/slurm_jobs.h), submitted with sbatch.
#include <unistd.h>

#include <cstdio>

#include "formats/scene_spec_json.h"
#include "tools/cli/cli.h"
#include "tools/pipelines/shards.h"
#include "tools/pipelines/slurm_jobs.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

fs::path ThisBinary() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot tell where the gtforge binary is (/proc/self/exe); pass --gtforge PATH");
  return self;
}

fs::path Absolute(const std::string& p) {
  fs::path a = fs::absolute(p).lexically_normal();
  while (a.has_relative_path() && a.filename().empty()) a = a.parent_path();  // "out/big/" -> "out/big"
  return a;
}

}  // namespace

void AddSlurmCommand(CLI::App& app, int& exit_code) {
  auto* slurm = app.add_subcommand("slurm", "Run long jobs on a Slurm cluster (job arrays of shards, then a merge job).");
  slurm->require_subcommand(1);
  auto* cmd = slurm->add_subcommand(
      "render",
      "Render a scene spec as a Slurm job array: task I of N runs `gtforge render SPEC -o OUT --shard I/N`, and a "
      "merge job (--dependency=afterok on the array) runs `gtforge merge OUT` once every task succeeded. OUT then "
      "holds the dataset the unsharded `gtforge render SPEC -o OUT` writes, byte for byte.");
  cmd->footer(
      "Writes into the script folder (default OUT.slurm beside OUT): render.sbatch (the array), merge.sbatch and\n"
      "logs/ (Slurm's output, render-JOB_TASK.out, merge-JOB.out); then submits both with sbatch and prints the job\n"
      "ids and how to follow them. The scripts hold absolute paths: the gtforge binary, the spec and OUT must be\n"
      "on a filesystem the compute nodes share. A task skips a shard that is already finished and continues one that\n"
      "was cut short (--resume), so after a failure: `sbatch --array=I OUT.slurm/render.sbatch` (or the whole\n"
      "script again), then `sbatch OUT.slurm/merge.sbatch`; a merge job whose dependency failed waits forever\n"
      "(DependencyNeverSatisfied): scancel it.\n"
      "Examples:\n"
      "  gtforge slurm render samples/scene.json -o /shared/big --tasks 64 --partition cpu --time 2:00:00 \\\n"
      "      --cpus-per-task 8 --mem 16G\n"
      "  gtforge slurm render samples/scene.json -o /shared/big --tasks 64 --dry-run   # write the scripts only\n"
      "Exit codes: 0 ok, 1 bad input or sbatch failed, 2 usage error.");
  struct Args {
    std::string spec, output, script_dir, gtforge, layout = "bop", rgb_format = "png";
    SlurmRenderOptions o;
    bool dry_run = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("spec", a->spec, "scene spec JSON (as for gtforge render)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "dataset folder (the shards go to OUT/shards/ until the merge)")->required();
  cmd->add_option("--tasks", a->o.tasks, "number of array tasks N (shards), at most the spec's scene count")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--layout", a->layout, "bop or sixd (as for gtforge render)")->check(CLI::IsMember({"bop", "sixd"}));
  cmd->add_option("--rgb-format", a->rgb_format, "png or jpg (as for gtforge render)")->check(CLI::IsMember({"png", "jpg"}));
  cmd->add_option("--partition", a->o.partition, "#SBATCH --partition (default: the cluster's)");
  cmd->add_option("--time", a->o.time, "#SBATCH --time per task, e.g. 2:00:00 (default: the partition's)");
  cmd->add_option("--cpus-per-task", a->o.cpus_per_task, "#SBATCH --cpus-per-task; also each task's render threads (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mem", a->o.mem, "#SBATCH --mem per task, e.g. 8G (default: the partition's)");
  cmd->add_option("--account", a->o.account, "#SBATCH --account to charge");
  cmd->add_option("--max-running", a->o.max_running, "at most this many tasks at once (--array=0-(N-1)%M)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--job-name", a->o.job_name, "job name prefix (jobs NAME-render, NAME-merge)");
  cmd->add_option("--extra-sbatch", a->o.extra_sbatch,
                  "a further #SBATCH option for both jobs, e.g. --extra-sbatch=--qos=long (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--script-dir", a->script_dir, "where the scripts and logs go (default: OUT.slurm beside OUT)");
  cmd->add_option("--gtforge", a->gtforge, "the gtforge binary the tasks run (default: this one)");
  cmd->add_flag("--overwrite", a->o.overwrite, "replace the scripts an earlier call wrote");
  cmd->add_flag("--dry-run", a->dry_run, "write the scripts and print the sbatch commands, submit nothing");
  cmd->callback([a, &exit_code] {
    SlurmRenderOptions& o = a->o;
    o.spec = Absolute(a->spec);
    o.output = Absolute(a->output);
    o.script_dir = a->script_dir.empty() ? fs::path(o.output.string() + ".slurm") : Absolute(a->script_dir);
    o.gtforge = a->gtforge.empty() ? ThisBinary() : Absolute(a->gtforge);
    o.layout = a->layout;
    o.rgb_format = a->rgb_format;
    if (!fs::is_regular_file(o.gtforge) || ::access(o.gtforge.c_str(), X_OK) != 0)
      throw UsageError("--gtforge: " + o.gtforge.string() + " is not an executable file");
    const SceneSpec spec = ParseSceneSpec(o.spec.string());  // checked now, not in N tasks later
    if (o.tasks > spec.num_scenes)
      throw UsageError("--tasks " + std::to_string(o.tasks) + ": the spec has " + std::to_string(spec.num_scenes) +
                       " scene(s), so at most that many tasks have work (a task renders whole scenes)");
    CheckShardRoot(o.output);
    try {
      WriteSlurmScripts(o);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    const fs::path render = o.script_dir / "render.sbatch", merge = o.script_dir / "merge.sbatch";
    std::printf("wrote %s (%d tasks) and %s\n", render.c_str(), o.tasks, merge.c_str());
    if (a->dry_run) {
      std::printf("dry run, nothing submitted; to submit:\n  id=$(sbatch --parsable %s)\n"
                  "  sbatch --dependency=afterok:$id %s\n",
                  ShellQuoted(render.string()).c_str(), ShellQuoted(merge.string()).c_str());
      exit_code = 0;
      return;
    }
    const std::string render_job = Sbatch(render);
    const std::string merge_job = Sbatch(merge, render_job);
    std::printf("submitted render array job %s (tasks 0-%d) and merge job %s (starts when all tasks succeeded)\n"
                "follow:  squeue -j %s,%s\n"
                "         sacct -j %s,%s --format=JobID,JobName,State,Elapsed,ExitCode\n"
                "logs:    %s/logs/\n"
                "result:  %s (the shards stay in %s/shards until the merge)\n",
                render_job.c_str(), o.tasks - 1, merge_job.c_str(), render_job.c_str(), merge_job.c_str(),
                render_job.c_str(), merge_job.c_str(), o.script_dir.c_str(), o.output.c_str(), o.output.c_str());
    exit_code = 0;
  });
}

}  // namespace gtforge
