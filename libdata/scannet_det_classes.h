// The 18 ScanNet V2 detection classes of the VoteNet / mmdet3d protocol (DESIGN.md §3.3):
// class index 0..17 <-> nyu40 id, VoteNet's scannet config names, and the column headers of ImVoxelENet's ScanNet table (its Table 1).
#pragma once

#include <string>

namespace gtforge {

constexpr int kScanNetDetClassCount = 18;

// VoteNet's name of class `index` ("cabinet" ... "garbagebin"); nullptr when out of range.
const char* ScanNetDetClassName(int index);
// The short column header of ImVoxelENet's Table 1 ("cab", "bed", ..., "ofurn").
const char* ScanNetDetClassShortName(int index);
// nyu40 id of class `index` (cabinet 3 ... garbagebin 39); -1 when out of range.
int ScanNetDetClassNyu40(int index);
// Class index of a nyu40 id, or -1 when the id is not one of the 18 detection classes.
int ScanNetDetClassFromNyu40(int nyu40_id);
// Class index of a VoteNet class name (exact, lower case), or -1.
int ScanNetDetClassFromName(const std::string& name);

}  // namespace gtforge
