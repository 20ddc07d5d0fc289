#include "libdata/scannet_det_classes.h"

namespace gtforge {

namespace {

struct DetClass {
  const char* name;
  const char* short_name;
  int nyu40;
};

constexpr DetClass kClasses[kScanNetDetClassCount] = {
    {"cabinet", "cab", 3},       {"bed", "bed", 4},           {"chair", "chair", 5},
    {"sofa", "sofa", 6},         {"table", "tabl", 7},        {"door", "door", 8},
    {"window", "wind", 9},       {"bookshelf", "bkshf", 10},  {"picture", "pic", 11},
    {"counter", "cntr", 12},     {"desk", "desk", 14},        {"curtain", "curt", 16},
    {"refrigerator", "fridg", 24}, {"showercurtrain", "showr", 28}, {"toilet", "toil", 33},
    {"sink", "sink", 34},        {"bathtub", "bath", 36},     {"garbagebin", "ofurn", 39},
};

bool InRange(int index) { return index >= 0 && index < kScanNetDetClassCount; }

}  // namespace

const char* ScanNetDetClassName(int index) { return InRange(index) ? kClasses[index].name : nullptr; }

const char* ScanNetDetClassShortName(int index) {
  return InRange(index) ? kClasses[index].short_name : nullptr;
}

int ScanNetDetClassNyu40(int index) { return InRange(index) ? kClasses[index].nyu40 : -1; }

int ScanNetDetClassFromNyu40(int nyu40_id) {
  for (int i = 0; i < kScanNetDetClassCount; ++i)
    if (kClasses[i].nyu40 == nyu40_id) return i;
  return -1;
}

int ScanNetDetClassFromName(const std::string& name) {
  for (int i = 0; i < kScanNetDetClassCount; ++i)
    if (name == kClasses[i].name) return i;
  return -1;
}

}  // namespace gtforge
