#include "formats/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>

#include "formats/atomic_file.h"

namespace gtforge {

namespace {

bool IsIdentifier(const std::string& key) {
  if (key.empty() || std::isdigit(static_cast<unsigned char>(key[0]))) return false;
  for (char c : key) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

// Appends a member key to a path: `cam_K`, `.cam_K`, `"3"`, `["3"]`.
std::string JoinKey(const std::string& path, const std::string& key) {
  if (IsIdentifier(key)) return path.empty() ? key : path + "." + key;
  const std::string quoted = nlohmann::json(key).dump();
  return path.empty() ? quoted : path + "[" + quoted + "]";
}

// Line and column (1-based) of byte offset `byte` in `text`.
std::pair<size_t, size_t> LineColumn(std::string_view text, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

// Where the parser is, for the duplicate-key message: one frame per open object or array.
struct OpenValue {
  bool is_array = false;
  size_t index = 0;            // arrays: index of the element being parsed
  std::string key;             // objects: the key whose value is being parsed
  std::set<std::string> keys;  // objects: keys seen so far
};

std::string PathOf(const std::vector<OpenValue>& stack) {
  std::string path;
  for (size_t i = 0; i + 1 < stack.size(); ++i) {  // the innermost frame is the object itself
    const OpenValue& f = stack[i];
    path = f.is_array ? path + "[" + std::to_string(f.index) + "]" : JoinKey(path, f.key);
  }
  return path.empty() ? "the top-level object" : path;
}

}  // namespace

nlohmann::json ParseJsonStrict(std::string_view text, const std::string& source, bool ignore_comments) {
  using nlohmann::json;
  std::vector<OpenValue> stack;
  // A value of the innermost open array is complete: the next one has the next index.
  const auto completed = [&stack] {
    if (!stack.empty() && stack.back().is_array) ++stack.back().index;
  };
  const json::parser_callback_t check = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        stack.push_back(OpenValue{event == json::parse_event_t::array_start, 0, "", {}});
        break;
      case json::parse_event_t::key: {
        OpenValue& top = stack.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second)
          throw std::runtime_error(source + ": duplicate key " + json(top.key).dump() + " in " + PathOf(stack) +
                                   " (each key may appear once per object)");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        completed();
        break;
      case json::parse_event_t::value:
        completed();
        break;
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), check, /*allow_exceptions=*/true, ignore_comments);
  } catch (const json::out_of_range& e) {
    // nlohmann: "[json.exception.out_of_range.406] number overflow parsing '1e999'".
    std::string what = e.what();
    const size_t q1 = what.find('\''), q2 = q1 == std::string::npos ? q1 : what.find('\'', q1 + 1);
    if (e.id == 406 && q2 != std::string::npos) {
      const std::string number = what.substr(q1 + 1, q2 - q1 - 1);
      const size_t at = text.find(number);
      const std::string line = at == std::string::npos ? "" : "line " + std::to_string(LineColumn(text, at).first) + ": ";
      throw std::runtime_error(source + ": " + line + "number " + number +
                               " is out of range (expected a finite number, magnitude below 1.8e308)");
    }
    const size_t colon = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && colon != std::string::npos) what = what.substr(colon + 2);
    throw std::runtime_error(source + ": " + what);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(source + ": out of memory while parsing " + std::to_string(text.size()) + " bytes of JSON");
  }
}

nlohmann::json ParseJsonText(std::string_view text, const std::string& source, bool ignore_comments) {
  try {
    return ParseJsonStrict(text, source, ignore_comments);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based index of the offending character.
    const size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, col] = LineColumn(text, byte);
    std::string what = e.what();
    const size_t colon = what.find(": ");  // drop nlohmann's "[json.exception.parse_error.101] ..."
    if (what.rfind("[json.exception", 0) == 0 && colon != std::string::npos) what = what.substr(colon + 2);
    throw std::runtime_error(source + ": JSON syntax error at line " + std::to_string(line) +
                             ", column " + std::to_string(col) + " (byte " + std::to_string(byte) +
                             "): " + what);
  } catch (const nlohmann::json::out_of_range& e) {
    // Number overflow while parsing (406, "1e999"): nlohmann's message names no file.
    std::string what = e.what();
    const size_t colon = what.find("] ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw std::runtime_error(source + ": JSON " + what + " (expected a number within double range)");
  }
}

nlohmann::json ParseJsonFile(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": file not found");
  return ParseJsonText(ReadFileBytes(path), path.string());
}

std::string JsonRef::Where() const { return path_.empty() ? source_ : source_ + ": " + path_; }

void JsonRef::Fail(const std::string& message) const {
  throw std::runtime_error(Where() + ": " + message);
}

std::string DescribeJson(const nlohmann::json& v) {
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  if (v.is_object()) return "an object";
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

void JsonRef::Expected(const std::string& what) const { Fail("expected " + what + ", got " + DescribeJson(*value_)); }

void JsonRef::ExpectObject() const {
  if (!value_->is_object()) Expected("an object");
}

JsonRef JsonRef::operator[](const std::string& key) const {
  std::optional<JsonRef> member = Find(key);
  if (!member) Fail("missing field \"" + key + "\"");
  return *member;
}

std::optional<JsonRef> JsonRef::Find(const std::string& key) const {
  ExpectObject();
  auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonRef(*it, source_, JoinKey(path_, key));
}

JsonRef JsonRef::operator[](size_t i) const {
  const size_t n = ArraySize();
  if (i >= n) Fail("index " + std::to_string(i) + " out of range (size " + std::to_string(n) + ")");
  return JsonRef((*value_)[i], source_, path_ + "[" + std::to_string(i) + "]");
}

size_t JsonRef::ArraySize() const {
  if (!value_->is_array()) Expected("an array");
  return value_->size();
}

std::vector<std::pair<std::string, JsonRef>> JsonRef::Items() const {
  ExpectObject();
  std::vector<std::pair<std::string, JsonRef>> items;
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    items.emplace_back(it.key(), JsonRef(it.value(), source_, JoinKey(path_, it.key())));
  }
  return items;
}

double JsonRef::Number() const {
  if (!value_->is_number()) Expected("a number");
  return value_->get<double>();
}

double JsonRef::NumberIn(double lo, double hi) const {
  const double v = Number();
  if (!(v >= lo && v <= hi)) {
    const auto text = [](double d) {
      std::ostringstream os;
      os << d;
      return os.str();
    };
    Fail("expected a finite number in [" + text(lo) + ", " + text(hi) + "], got " + text(v));
  }
  return v;
}

int JsonRef::Int() const {
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<uint64_t>();
    if (u > static_cast<uint64_t>(std::numeric_limits<int>::max())) Fail("integer out of range");
    return static_cast<int>(u);
  }
  if (!value_->is_number_integer()) Expected("an integer");
  const auto i = value_->get<int64_t>();
  if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) {
    Fail("integer out of range");
  }
  return static_cast<int>(i);
}

int JsonRef::IntIn(long long lo, long long hi) const {
  if (!value_->is_number_integer()) Expected("an integer");
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<uint64_t>();
    if (hi < 0 || u > static_cast<uint64_t>(hi) || (lo > 0 && u < static_cast<uint64_t>(lo))) Fail("expected an integer in " + range + ", got " + std::to_string(u));
    return static_cast<int>(u);
  }
  const auto i = value_->get<int64_t>();
  if (i < lo || i > hi) Fail("expected an integer in " + range + ", got " + std::to_string(i));
  return static_cast<int>(i);
}

bool JsonRef::Bool() const {
  if (!value_->is_boolean()) Expected("true or false");
  return value_->get<bool>();
}

std::string JsonRef::String() const {
  if (!value_->is_string()) Expected("a string");
  return value_->get<std::string>();
}

std::vector<double> JsonRef::Numbers(size_t n) const {
  const std::string expect = std::to_string(n) + " numbers";
  if (!value_->is_array()) Expected(expect);
  if (value_->size() != n) Fail("expected " + expect + ", got " + std::to_string(value_->size()));
  std::vector<double> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) out.push_back((*this)[i].Number());
  return out;
}

std::vector<int> JsonRef::Ints(size_t n) const {
  const std::string expect = std::to_string(n) + " integers";
  if (!value_->is_array()) Expected(expect);
  if (value_->size() != n) Fail("expected " + expect + ", got " + std::to_string(value_->size()));
  std::vector<int> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) out.push_back((*this)[i].Int());
  return out;
}

int ParseIdKey(const JsonRef& object, const std::string& key, const char* what) {
  bool ok = !key.empty() && key.size() <= 9;
  for (char c : key) ok = ok && std::isdigit(static_cast<unsigned char>(c));
  if (!ok) {
    object.Fail("key " + nlohmann::json(key).dump() + ": expected a non-negative integer " + what);
  }
  return std::stoi(key);
}

std::string FormatDouble(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("cannot write a non-finite number");
  return nlohmann::json(v).dump();
}

Eigen::Matrix3d ReadMat3(const JsonRef& ref) {
  const std::vector<double> v = ref.Numbers(9);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[r * 3 + c];
  return m;
}

Eigen::Vector3d ReadVec3(const JsonRef& ref, double scale) {
  const std::vector<double> v = ref.Numbers(3);
  return Eigen::Vector3d(v[0], v[1], v[2]) * scale;
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string UnknownKeyMessage(const std::string& key, const std::vector<std::string>& allowed) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& a : allowed) {
    const int d = EditDistance(key, a);
    if (d < best_d) best_d = d, best = a;
  }
  if (!best.empty() && (best_d <= 2 || 2 * best_d <= static_cast<int>(key.size())))
    return "unknown key (did you mean \"" + best + "\"?)";
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return "unknown key (valid keys: " + list + ")";
}

void JsonRef::ExpectKeys(const std::vector<std::string>& allowed) const {
  ExpectObject();
  for (const auto& [key, child] : Items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) child.Fail(UnknownKeyMessage(key, allowed));
}

nlohmann::json Mat3Json(const Eigen::Matrix3d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.push_back(m(r, c));
  return a;
}

nlohmann::json Vec3Json(const Eigen::Vector3d& v, double scale) {
  return nlohmann::json::array({v.x() * scale, v.y() * scale, v.z() * scale});
}

}  // namespace gtforge
