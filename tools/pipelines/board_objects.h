// The objects of an ArUco-board capture: models loaded and re-centred at their bbox centre (the
// BOP convention, annotate/model_info.h) with their poses on the board.
#pragma once

#include <filesystem>
#include <vector>

#include "formats/aruco_io.h"
#include "libdata/mesh.h"
#include "libdata/rigid3.h"

namespace gtforge {

struct BoardObjects {
  std::vector<int> obj_ids;
  std::vector<TriangleMesh> meshes;        // centred
  std::vector<Rigid3> board_from_model;    // of the centred meshes
};

// Reads the objects file and loads every model. An object given by its pose in one tracked frame
// needs `track`, and that frame must have a pose: board_from_model = inverse(cam_from_board) *
// cam_from_model.
BoardObjects LoadBoardObjects(const std::filesystem::path& objects_file, const TrackResult* track);

}  // namespace gtforge
