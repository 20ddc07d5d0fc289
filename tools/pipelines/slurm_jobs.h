// `gtforge slurm render`: a sharded render (tools/pipelines/shards.h) as a Slurm job array of
// one task per shard, plus a merge job that starts when every task succeeded
// (--dependency=afterok), submitted with the cluster's own `sbatch`.
//
// Written to the script folder (default OUT.slurm beside OUT, output policy: StagedParts):
//   render.sbatch  #SBATCH --array=0-(N-1); task I runs `srun gtforge render SPEC -o OUT --shard I/N`,
//                  with --resume when an earlier try of that task left partial output, and exits 0
//                  at once when its shard is already finished, so re-submitting the script (or one
//                  task of it: sbatch --array=I) redoes only what is missing;
//   merge.sbatch   `srun gtforge merge OUT`;
//   logs/          Slurm's output files (render-{array job}_{task}.out, merge-{job}.out).
// Paths in the scripts are absolute: the gtforge binary, the spec and OUT must be visible at the
// same paths on the compute nodes (a shared filesystem, as clusters have).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gtforge {

struct SlurmRenderOptions {
  std::filesystem::path gtforge;     // the binary the tasks run
  std::filesystem::path spec, output, script_dir;
  int tasks = 1;
  std::string layout = "bop", rgb_format = "png";  // passed to every render task
  // #SBATCH settings, left to the cluster's defaults when empty / 0.
  std::string job_name = "gtforge", partition, time, mem, account;
  int cpus_per_task = 0;  // also the render threads of a task (1 when 0: Slurm's default allocation)
  int max_running = 0;    // at most this many tasks at once (--array=0-(N-1)%M)
  std::vector<std::string> extra_sbatch;  // further #SBATCH lines, each an sbatch option ("--qos=long")
  bool overwrite = false;                 // replace scripts an earlier call wrote
};

// The two scripts' text. Throws std::invalid_argument for a value that cannot go into a script
// (a line break, an extra option that does not start with '-').
std::string RenderArrayScript(const SlurmRenderOptions& options);
std::string MergeJobScript(const SlurmRenderOptions& options);

// Writes render.sbatch and merge.sbatch (executable) and logs/ into options.script_dir.
void WriteSlurmScripts(const SlurmRenderOptions& options);

// Runs `sbatch --parsable [--dependency=afterok:AFTER] SCRIPT` and returns the job id; throws
// std::runtime_error with sbatch's own message when it fails or is not installed.
std::string Sbatch(const std::filesystem::path& script, const std::string& after_ok = "");

// `value` in single quotes for a POSIX shell.
std::string ShellQuoted(const std::string& value);

}  // namespace gtforge
