// Scene spec JSON (what `gtforge render` generates) -> libdata SceneSpec. Schema: docs/scene_spec.md.
// Every problem throws std::runtime_error "<file>: <key path>: <what was expected>", e.g.
// `scene.json: models[1].obj_id: expected an integer, got "a"`; syntax errors name the line.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "libdata/scene_spec.h"

#include "formats/json_reader.h"

namespace gtforge {

// Reads, parses and validates a spec file; relative paths resolve against its folder.
SceneSpec ParseSceneSpec(const std::filesystem::path& spec_file);

// Validates an already parsed spec; paths resolve against `base_dir`, messages start with
// `source_name` (also stored in SceneSpec::source).
SceneSpec ParseSceneSpecJson(const nlohmann::json& spec, const std::filesystem::path& base_dir,
                             const std::string& source_name);

}  // namespace gtforge
