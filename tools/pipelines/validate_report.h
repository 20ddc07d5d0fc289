// What `gtforge validate` found: findings (one per problem, with file, ids and numbers) and, per
// check, how many items were checked, how many failed and the worst case seen (also on a clean
// dataset: "min IoU 1.000"). Frames are checked in parallel, each into its own FindingSink, and
// merged in frame order, so the report does not depend on the thread count.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "libdata/image.h"

namespace gtforge {

enum class Severity { kError, kWarning };

struct Finding {
  std::string check;  // one of ValidationChecks(kind)
  Severity severity = Severity::kError;
  std::string file;   // relative to the dataset root
  int scene_id = -1, im_id = -1, gt_id = -1, obj_id = -1;  // -1 = not applicable
  std::string message;                                     // one line
  nlohmann::json numbers = nlohmann::json::object();       // the figures behind the message
  bool fixed = false;                                      // rewritten by --fix
};

Finding MakeFinding(const std::string& check, const std::string& file, const std::string& message,
                    Severity severity = Severity::kError);

// "scene 0 im 2 gt 1 (obj 3)": the ids of a finding that are set.
std::string FindingIds(const Finding& f);

struct CheckTally {
  long long items = 0, failures = 0, warnings = 0;
  double worst = 0;        // larger is worse; meaningful when worst_text is set
  std::string worst_text;  // e.g. "IoU 0.912 at scene 0 im 2 gt 1"
};

// The checks of a kind ("bop", "sixd", "scannet-votenet", ...) in table order, with one-line
// descriptions; unknown kinds get BOP's table.
struct CheckInfo {
  const char* name;
  const char* what;
};
const std::vector<CheckInfo>& ValidationChecks(const std::string& kind);

class FindingSink {
 public:
  void Items(const std::string& check, long long n = 1) { tallies_[check].items += n; }
  // Records a measured case; the largest `badness` per check is reported as its worst case.
  void Observe(const std::string& check, double badness, const std::string& text);
  void Add(Finding f);
  void Merge(FindingSink other);  // appends other's findings after this one's
  const std::vector<Finding>& findings() const { return findings_; }
  std::vector<Finding>& mutable_findings() { return findings_; }
  const std::map<std::string, CheckTally>& tallies() const { return tallies_; }
  long long errors() const;    // findings of severity kError not fixed
  long long warnings() const;

 private:
  std::vector<Finding> findings_;
  std::map<std::string, CheckTally> tallies_;
};

// A picture of report.html for the kinds other than BOP (BOP's worst frames are in
// validate_bop.h): a title, the images side by side with a legend, and the file whose findings
// are listed beside it.
struct ReportFigure {
  std::string title, file, legend;
  std::vector<std::pair<std::string, Image8>> images;  // (alt text, RGB image)
};

struct ValidationReport {
  std::string path;       // the dataset as given
  std::string kind;       // "bop", "sixd", "scannet-votenet", ... (ValidateKinds())
  std::string detection;  // why that kind: "camera.json, models/ and split folders with scene_gt.json"
  int frames_total = 0, frames_checked = 0;
  std::string unit = "frame";  // what frames_* count: "frame", "scene" (ScanNet exports), "volume" (fruxel)
  std::vector<std::string> splits;
  FindingSink sink;
  bool exact = false;          // exact mode (validate.h)
  std::string exact_because;   // why
  nlohmann::json settings = nlohmann::json::object();  // tolerances used
  std::vector<std::string> fixed_files;                // written by --fix (old kept as *.bak)
  std::vector<ReportFigure> figures;                   // report.html pictures of the other kinds
};

// report.json: {path, kind, detection, frames, settings, summary: [{check, items, failures,
// warnings, worst}], findings: [...]}.
nlohmann::json ReportJson(const ValidationReport& report);

// The terminal summary table: check, items, failures, worst case.
std::string SummaryTable(const ValidationReport& report);

}  // namespace gtforge
