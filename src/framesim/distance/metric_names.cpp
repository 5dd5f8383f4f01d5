// Names of the distance enums as they appear in scene files ("compliance", "fast_marching").
#include "framesim/distance/metric.hpp"

#include "framesim/core/parse_name.hpp"

namespace framesim::distance {

std::string_view to_string(Metric metric) {
  switch (metric) {
  case Metric::EUCLIDEAN:
    return "euclidean";
  case Metric::COMPLIANCE:
    return "compliance";
  }
  return "unknown";
}

std::string_view to_string(Method method) {
  switch (method) {
  case Method::DIJKSTRA:
    return "dijkstra";
  case Method::FAST_MARCHING:
    return "fast_marching";
  }
  return "unknown";
}

bool parse_metric(std::string_view name, Metric& out) {
  static constexpr Metric ALL_METRIC[] = {Metric::EUCLIDEAN, Metric::COMPLIANCE};
  return parse_name<Metric>(name, ALL_METRIC, out);
}

bool parse_method(std::string_view name, Method& out) {
  static constexpr Method ALL_METHOD[] = {Method::DIJKSTRA, Method::FAST_MARCHING};
  return parse_name<Method>(name, ALL_METHOD, out);
}

} // namespace framesim::distance
