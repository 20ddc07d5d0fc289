// Reading JSON with clear errors: every failure names the file, the key path inside it and what
// was expected, e.g. `scene_gt.json: "3"[1].cam_R_m2c: expected 9 numbers, got 12`.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gtforge {

// Parses `text` strictly: an object that repeats a key throws std::runtime_error
// "<source>: duplicate key \"k\" in <path> (each key may appear once per object)", a number
// outside the double range (1e999) throws "<source>: line L: number 1e999 is out of range
// (expected a finite number)", and running out of memory throws "<source>: ... out of memory".
// A syntax error is left to the caller as nlohmann::json::parse_error (for its own formatting).
// Every JSON file gtforge reads goes through here (DESIGN.md §2: duplicate keys are an error).
nlohmann::json ParseJsonStrict(std::string_view text, const std::string& source, bool ignore_comments = false);

// ParseJsonStrict; a syntax error throws std::runtime_error "<source>: JSON syntax error at line L,
// column C (byte B): <parser message>".
nlohmann::json ParseJsonText(std::string_view text, const std::string& source, bool ignore_comments = false);

// Reads and parses a file; a missing file or a syntax error throws std::runtime_error naming it.
nlohmann::json ParseJsonFile(const std::filesystem::path& path);

// A JSON value together with where it came from (file and key path), with typed getters that throw
// std::runtime_error "<file>: <path>: expected ..., got ..." on a mismatch. Holds a reference:
// the json it views must outlive it.
class JsonRef {
 public:
  JsonRef(const nlohmann::json& value, std::string source, std::string path = "")
      : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  // "<file>: <path>" (just "<file>" at the root), the prefix of every message.
  std::string Where() const;
  // Throws std::runtime_error "<Where()>: <message>".
  [[noreturn]] void Fail(const std::string& message) const;

  // Object member `key`; throws "missing field" when absent or when this is not an object.
  JsonRef operator[](const std::string& key) const;
  // Object member `key`, or nullopt when absent (throws when this is not an object).
  std::optional<JsonRef> Find(const std::string& key) const;
  bool Has(const std::string& key) const { return value_->is_object() && value_->contains(key); }
  // Array element `i` (throws when out of range or when this is not an array).
  JsonRef operator[](size_t i) const;

  // Fails "expected <what>, got <DescribeJson(value)>".
  [[noreturn]] void Expected(const std::string& what) const;
  void ExpectObject() const;
  // ExpectObject, and every member key is in `allowed`; otherwise fails with UnknownKeyMessage.
  void ExpectKeys(const std::vector<std::string>& allowed) const;
  size_t ArraySize() const;  // throws unless this is an array
  // Members of an object in the file's key order (nlohmann keeps them sorted by string).
  std::vector<std::pair<std::string, JsonRef>> Items() const;

  double Number() const;       // any JSON number
  // A number in [lo, hi]; else fails "expected a finite number in [lo, hi], got v".
  double NumberIn(double lo, double hi) const;
  int Int() const;             // a JSON integer that fits in int
  // An integer in [lo, hi] (any JSON integer, 64-bit included, is compared exactly); else fails
  // "expected an integer in [lo, hi], got v".
  int IntIn(long long lo, long long hi) const;
  bool Bool() const;
  std::string String() const;
  std::vector<double> Numbers(size_t n) const;  // array of exactly n numbers
  std::vector<int> Ints(size_t n) const;        // array of exactly n integers

 private:
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

// A value as "got ..." shows it: a scalar as JSON text (`"abc"`, `1.5`, `true`, `null`, cut at 40
// characters), `an array of N`, `an object`.
std::string DescribeJson(const nlohmann::json& value);

// A decimal non-negative integer key such as "12"; throws "<where>: key \"x\": expected a
// non-negative integer (im_id / obj_id)" otherwise. `what` names the key's meaning.
int ParseIdKey(const JsonRef& object, const std::string& key, const char* what);

// Shortest decimal text that parses back to exactly `v`, as Python's repr() and nlohmann write it:
// "1.0", "0.1", "1e-05", "-0.0". Throws std::invalid_argument for NaN and infinities.
std::string FormatDouble(double v);

// Levenshtein distance between `a` and `b`, ignoring ASCII case (for "did you mean" hints).
int EditDistance(const std::string& a, const std::string& b);

// "unknown key (did you mean \"x\"?)" when a key of `allowed` is close to `key`, else
// "unknown key (valid keys: a, b, ...)".
std::string UnknownKeyMessage(const std::string& key, const std::vector<std::string>& allowed);

// JSON arrays of a row-major 3x3 matrix and of a 3-vector times `scale` (the writers' side of
// ReadMat3 / ReadVec3).
nlohmann::json Mat3Json(const Eigen::Matrix3d& m);
nlohmann::json Vec3Json(const Eigen::Vector3d& v, double scale);

// A row-major 3x3 matrix from 9 numbers (BOP cam_K, cam_R_*).
Eigen::Matrix3d ReadMat3(const JsonRef& ref);
// A 3-vector from 3 numbers, multiplied by `scale` (e.g. 1/1000 for millimetres to metres).
Eigen::Vector3d ReadVec3(const JsonRef& ref, double scale);

}  // namespace gtforge
