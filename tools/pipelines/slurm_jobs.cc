#include "tools/pipelines/slurm_jobs.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/output_folder.h"
#include "tools/pipelines/shards.h"
#include "tools/pipelines/usage_error.h"

extern char** environ;

namespace gtforge {

namespace fs = std::filesystem;

namespace {

std::string Checked(const std::string& what, const std::string& value) {
  if (value.find_first_of("\n\r") != std::string::npos)
    throw std::invalid_argument(what + ": a line break cannot go into an sbatch script");
  return value;
}

// The #SBATCH lines both jobs share.
std::string CommonDirectives(const SlurmRenderOptions& o) {
  std::string s;
  auto add = [&](const char* option, const std::string& value) {
    if (!value.empty()) s += std::string("#SBATCH --") + option + "=" + Checked(std::string("--") + option, value) + "\n";
  };
  add("partition", o.partition);
  add("time", o.time);
  add("mem", o.mem);
  add("account", o.account);
  for (const std::string& extra : o.extra_sbatch) {
    if (extra.empty() || extra[0] != '-')
      throw UsageError("--extra-sbatch: expected an sbatch option such as --qos=long, got \"" + extra + "\"");
    s += "#SBATCH " + Checked("--extra-sbatch", extra) + "\n";
  }
  return s;
}

std::string Header(const SlurmRenderOptions& o, const std::string& name, const std::string& log) {
  return "#!/bin/bash\n"
         "# Written by `gtforge slurm render`; submit with sbatch (see the README's \"On a cluster\").\n"
         "#SBATCH --job-name=" + Checked("--job-name", o.job_name + "-" + name) + "\n" +
         "#SBATCH --output=" + Checked("--script-dir", (o.script_dir / "logs" / log).string()) + "\n" +
         CommonDirectives(o);
}

}  // namespace

std::string ShellQuoted(const std::string& value) {
  std::string q = "'";
  for (char c : value) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string RenderArrayScript(const SlurmRenderOptions& o) {
  if (o.tasks < 1) throw UsageError("--tasks: expected at least 1");
  const std::string n = std::to_string(o.tasks);
  std::string array = "0-" + std::to_string(o.tasks - 1);
  if (o.max_running > 0) array += "%" + std::to_string(o.max_running);
  std::string s = Header(o, "render", "render-%A_%a.out");
  s += "#SBATCH --array=" + array + "\n";
  if (o.cpus_per_task > 0) s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  std::string render = "render " + ShellQuoted(o.spec.string()) + " -o \"$out\" --shard \"$task/" + n + "\"";
  if (o.layout != "bop") render += " --layout " + ShellQuoted(Checked("--layout", o.layout));
  if (o.rgb_format != "png") render += " --rgb-format " + ShellQuoted(Checked("--rgb-format", o.rgb_format));
  s += "set -euo pipefail\n"
       "out=" + ShellQuoted(o.output.string()) + "\n"
       "task=\"$SLURM_ARRAY_TASK_ID\"\n"
       "name=$(printf 'shard-%04d-of-%04d' \"$task\" " + n + ")\n"
       "# A shard that finished in an earlier try is kept; one that was cut short is continued.\n"
       "if [ -f \"$out/shards/$name/.gtforge-shard.json\" ]; then echo \"$name already finished\"; exit 0; fi\n"
       "resume=()\n"
       "if [ -d \"$out/shards/.$name.gtforge-partial\" ]; then resume=(--resume); fi\n"
       "srun " + ShellQuoted(o.gtforge.string()) + " " + render + " -q -j \"${SLURM_CPUS_PER_TASK:-1}\" \"${resume[@]}\"\n";
  return s;
}

std::string MergeJobScript(const SlurmRenderOptions& o) {
  return Header(o, "merge", "merge-%j.out") + "set -euo pipefail\n" + "srun " + ShellQuoted(o.gtforge.string()) +
         " merge " + ShellQuoted(o.output.string()) + " -q\n";
}

void WriteSlurmScripts(const SlurmRenderOptions& o) {
  const std::string render = RenderArrayScript(o), merge = MergeJobScript(o);
  StagedParts out(o.script_dir, {"render.sbatch", "merge.sbatch"}, o.overwrite);
  for (const auto& [name, text] : {std::pair{"render.sbatch", &render}, std::pair{"merge.sbatch", &merge}}) {
    WriteFileAtomic(out.path(name), *text);
    fs::permissions(out.path(name), fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  }
  out.Commit();
  fs::create_directories(o.script_dir / "logs");  // Slurm does not create its output folder
}

std::string Sbatch(const fs::path& script, const std::string& after_ok) {
  std::vector<std::string> args = {"sbatch", "--parsable"};
  if (!after_ok.empty()) args.push_back("--dependency=afterok:" + after_ok);
  args.push_back(script.string());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw std::runtime_error(std::string("sbatch: pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, "sbatch", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  std::string output;
  char buffer[4096];
  for (ssize_t got; (got = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) output.append(buffer, static_cast<size_t>(got));
  ::close(pipe_fds[0]);
  if (spawned != 0)
    throw std::runtime_error("sbatch: cannot run it (" + std::string(std::strerror(spawned)) +
                             "): is Slurm installed here? (--dry-run writes the scripts without submitting)");
  int status = 0;
  ::waitpid(pid, &status, 0);
  while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("sbatch " + script.string() + " failed: " + output);
  const std::string id = output.substr(output.rfind('\n') == std::string::npos ? 0 : output.rfind('\n') + 1);
  const std::string job = id.substr(0, id.find(';'));  // "123" or "123;cluster"
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch " + script.string() + ": expected a job id, got \"" + output + "\"");
  return job;
}

}  // namespace gtforge
