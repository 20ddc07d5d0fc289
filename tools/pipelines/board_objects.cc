#include "tools/pipelines/board_objects.h"

#include <stdexcept>

#include "annotate/model_info.h"
#include "formats/mesh_io.h"

namespace gtforge {

BoardObjects LoadBoardObjects(const std::filesystem::path& objects_file, const TrackResult* track) {
  BoardObjects out;
  for (const BoardObjectSpec& o : ReadBoardObjects(objects_file)) {
    const std::string where = objects_file.string() + ": obj_id " + std::to_string(o.obj_id);
    Rigid3 board_from_model;
    if (o.board_from_model) {
      board_from_model = *o.board_from_model;
    } else {
      if (!track) throw std::runtime_error(where + ": a pose in a tracked frame needs the track result");
      if (o.frame >= static_cast<int>(track->frames.size()))
        throw std::runtime_error(where + ": frame " + std::to_string(o.frame) + " is not in the track result (" +
                                 std::to_string(track->frames.size()) + " frames)");
      const FrameTrack& f = track->frames[o.frame];
      if (!f.accepted())
        throw std::runtime_error(where + ": frame " + std::to_string(o.frame) + " (" + f.image +
                                 ") was rejected by tracking (" + TrackVerdictName(f.verdict) +
                                 "); annotate the object in an accepted frame");
      board_from_model = Inverse(*f.cam_from_board) * o.cam_from_model;
    }
    const TriangleMesh mesh = LoadMesh(o.model, o.scale);
    out.obj_ids.push_back(o.obj_id);
    out.board_from_model.push_back(board_from_model * CentringOffset(mesh));
    out.meshes.push_back(Centred(mesh));
  }
  return out;
}

}  // namespace gtforge
