#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "munes/core/error.hpp"
#include "munes/io/pcd.hpp"
#include "pcd_field_type.hpp"

namespace munes::io {

namespace {

/// Rounds and saturates so that out-of-range values cannot wrap around.
template <typename T>
T convert_to(double value) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(value);
  } else {
    if (std::isnan(value)) return T{0};
    const double lo = static_cast<double>(std::numeric_limits<T>::lowest());
    const double hi = static_cast<double>(std::numeric_limits<T>::max());
    const double r = std::round(value);
    if (r <= lo) return std::numeric_limits<T>::lowest();
    if (r >= hi) return std::numeric_limits<T>::max();
    return static_cast<T>(r);
  }
}

}  // namespace

std::size_t PcdCloud::add_field(const std::string& name, char type, int size, int count) {
  detail::with_field_type(type, size, [](auto) { return 0; });  // validates the pair
  if (count < 1) throw InputError("PCD field '" + name + "' has COUNT " + std::to_string(count));
  if (find(name) && name != "_") throw InputError("PCD field '" + name + "' appears twice");
  PcdField field{name, type, size, count, point_step_};
  const std::size_t old_step = point_step_;
  point_step_ += static_cast<std::size_t>(size) * count;
  fields_.push_back(field);
  if (points_ > 0) {  // repack: the new field goes at the end of each point
    std::vector<std::uint8_t> packed(points_ * point_step_, 0);
    for (std::size_t i = 0; i < points_; ++i)
      std::memcpy(packed.data() + i * point_step_, data_.data() + i * old_step, old_step);
    data_ = std::move(packed);
  }
  return fields_.size() - 1;
}

void PcdCloud::resize(std::size_t points) {
  points_ = points;
  data_.resize(points * point_step_, 0);
  width = points;
  height = 1;
}

std::optional<std::size_t> PcdCloud::find(std::string_view name) const {
  for (std::size_t k = 0; k < fields_.size(); ++k)
    if (fields_[k].name == name) return k;
  return std::nullopt;
}

double PcdCloud::get(std::size_t point, std::size_t field, int element) const {
  const PcdField& f = fields_.at(field);
  const std::uint8_t* p = data_.data() + point * point_step_ + f.offset + element * f.size;
  return detail::with_field_type(f.type, f.size, [p](auto tag) {
    decltype(tag) v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  });
}

void PcdCloud::set(std::size_t point, std::size_t field, double value, int element) {
  const PcdField& f = fields_.at(field);
  std::uint8_t* p = data_.data() + point * point_step_ + f.offset + element * f.size;
  detail::with_field_type(f.type, f.size, [p, value](auto tag) {
    const auto v = convert_to<decltype(tag)>(value);
    std::memcpy(p, &v, sizeof v);
    return 0;
  });
}

}  // namespace munes::io
