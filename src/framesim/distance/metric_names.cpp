// Names of the distance enums as they appear in scene files ("compliance", "fast_marching").
#include "framesim/distance/metric.hpp"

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
  for (Metric m : {Metric::EUCLIDEAN, Metric::COMPLIANCE})
    if (name == to_string(m)) {
      out = m;
      return true;
    }
  return false;
}

bool parse_method(std::string_view name, Method& out) {
  for (Method m : {Method::DIJKSTRA, Method::FAST_MARCHING})
    if (name == to_string(m)) {
      out = m;
      return true;
    }
  return false;
}

} // namespace framesim::distance
