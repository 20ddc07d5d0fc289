// A training sample as named plain arrays (C order) with their shapes: what encoders produce and
// what the C++ API, the Python module (numpy, moved without a copy) and `gtforge sample` (npy)
// hand out. Names and shapes of each encoder are documented beside it (libdata/imvoxel_encoder.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace gtforge {

struct BatchArray {
  using Data = std::variant<std::vector<uint8_t>, std::vector<uint16_t>, std::vector<int32_t>, std::vector<float>>;
  std::string name;
  std::vector<size_t> shape;
  Data data;

  size_t size() const {
    size_t n = 1;
    for (size_t d : shape) n *= d;
    return n;
  }
  size_t stored() const {
    return std::visit([](const auto& v) { return v.size(); }, data);
  }
};

struct Batch {
  std::vector<BatchArray> arrays;
  std::vector<std::pair<std::string, std::string>> info;  // e.g. ("scene", "scene0000_00")

  template <typename T>
  void Add(std::string name, std::vector<size_t> shape, std::vector<T> values) {
    BatchArray a{std::move(name), std::move(shape), std::move(values)};
    if (a.size() != a.stored()) throw std::logic_error("batch array " + a.name + ": shape and data disagree");
    arrays.push_back(std::move(a));
  }
  const BatchArray* Find(const std::string& name) const {
    for (const BatchArray& a : arrays)
      if (a.name == name) return &a;
    return nullptr;
  }
  template <typename T>
  const std::vector<T>& Get(const std::string& name) const {
    const BatchArray* a = Find(name);
    if (!a) throw std::out_of_range("batch has no array " + name);
    return std::get<std::vector<T>>(a->data);
  }
};

}  // namespace gtforge
