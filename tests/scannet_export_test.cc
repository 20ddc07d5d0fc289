// gtforge scannet export on the hand-made samples/scannet/scene0000_00 (boxes, labels and the
// alignment against hand-computed values; npy headers byte-exact), a randomized scan compared
// byte for byte with a numpy implementation of VoteNet's / mmdet3d's protocol, the seeded
// --max-points subset, and the data faults that must give a clear error and write nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <functional>
#include <set>
#include <sstream>
#include <cstring>

#include "formats/atomic_file.h"
#include "formats/npy.h"
#include "libdata/random.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunGtforge;
using testing::TempDir;

const char* kScene = "scene0000_00";

fs::path SampleScan() { return testing::SourceDir() / "samples" / "scannet" / kScene; }
fs::path LabelsTsv() { return testing::SourceDir() / "samples" / "scannet" / "scannetv2-labels.combined.tsv"; }

using testing::Q;

// A copy of the sample scan under dir/name (renamed files when name differs).
fs::path CopyScan(const fs::path& dir, const std::string& name = kScene) {
  const fs::path dst = dir / name;
  fs::create_directories(dst);
  for (const auto& e : fs::directory_iterator(SampleScan())) {
    std::string f = e.path().filename().string();
    f.replace(0, std::string(kScene).size(), name);
    fs::copy_file(e.path(), dst / f);
  }
  return dst;
}

// The whole expected file header for a dtype and shape text, e.g. ("<f4", "(30, 6)").
std::string ExpectedHeader(const std::string& descr, const std::string& shape) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  size_t total = 10 + dict.size() + 1;
  const size_t padded = (total + 63) / 64 * 64;
  dict += std::string(padded - total, ' ') + "\n";
  std::string h = "\x93NUMPY";
  h += '\x01';
  h += '\x00';
  h += static_cast<char>(dict.size() & 0xff);
  h += static_cast<char>(dict.size() >> 8);
  return h + dict;
}

void ExpectNpyFile(const fs::path& path, const std::string& descr, const std::string& shape, size_t data_bytes) {
  const std::string bytes = ReadFileBytes(path);
  const std::string header = ExpectedHeader(descr, shape);
  ASSERT_GE(bytes.size(), header.size()) << path;
  EXPECT_EQ(bytes.substr(0, header.size()), header) << path;
  EXPECT_EQ(header.size() % 64, 0u);
  EXPECT_EQ(bytes.size(), header.size() + data_bytes) << path;
}


// Hand-computed: A = [[0,-1,0,2.5],[1,0,0,-1],[0,0,1,0.25]]: x' = 2.5 - y, y' = x - 1, z' = z + 0.25.
// Objects (rows in objectId order): 0 chair [0.5,1]x[0.25,0.75]x[0,1]; 1 table [1.5,2.5]x[0,1]x[0.5,0.75];
// 2 wall (nyu40 1, skipped); 3 chair [3,3.5]x[1,1.5]x[0,0.5]. Vertices: chair 0-7, table 8-15,
// wall 16-19, unannotated 20-21, chair 22-29.
const std::vector<double> kUnaligned = {0.75, 0.5,  0.5,   0.5, 0.5, 1.0,  5,  //
                                        2.0,  0.5,  0.625, 1.0, 1.0, 0.25, 7,  //
                                        3.25, 1.25, 0.25,  0.5, 0.5, 0.5,  5};
const std::vector<double> kAligned = {2.0,  -0.25, 0.75,  0.5, 0.5, 1.0,  5,  //
                                      2.0,  1.0,   0.875, 1.0, 1.0, 0.25, 7,  //
                                      1.25, 2.25,  0.5,   0.5, 0.5, 0.5,  5};

std::vector<uint32_t> Repeat(std::initializer_list<std::pair<uint32_t, int>> runs) {
  std::vector<uint32_t> v;
  for (auto [value, n] : runs) v.insert(v.end(), n, value);
  return v;
}

TEST(ScannetExport, SampleBothLayoutsEqualHandComputedValues) {
  TempDir dir;
  const fs::path out = dir / "out";
  const auto r = RunGtforge("scannet export " + Q(SampleScan()) + " -o " + Q(out) + " --layout both -j 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 box(es)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not a detection class: 1: wall (nyu40 1)"), std::string::npos) << r.output;
  EXPECT_EQ(testing::CountFiles(out), 10 + 1);  // and the manifest
  const fs::path vn = out / "votenet", mm = out / "mmdet3d";
  const std::string s = kScene;
  ExpectNpyFile(vn / (s + "_vert.npy"), "<f4", "(30, 6)", 30 * 6 * 4);
  ExpectNpyFile(vn / (s + "_sem_label.npy"), "<u4", "(30,)", 30 * 4);
  ExpectNpyFile(vn / (s + "_ins_label.npy"), "<u4", "(30,)", 30 * 4);
  ExpectNpyFile(vn / (s + "_bbox.npy"), "<f8", "(3, 7)", 3 * 7 * 8);
  ExpectNpyFile(mm / (s + "_vert.npy"), "<f4", "(30, 6)", 30 * 6 * 4);
  ExpectNpyFile(mm / (s + "_sem_label.npy"), "<u4", "(30,)", 30 * 4);
  ExpectNpyFile(mm / (s + "_ins_label.npy"), "<u4", "(30,)", 30 * 4);
  ExpectNpyFile(mm / (s + "_unaligned_bbox.npy"), "<f8", "(3, 7)", 3 * 7 * 8);
  ExpectNpyFile(mm / (s + "_aligned_bbox.npy"), "<f8", "(3, 7)", 3 * 7 * 8);
  ExpectNpyFile(mm / (s + "_axis_align_matrix.npy"), "<f8", "(4, 4)", 16 * 8);

  EXPECT_EQ(testing::NpyValues<double>(vn / (s + "_bbox.npy")), kAligned);
  EXPECT_EQ(testing::NpyValues<double>(mm / (s + "_aligned_bbox.npy")), kAligned);
  EXPECT_EQ(testing::NpyValues<double>(mm / (s + "_unaligned_bbox.npy")), kUnaligned);
  EXPECT_EQ(testing::NpyValues<double>(mm / (s + "_axis_align_matrix.npy")),
            (std::vector<double>{0, -1, 0, 2.5, 1, 0, 0, -1, 0, 0, 1, 0.25, 0, 0, 0, 1}));
  const std::vector<uint32_t> sem = Repeat({{5, 8}, {7, 8}, {1, 4}, {0, 2}, {5, 8}});
  const std::vector<uint32_t> ins = Repeat({{1, 8}, {2, 8}, {3, 4}, {0, 2}, {4, 8}});
  for (const fs::path& d : {vn, mm}) {
    EXPECT_EQ(testing::NpyValues<uint32_t>(d / (s + "_sem_label.npy")), sem);
    EXPECT_EQ(testing::NpyValues<uint32_t>(d / (s + "_ins_label.npy")), ins);
  }
  // Vertices: mmdet3d's unaligned (as in the PLY), VoteNet's aligned; colours unchanged.
  const std::vector<float> raw = testing::NpyValues<float>(mm / (s + "_vert.npy"));
  const std::vector<float> al = testing::NpyValues<float>(vn / (s + "_vert.npy"));
  ASSERT_EQ(raw.size(), 180u);
  ASSERT_EQ(al.size(), 180u);
  EXPECT_EQ(std::vector<float>(raw.begin(), raw.begin() + 6), (std::vector<float>{0.5f, 0.25f, 0, 200, 30, 30}));
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(al[i * 6 + 0], 2.5f - raw[i * 6 + 1]) << i;
    EXPECT_EQ(al[i * 6 + 1], raw[i * 6 + 0] - 1.0f) << i;
    EXPECT_EQ(al[i * 6 + 2], raw[i * 6 + 2] + 0.25f) << i;
    for (int c = 3; c < 6; ++c) EXPECT_EQ(al[i * 6 + c], raw[i * 6 + c]);
  }

  // numpy loads them with the expected dtypes and shapes.
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1"), 0) << "Debian's python3-numpy";
  const std::string py =
      "import numpy as np,sys\n"
      "d=sys.argv[1]; s='" + s + "'\n"
      "want={'votenet/'+s+'_vert':('float32',(30,6)),'votenet/'+s+'_bbox':('float64',(3,7)),\n"
      " 'votenet/'+s+'_sem_label':('uint32',(30,)),'votenet/'+s+'_ins_label':('uint32',(30,)),\n"
      " 'mmdet3d/'+s+'_vert':('float32',(30,6)),'mmdet3d/'+s+'_unaligned_bbox':('float64',(3,7)),\n"
      " 'mmdet3d/'+s+'_aligned_bbox':('float64',(3,7)),'mmdet3d/'+s+'_axis_align_matrix':('float64',(4,4))}\n"
      "for k,(dt,sh) in want.items():\n"
      "  a=np.load(d+'/'+k+'.npy')\n"
      "  assert a.dtype==np.dtype(dt) and a.shape==sh, (k,a.dtype,a.shape)\n"
      "b=np.load(d+'/votenet/'+s+'_bbox.npy'); assert b[1].tolist()==[2.0,1.0,0.875,1.0,1.0,0.25,7.0], b\n"
      "print('numpy ok')\n";
  WriteFileAtomic(dir / "check.py", py);
  const std::string cmd = "/usr/bin/python3 " + Q(dir / "check.py") + " " + Q(out) + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST(ScannetExport, SingleLayoutsWriteIntoTheOutputFolder) {
  TempDir dir;
  auto r = RunGtforge("scannet export " + Q(SampleScan()) + " -o " + Q(dir / "vn") + " -q --labels " + Q(LabelsTsv()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::CountFiles(dir / "vn"), 4 + 1);  // and the manifest
  EXPECT_TRUE(fs::exists(dir / "vn" / (std::string(kScene) + "_bbox.npy")));
  r = RunGtforge("scannet export " + Q(SampleScan()) + " -o " + Q(dir / "mm") + " --layout mmdet3d -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::CountFiles(dir / "mm"), 6 + 1);
  EXPECT_EQ(testing::NpyValues<double>(dir / "mm" / (std::string(kScene) + "_unaligned_bbox.npy")), kUnaligned);
  // Existing output is not overwritten without --overwrite.
  r = RunGtforge("scannet export " + Q(SampleScan()) + " -o " + Q(dir / "mm") + " --layout mmdet3d -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--overwrite"), std::string::npos) << r.output;
  r = RunGtforge("scannet export " + Q(SampleScan()) + " -o " + Q(dir / "mm") + " --layout mmdet3d -q --overwrite");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::CountFiles(dir / "mm"), 6 + 1);
}

TEST(ScannetExport, SplitFileAndSeededMaxPoints) {
  TempDir dir;
  CopyScan(dir / "scans", "scene0001_00");
  CopyScan(dir / "scans", "scene0002_00");
  WriteFileAtomic(dir / "split.txt", "scene0001_00\n\nscene0002_00\n");
  const std::string base = "scannet export --scans-root " + Q(dir / "scans") + " --split " + Q(dir / "split.txt") +
                           " --max-points 12 -q -o ";
  auto r = RunGtforge(base + Q(dir / "a") + " --seed 7 -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 scan(s), 60 vertices (24 written), 6 box(es)"), std::string::npos) << r.output;
  r = RunGtforge(base + Q(dir / "b") + " --seed 7 -j 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunGtforge(base + Q(dir / "c") + " --seed 8");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* scene : {"scene0001_00", "scene0002_00"}) {
    const std::string s = scene;
    ExpectNpyFile(dir / "a" / (s + "_vert.npy"), "<f4", "(12, 6)", 12 * 24);
    ExpectNpyFile(dir / "a" / (s + "_sem_label.npy"), "<u4", "(12,)", 48);
    for (const char* f : {"_vert.npy", "_sem_label.npy", "_ins_label.npy", "_bbox.npy"})
      EXPECT_EQ(ReadFileBytes(dir / "a" / (s + f)), ReadFileBytes(dir / "b" / (s + f))) << s << f;
    EXPECT_NE(ReadFileBytes(dir / "a" / (s + "_vert.npy")), ReadFileBytes(dir / "c" / (s + "_vert.npy")));
    // Boxes come from all the vertices.
    EXPECT_EQ(testing::NpyValues<double>(dir / "a" / (s + "_bbox.npy")), kAligned);
    // The subset is distinct vertices, labels kept with their points.
    const std::vector<float> v = testing::NpyValues<float>(dir / "a" / (s + "_vert.npy"));
    const std::vector<uint32_t> ins = testing::NpyValues<uint32_t>(dir / "a" / (s + "_ins_label.npy"));
    std::set<std::vector<float>> rows;
    for (int i = 0; i < 12; ++i) {
      rows.insert(std::vector<float>(v.begin() + i * 6, v.begin() + i * 6 + 6));
      const float r0 = v[i * 6 + 3];  // red: 200/210 chair 0, 120 table, 230 wall, 90 none, 30 chair 3
      const uint32_t want = r0 >= 200 && r0 <= 210 ? 1 : r0 == 120 ? 2 : r0 == 230 ? 3 : r0 == 90 ? 0 : 4;
      EXPECT_EQ(ins[i], want) << i;
    }
    EXPECT_EQ(rows.size(), 12u);
  }
  // The two scenes draw different subsets.
  EXPECT_NE(ReadFileBytes(dir / "a" / "scene0001_00_vert.npy"), ReadFileBytes(dir / "a" / "scene0002_00_vert.npy"));
}

// A random scan (binary PLY, rotated by 30 degrees plus a translation, unannotated vertices,
// several labels, groups out of objectId order) against a numpy implementation of the protocol.
TEST(ScannetExport, RandomScanMatchesNumpyReferenceByteForByte) {
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1"), 0) << "Debian's python3-numpy";
  TempDir dir;
  const std::string s = "scene0123_04";
  const fs::path scan = dir / "scans" / s;
  fs::create_directories(scan);
  Random rng(42);
  const int n = 2000, segs = 40;
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
                    "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                    "property uchar blue\nproperty uchar alpha\nend_header\n";
  json seg_indices = json::array();
  for (int i = 0; i < n; ++i) {
    const float xyz[3] = {static_cast<float>(rng.Uniform(-3, 5)), static_cast<float>(rng.Uniform(-2, 6)),
                          static_cast<float>(rng.Uniform(0, 2.5))};
    ply.append(reinterpret_cast<const char*>(xyz), 12);
    for (int c = 0; c < 4; ++c) ply += static_cast<char>(rng.Below(256));
    seg_indices.push_back(static_cast<int>(rng.Below(segs)) * 3 + 1);
  }
  WriteFileAtomic(scan / (s + "_vh_clean_2.ply"), ply);
  WriteFileAtomic(scan / (s + "_vh_clean_2.0.010000.segs.json"), json{{"sceneId", s}, {"segIndices", seg_indices}}.dump());
  const char* labels[] = {"chair", "table", "wall", "floor", "door", "bookshelf", "cabinet", "books", "desk", "sofa"};
  const int k = 12;
  std::vector<int> order(k);
  for (int i = 0; i < k; ++i) order[i] = (i * 5) % k;  // objectIds out of order
  json groups = json::array();
  int seg = 0;
  for (int i = 0; i < k; ++i) {
    json g = {{"id", i}, {"objectId", order[i]}, {"label", labels[rng.Below(10)]}, {"segments", json::array()}};
    for (int j = 0; j < 3 && seg < segs - 4; ++j) g["segments"].push_back((seg++) * 3 + 1);
    groups.push_back(g);
  }
  WriteFileAtomic(scan / (s + ".aggregation.json"), json{{"sceneId", s}, {"segGroups", groups}}.dump());
  const double c = std::cos(M_PI / 6), sn = std::sin(M_PI / 6);
  char meta[512];
  std::snprintf(meta, sizeof meta, "colorHeight = 968\naxisAlignment = %.17g %.17g 0 1.25 %.17g %.17g 0 -0.75 0 0 1 0.1 0 0 0 1\n",
                c, -sn, sn, c);
  WriteFileAtomic(scan / (s + ".txt"), meta);

  const auto r = RunGtforge("scannet export " + Q(scan) + " -o " + Q(dir / "out") + " --layout both -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const std::string py = R"PY(
import csv, json, sys
import numpy as np
scan, labels_tsv, out, s = sys.argv[1:5]
OBJ = np.array([3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 16, 24, 28, 33, 34, 36, 39])
data = open(f'{scan}/{s}_vh_clean_2.ply', 'rb').read()
body = data[data.index(b'end_header\n') + 11:]
rec = np.frombuffer(body, dtype=np.dtype([('x', '<f4'), ('y', '<f4'), ('z', '<f4'), ('r', 'u1'), ('g', 'u1'), ('b', 'u1'), ('a', 'u1')]))
v = np.zeros((len(rec), 6), dtype=np.float32)
for i, f in enumerate('xyzrgb'):
    v[:, i] = rec[f]
lm = {}
with open(labels_tsv) as f:
    for row in csv.DictReader(f, delimiter='\t'):
        lm[row['raw_category']] = int(row['nyu40id'])
A = np.eye(4)
for line in open(f'{scan}/{s}.txt'):
    if line.split('=')[0].strip() == 'axisAlignment':
        A = np.array([float(t) for t in line.split('=')[1].split()]).reshape(4, 4)
p = np.ones((len(v), 4)); p[:, :3] = v[:, :3]; p = p @ A.T
al32 = v.copy(); al32[:, :3] = p[:, :3]
al64 = np.concatenate([p[:, :3], v[:, 3:]], axis=1)
agg = json.load(open(f'{scan}/{s}.aggregation.json'))['segGroups']
segi = np.array(json.load(open(f'{scan}/{s}_vh_clean_2.0.010000.segs.json'))['segIndices'])
by_label = {}
for g in agg:
    by_label.setdefault(g['label'], []).extend(g['segments'])
sem = np.zeros(len(v), dtype=np.uint32)
for lab, ss in by_label.items():
    for sg in ss:
        sem[segi == sg] = lm[lab]
ins = np.zeros(len(v), dtype=np.uint32)
olab = {}
for g in agg:
    for sg in g['segments']:
        idx = np.nonzero(segi == sg)[0]
        ins[idx] = g['objectId'] + 1
        olab.setdefault(g['objectId'] + 1, sem[idx][0])
def boxes(P):
    B = np.zeros((len(agg), 7))
    for oid in olab:
        pc = P[ins == oid, :3]
        if len(pc) == 0: continue
        lo, hi = pc.min(0), pc.max(0)
        B[oid - 1] = np.concatenate([(lo + hi) / 2, hi - lo, np.array([olab[oid]])])
    return B[np.isin(B[:, -1], OBJ)]
def same(name, a):
    b = np.load(f'{out}/{name}.npy')
    assert a.dtype == b.dtype and a.shape == b.shape, (name, a.dtype, a.shape, b.dtype, b.shape)
    assert a.tobytes() == b.tobytes(), (name, np.abs(a.astype(np.float64) - b).max())
same(f'votenet/{s}_vert', al32); same(f'votenet/{s}_sem_label', sem); same(f'votenet/{s}_ins_label', ins)
same(f'votenet/{s}_bbox', boxes(al32))
same(f'mmdet3d/{s}_vert', v); same(f'mmdet3d/{s}_unaligned_bbox', boxes(v)); same(f'mmdet3d/{s}_aligned_bbox', boxes(al64))
same(f'mmdet3d/{s}_axis_align_matrix', A)
print('boxes', len(boxes(al32)))
)PY";
  WriteFileAtomic(dir / "ref.py", py);
  const std::string cmd = "/usr/bin/python3 " + Q(dir / "ref.py") + " " + Q(scan) + " " + Q(LabelsTsv()) + " " +
                          Q(dir / "out") + " " + s + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

// Edits one file of a copy of the sample scan, runs the export, expects exit 1, every phrase in
// the message, and no output folder.
void ExpectFault(const std::string& file_suffix, const std::function<std::string(std::string)>& edit,
                 const std::vector<std::string>& phrases) {
  TempDir dir;
  const fs::path scan = CopyScan(dir / "scans");
  const fs::path good = CopyScan(dir / "good", "scene0005_00");
  const fs::path f = scan / (std::string(kScene) + file_suffix);
  WriteFileAtomic(f, edit(ReadFileBytes(f)));
  const auto r = RunGtforge("scannet export " + Q(good) + " " + Q(scan) + " -o " + Q(dir / "out") + " -j 2 -q --layout both");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  for (const std::string& p : phrases) EXPECT_NE(r.output.find(p), std::string::npos) << p << " in: " << r.output;
  EXPECT_FALSE(fs::exists(dir / "out")) << r.output;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(ScannetExport, RawLabelMissingFromTheTsv) {
  ExpectFault(".aggregation.json", [](std::string s) { return Replace(s, "\"wall\"", "\"wall paper thing\""); },
              {kScene, "object 2", "\"wall paper thing\"", "labels tsv"});
}

TEST(ScannetExport, DuplicatedObjectId) {
  ExpectFault(".aggregation.json", [](std::string s) {
    json j = json::parse(s);
    j["segGroups"][3]["objectId"] = 1;
    return j.dump();
  }, {kScene, "objectId 1 is duplicated", "segGroups[0]"});
}

TEST(ScannetExport, ObjectIdsNotZeroToKMinusOne) {
  ExpectFault(".aggregation.json", [](std::string s) {
    json j = json::parse(s);
    j["segGroups"][3]["objectId"] = 7;
    return j.dump();
  }, {kScene, "object 7", "outside 0..3"});
}

TEST(ScannetExport, SegIndicesLengthDiffersFromTheVertexCount) {
  ExpectFault("_vh_clean_2.0.010000.segs.json", [](std::string s) {
    json j = json::parse(s);
    j["segIndices"].erase(j["segIndices"].size() - 1);
    return j.dump();
  }, {kScene, "segIndices has 29 entries", "30 vertices"});
}

TEST(ScannetExport, UnreadablePly) {
  ExpectFault("_vh_clean_2.ply", [](std::string s) { return s.substr(0, s.size() / 2); },
              {kScene, "unreadable PLY", "_vh_clean_2.ply"});
  ExpectFault("_vh_clean_2.ply", [](std::string s) { return Replace(s, "property uchar red\n", "property uchar rouge\n"); },
              {kScene, "unreadable PLY", "'red'"});
}

TEST(ScannetExport, SegmentWithoutVertices) {
  ExpectFault(".aggregation.json", [](std::string s) {
    json j = json::parse(s);
    j["segGroups"][1]["segments"].push_back(77);
    return j.dump();
  }, {kScene, "object 0", "segment 77"});
}

TEST(ScannetExport, MissingAxisAlignmentIsTheIdentityWithANote) {
  TempDir dir;
  const fs::path scan = CopyScan(dir / "scans");
  WriteFileAtomic(scan / (std::string(kScene) + ".txt"), "colorHeight = 968\nsceneType = Office\n");
  const auto r = RunGtforge("scannet export " + Q(scan) + " -o " + Q(dir / "out") + " --layout both -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("note: scene0000_00: no axisAlignment"), std::string::npos) << r.output;
  const std::string s = kScene;
  EXPECT_EQ(testing::NpyValues<double>(dir / "out" / "mmdet3d" / (s + "_axis_align_matrix.npy")),
            (std::vector<double>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}));
  EXPECT_EQ(testing::NpyValues<double>(dir / "out" / "votenet" / (s + "_bbox.npy")), kUnaligned);
  EXPECT_EQ(testing::NpyValues<double>(dir / "out" / "mmdet3d" / (s + "_aligned_bbox.npy")), kUnaligned);
  // A malformed axisAlignment is an error, not the identity.
  WriteFileAtomic(scan / (s + ".txt"), "axisAlignment = 1 0 0 0 0 1 0 0 0 0 1\n");
  const auto bad = RunGtforge("scannet export " + Q(scan) + " -o " + Q(dir / "out2") + " -q");
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("expected 16 numbers"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "out2"));
}

TEST(ScannetExport, UsageErrors) {
  TempDir dir;
  auto r = RunGtforge("scannet export -o " + Q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunGtforge("scannet export " + Q(SampleScan()) + " --layout kitti -o " + Q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace gtforge
