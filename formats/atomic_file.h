// Atomic output (DESIGN.md §2): bytes go to a temporary name in the target's folder, then a
// rename puts them under the final name, so a killed run never leaves a truncated file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace gtforge {

// Writes `bytes` to `path` atomically; creates missing parent folders. Throws
// std::runtime_error naming the path on failure.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);

// A fresh temporary name beside `path` (".{name}.tmp{pid}_{n}"), for writers that stream into a
// file and rename it onto `path` when done (WriteFileAtomic, SensWriter).
std::filesystem::path TempPathBeside(const std::filesystem::path& path);

// Removes, under `dir` (recursively), the temporary files TempPathBeside names that a killed
// writer left behind (`--resume` of a staged folder only gtforge writes).
void RemoveStaleTempFiles(const std::filesystem::path& dir);

// Whole file as bytes; throws std::runtime_error naming the path if it cannot be read.
std::string ReadFileBytes(const std::filesystem::path& path);

}  // namespace gtforge
