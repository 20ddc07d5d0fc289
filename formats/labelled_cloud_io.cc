#include "formats/labelled_cloud_io.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "formats/ply_reader.h"

namespace gtforge {

LabelledCloud ReadLabelledPly(const std::filesystem::path& path, const std::string& instance_property,
                              const std::string& label_property) {
  const PlyData ply = ReadPlyData(path);
  const PlyData::Element* v = ply.Find("vertex");
  if (!v) throw std::runtime_error(path.string() + ": no vertex element");
  if (v->count == 0) throw std::runtime_error(path.string() + ": the vertex element is empty (no points)");
  auto column = [&](const std::string& name, const char* role) -> const std::vector<double>& {
    auto it = v->scalars.find(name);
    if (it != v->scalars.end()) return it->second;
    std::string have;
    for (const auto& kv : v->scalars) have += (have.empty() ? "" : ", ") + kv.first;
    throw std::runtime_error(path.string() + ": vertex element has no " + role + " property '" + name +
                             "' (vertex properties: " + have + ")");
  };
  const std::vector<double>& x = column("x", "coordinate");
  const std::vector<double>& y = column("y", "coordinate");
  const std::vector<double>& z = column("z", "coordinate");
  const std::vector<double>& ins = column(instance_property, "instance");
  const std::vector<double>& lab = column(label_property, "label");
  auto integral = [&](const std::vector<double>& c, const std::string& name, size_t i) {
    const double d = c[i];
    if (!(std::isfinite(d) && std::floor(d) == d && std::abs(d) < 9.2e18)) {
      std::ostringstream s;
      s << path.string() << ": vertex " << i << ": property '" << name << "' = " << d << " is not an integer";
      throw std::runtime_error(s.str());
    }
    return static_cast<long long>(d);
  };
  LabelledCloud cloud;
  const size_t n = v->count;
  cloud.points.resize(n);
  cloud.instance.resize(n);
  cloud.label.resize(n);
  for (size_t i = 0; i < n; ++i) {
    cloud.points[i] = {x[i], y[i], z[i]};
    if (!cloud.points[i].allFinite())
      throw std::runtime_error(path.string() + ": vertex " + std::to_string(i) + ": x y z not finite");
    cloud.instance[i] = integral(ins, instance_property, i);
    cloud.label[i] = integral(lab, label_property, i);
  }
  return cloud;
}

}  // namespace gtforge
