#include "formats/aruco_io.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/json_reader.h"

namespace gtforge {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kMmPerM = 1000.0;

json BoardJson(const ArucoBoardSpec& b) {
  json j;
  j["dictionary"] = b.dictionary;
  j["markers_x"] = b.markers_x;
  j["markers_y"] = b.markers_y;
  j["marker_length_mm"] = b.marker_length * kMmPerM;
  j["marker_separation_mm"] = b.marker_separation * kMmPerM;
  j["first_id"] = b.first_id;
  return j;
}

ArucoBoardSpec BoardFromJson(const JsonRef& j) {
  j.ExpectKeys({"dictionary", "markers_x", "markers_y", "marker_length_mm", "marker_separation_mm", "first_id",
                "print"});
  ArucoBoardSpec b;
  b.dictionary = j["dictionary"].String();
  b.markers_x = j["markers_x"].Int();
  b.markers_y = j["markers_y"].Int();
  b.marker_length = j["marker_length_mm"].Number() / kMmPerM;
  b.marker_separation = j["marker_separation_mm"].Number() / kMmPerM;
  if (auto f = j.Find("first_id")) b.first_id = f->Int();
  try {
    b.Check();
  } catch (const std::invalid_argument& e) {
    j.Fail(e.what());
  }
  return b;
}

json CameraJson(const CaptureCamera& c) {
  const Eigen::Matrix3d k = c.pinhole.K();
  json j;
  j["K"] = Mat3Json(k);
  j["width"] = c.pinhole.width;
  j["height"] = c.pinhole.height;
  j["dist"] = c.distortion;
  return j;
}

CaptureCamera CameraFromJson(const JsonRef& j, double* depth_scale) {
  CaptureCamera c;
  if (j.Find("K")) {
    j.ExpectKeys({"K", "width", "height", "dist", "calibration"});  // calibration: informational
    const Eigen::Matrix3d k = ReadMat3(j["K"]);
    c.pinhole = PinholeCamera::FromK(k, j["width"].Int(), j["height"].Int());
    if (k(0, 1) != 0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1)
      j["K"].Fail("expected [fx, 0, cx, 0, fy, cy, 0, 0, 1] (no skew)");
    if (auto d = j.Find("dist")) {
      const size_t n = d->ArraySize();
      if (n != 0 && n != 4 && n != 5 && n != 8) d->Fail("expected 0, 4, 5 or 8 distortion coefficients, got " + std::to_string(n));
      c.distortion = d->Numbers(n);
      bool any = false;
      for (double v : c.distortion) any = any || v != 0;
      if (!any) c.distortion.clear();
    }
  } else if (j.Find("fx")) {
    const BopCamera bop = ReadCameraFields(j);
    c.pinhole = bop.camera;
    if (depth_scale) *depth_scale = bop.depth_scale;
  } else {
    j.Fail("expected a camera: BOP camera.json fields (fx, fy, cx, cy, width, height) or {\"K\": [9 numbers], "
           "\"width\", \"height\", \"dist\"}");
  }
  try {
    c.pinhole.Check();
  } catch (const std::invalid_argument& e) {
    j.Fail(e.what());
  }
  return c;
}

Rigid3 ReadPose(const JsonRef& parent, const std::string& r_key, const std::string& t_key) {
  Rigid3 pose(ReadMat3(parent[r_key]), ReadVec3(parent[t_key], 1.0 / kMmPerM));
  if (RotationError(pose.rotation) > 1e-4) parent[r_key].Fail("expected a rotation matrix (orthonormal, det +1)");
  return pose;
}

}  // namespace

void WriteBoardSpec(const fs::path& path, const ArucoBoardSpec& board, const std::optional<BoardPrintInfo>& print) {
  json j = BoardJson(board);
  if (print) {
    j["print"] = {{"image", print->image},
                  {"dpi", print->dpi},
                  {"margin_px", print->margin_px},
                  {"width_px", print->width_px},
                  {"height_px", print->height_px},
                  {"width_mm", print->width_px / print->dpi * 25.4},
                  {"height_mm", print->height_px / print->dpi * 25.4}};
  }
  WriteFileAtomic(path, j.dump(2) + "\n");
}

ArucoBoardSpec ReadBoardSpec(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  return BoardFromJson(JsonRef(doc, path.string()));
}

CaptureCamera ReadCaptureCamera(const fs::path& path, double* depth_scale) {
  const json doc = ParseJsonFile(path);
  return CameraFromJson(JsonRef(doc, path.string()), depth_scale);
}

void WriteCalibratedCamera(const fs::path& path, const CaptureCamera& camera, const CameraCalibrationReport& report) {
  json j = CameraJson(camera);
  json images = json::array();
  for (const CalibrationImage& img : report.images)
    images.push_back({{"image", img.image}, {"markers", img.markers}, {"rms_px", img.rms_px}, {"used", img.used},
                      {"reason", img.reason}});
  j["calibration"] = {{"rms_px", report.rms_px}, {"board", report.board}, {"source", report.source},
                      {"images", std::move(images)}};
  WriteFileAtomic(path, j.dump(1) + "\n");
}

void WriteTrackResult(const fs::path& path, const TrackResult& r) {
  json frames = json::array();
  for (size_t i = 0; i < r.frames.size(); ++i) {
    const FrameTrack& f = r.frames[i];
    json j;
    j["index"] = i;
    j["image"] = f.image;
    j["verdict"] = TrackVerdictName(f.verdict);
    j["reason"] = f.reason;
    j["markers"] = f.markers;
    j["rms_px"] = f.rms_px;
    if (f.cam_from_board) {
      j["cam_R_b2c"] = Mat3Json(f.cam_from_board->rotation);
      j["cam_t_b2c"] = Vec3Json(f.cam_from_board->translation, kMmPerM);
    }
    frames.push_back(std::move(j));
  }
  json doc;
  doc["board"] = BoardJson(r.board);
  doc["camera"] = CameraJson(r.camera);
  doc["source"] = {{"kind", r.source.kind}, {"path", r.source.path.string()}};
  doc["options"] = r.options;
  if (!r.order.empty()) doc["order"] = {{"kind", r.order}, {"why", r.order_why}, {"motion_judged", r.motion_judged}};
  doc["frames"] = std::move(frames);
  WriteFileAtomic(path, doc.dump(1) + "\n");
}

TrackResult ReadTrackResult(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  const JsonRef root(doc, path.string());
  root.ExpectKeys({"board", "camera", "source", "options", "order", "frames"});
  TrackResult r;
  r.board = BoardFromJson(root["board"]);
  r.camera = CameraFromJson(root["camera"], nullptr);
  r.source.kind = root["source"]["kind"].String();
  if (r.source.kind != "folder" && r.source.kind != "video")
    root["source"]["kind"].Fail("expected \"folder\" or \"video\", got \"" + r.source.kind + "\"");
  r.source.path = root["source"]["path"].String();
  if (auto o = root.Find("options")) r.options = o->String();
  if (auto o = root.Find("order")) {
    o->ExpectKeys({"kind", "why", "motion_judged"});
    r.order = (*o)["kind"].String();
    if (r.order != "sequence" && r.order != "unordered")
      (*o)["kind"].Fail("expected \"sequence\" or \"unordered\", got \"" + r.order + "\"");
    if (auto w = o->Find("why")) r.order_why = w->String();
    if (auto j = o->Find("motion_judged")) r.motion_judged = j->Int();
  }
  const JsonRef frames = root["frames"];
  for (size_t i = 0; i < frames.ArraySize(); ++i) {
    const JsonRef f = frames[i];
    if (f["index"].Int() != static_cast<int>(i)) f["index"].Fail("expected " + std::to_string(i) + " (frames in order)");
    FrameTrack t;
    t.image = f["image"].String();
    try {
      t.verdict = TrackVerdictFromName(f["verdict"].String());
    } catch (const std::invalid_argument& e) {
      f["verdict"].Fail(e.what());
    }
    if (auto reason = f.Find("reason")) t.reason = reason->String();
    t.markers = f["markers"].Int();
    t.rms_px = f["rms_px"].Number();
    if (f.Find("cam_R_b2c")) t.cam_from_board = ReadPose(f, "cam_R_b2c", "cam_t_b2c");
    else if (t.accepted()) f.Fail("an accepted frame needs cam_R_b2c and cam_t_b2c");
    r.frames.push_back(std::move(t));
  }
  return r;
}

std::vector<BoardObjectSpec> ReadBoardObjects(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  const JsonRef root(doc, path.string());
  root.ExpectKeys({"objects"});
  const JsonRef list = root["objects"];
  if (list.ArraySize() == 0) list.Fail("expected at least one object");
  std::vector<BoardObjectSpec> out;
  std::set<int> ids;
  for (size_t i = 0; i < list.ArraySize(); ++i) {
    const JsonRef o = list[i];
    o.ExpectKeys({"obj_id", "model", "scale", "board_R_m2b", "board_t_m2b", "frame", "cam_R_m2c", "cam_t_m2c"});
    BoardObjectSpec s;
    s.obj_id = o["obj_id"].Int();
    if (s.obj_id < 1) o["obj_id"].Fail("expected an integer >= 1");
    if (!ids.insert(s.obj_id).second) o["obj_id"].Fail("duplicate obj_id " + std::to_string(s.obj_id));
    const fs::path model = o["model"].String();
    s.model = model.is_absolute() ? model : path.parent_path() / model;
    if (auto scale = o.Find("scale")) {
      s.scale = scale->Number();
      if (!(s.scale > 0)) scale->Fail("expected a number > 0 (model units -> metres)");
    }
    const bool on_board = o.Find("board_R_m2b").has_value(), in_frame = o.Find("cam_R_m2c").has_value();
    if (on_board == in_frame)
      o.Fail("expected either board_R_m2b + board_t_m2b (pose on the board) or frame + cam_R_m2c + cam_t_m2c "
             "(pose in one tracked frame)");
    if (on_board) {
      s.board_from_model = ReadPose(o, "board_R_m2b", "board_t_m2b");
    } else {
      s.frame = o["frame"].Int();
      if (s.frame < 0) o["frame"].Fail("expected a frame index >= 0");
      s.cam_from_model = ReadPose(o, "cam_R_m2c", "cam_t_m2c");
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace gtforge
