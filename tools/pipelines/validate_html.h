// report.html of `gtforge validate`: one self-contained page (inline CSS, pictures as base64 PNG
// data URIs): the summary table, the worst frames (stored RGB with the re-rendered silhouettes
// outlined, depth difference) beside their findings, and every finding.
#pragma once

#include <string>

#include "tools/pipelines/validate_bop.h"
#include "tools/pipelines/validate_report.h"

namespace gtforge {

std::string ValidationReportHtml(const ValidationReport& report, const BopReportPictures& pictures);

// RFC 4648 base64 of `bytes`.
std::string Base64(const std::string& bytes);

}  // namespace gtforge
