#include "tools/pipelines/validate_html.h"

#include <cstdio>

#include "formats/image_io.h"

namespace gtforge {

namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Img(const Image8& img, const std::string& alt) {
  if (img.empty()) return "<div class=none>" + Escape(alt) + ": not available</div>";
  const int scale = img.width < 320 ? 3 : img.width < 640 ? 2 : 1;
  return "<img alt=\"" + Escape(alt) + "\" width=" + std::to_string(img.width * scale) + " src=\"data:image/png;base64," +
         Base64(EncodePng(img, 6, alt)) + "\">";
}

const char* kStyle =
    "body{font:14px/1.4 system-ui,sans-serif;margin:24px;color:#222}"
    "h1{font-size:20px}h2{font-size:16px;margin-top:28px}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}"
    "th{background:#f3f3f3}.bad{background:#fde2e2}.warn{background:#fff5d6}.ok{background:#e6f6e6}"
    ".frame{display:flex;gap:12px;align-items:flex-start;margin:12px 0;flex-wrap:wrap}"
    "img{image-rendering:pixelated;border:1px solid #999}.none{width:200px;height:60px;border:1px dashed #aaa;"
    "padding:8px;color:#777}code{background:#f5f5f5}";

}  // namespace

std::string Base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = static_cast<unsigned char>(bytes[i]);
    const uint32_t b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const uint32_t b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[v & 63] : '=';
  }
  return out;
}

std::string ValidationReportHtml(const ValidationReport& r, const BopReportPictures& pictures) {
  std::string h = "<!DOCTYPE html><html><head><meta charset=utf-8><title>gtforge validate: " + Escape(r.path) +
                  "</title><style>" + kStyle + "</style></head><body>";
  const long long errors = r.sink.errors(), warnings = r.sink.warnings();
  h += "<h1>gtforge validate: <code>" + Escape(r.path) + "</code></h1><p>Kind <b>" + Escape(r.kind) + "</b> (" +
       Escape(r.detection) + "). " + std::to_string(r.frames_checked) + " of " + std::to_string(r.frames_total) +
       " " + Escape(r.unit) + "(s) checked. <b>" + (errors ? std::to_string(errors) + " problem(s)" : std::string("clean")) + "</b>, " +
       std::to_string(warnings) + " warning(s).</p>";
  if (!r.fixed_files.empty()) {
    h += "<p>--fix rewrote (old files kept as *.bak):";
    for (const std::string& f : r.fixed_files) h += " <code>" + Escape(f) + "</code>";
    h += "</p>";
  }
  h += "<h2>Summary</h2><table><tr><th>check</th><th>what</th><th>items</th><th>failures</th><th>warnings</th><th>worst "
       "case</th></tr>";
  for (const CheckInfo& c : ValidationChecks(r.kind)) {
    auto it = r.sink.tallies().find(c.name);
    const CheckTally t = it == r.sink.tallies().end() ? CheckTally() : it->second;
    const char* cls = t.failures ? "bad" : t.warnings ? "warn" : "ok";
    h += std::string("<tr class=") + cls + "><td>" + c.name + "</td><td>" + Escape(c.what) + "</td><td>" +
         std::to_string(t.items) + "</td><td>" + std::to_string(t.failures) + "</td><td>" + std::to_string(t.warnings) +
         "</td><td>" + Escape(t.worst_text) + "</td></tr>";
  }
  h += "</table>";
  if (!pictures.empty()) {
    h += "<h2>Worst frames</h2><p>Left: stored RGB, re-rendered silhouettes outlined in <b style=color:#0a0>green</b>, "
         "pixels where a stored mask and its re-render disagree tinted <b style=color:#c00>red</b>. Right: stored - rendered depth (red: stored farther, blue: "
         "nearer, saturated at 2x the tolerance; white: agreement).</p>";
    for (const BopFramePicture& p : pictures) {
      h += "<h3>" + Escape(p.split) + " scene " + std::to_string(p.scene_id) + " im " + std::to_string(p.im_id) + "</h3>";
      h += "<div class=frame>" + Img(p.pictures.overlay, "overlay") + Img(p.pictures.depth_difference, "depth difference") +
           "<ul>";
      for (const Finding& f : r.sink.findings())
        if (f.scene_id == p.scene_id && f.im_id == p.im_id && f.file.rfind(p.split + "/", 0) == 0)
          h += "<li><b>" + Escape(f.check) + "</b> " + Escape(FindingIds(f)) + ": " + Escape(f.message) + "</li>";
      h += "</ul></div>";
    }
  }
  if (!r.figures.empty()) {
    h += "<h2>Worst items</h2>";
    for (const ReportFigure& fig : r.figures) {
      h += "<h3>" + Escape(fig.title) + "</h3><p>" + Escape(fig.legend) + "</p><div class=frame>";
      for (const auto& [alt, img] : fig.images) h += Img(img, alt);
      h += "<ul>";
      for (const Finding& f : r.sink.findings())
        if (f.file == fig.file) h += "<li><b>" + Escape(f.check) + "</b>: " + Escape(f.message) + "</li>";
      h += "</ul></div>";
    }
  }
  h += "<h2>Findings</h2>";
  if (r.sink.findings().empty()) h += "<p>None.</p>";
  else {
    h += "<table><tr><th>check</th><th>severity</th><th>file</th><th>ids</th><th>message</th></tr>";
    for (const Finding& f : r.sink.findings())
      h += std::string("<tr class=") + (f.fixed ? "ok" : f.severity == Severity::kError ? "bad" : "warn") + "><td>" +
           Escape(f.check) + "</td><td>" + (f.fixed ? "fixed" : f.severity == Severity::kError ? "error" : "warning") +
           "</td><td><code>" + Escape(f.file) + "</code></td><td>" + Escape(FindingIds(f)) + "</td><td>" + Escape(f.message) +
           "</td></tr>";
    h += "</table>";
  }
  return h + "</body></html>\n";
}

}  // namespace gtforge
