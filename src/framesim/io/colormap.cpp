#include "framesim/io/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace framesim::io {
namespace {

// viridis at t = 0, 1/8, ..., 1 (matplotlib's _viridis_data, rounded to 8 bits).
constexpr std::array<Rgb, 9> VIRIDIS = {{{68, 1, 84},
                                         {72, 40, 120},
                                         {62, 73, 137},
                                         {49, 104, 142},
                                         {38, 130, 142},
                                         {31, 158, 137},
                                         {53, 183, 121},
                                         {110, 206, 88},
                                         {253, 231, 37}}};

// Tableau 10 (Tableau's 2016 default categorical palette).
constexpr std::array<Rgb, 10> TABLEAU = {{{78, 121, 167},
                                          {242, 142, 43},
                                          {225, 87, 89},
                                          {118, 183, 178},
                                          {89, 161, 79},
                                          {237, 201, 72},
                                          {176, 122, 161},
                                          {255, 157, 167},
                                          {156, 117, 95},
                                          {186, 176, 172}}};

std::uint8_t to_byte(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Rgb from_hsv(double h, double s, double v) {
  const double c = v * s;
  const double hp = h * 6.0;
  const double x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp) % 6) {
  case 0:
    r = c, g = x;
    break;
  case 1:
    r = x, g = c;
    break;
  case 2:
    g = c, b = x;
    break;
  case 3:
    g = x, b = c;
    break;
  case 4:
    r = x, b = c;
    break;
  default:
    r = c, b = x;
    break;
  }
  const double m = v - c;
  return {to_byte(255.0 * (r + m)), to_byte(255.0 * (g + m)), to_byte(255.0 * (b + m))};
}

} // namespace

Rgb viridis(double t) {
  if (std::isnan(t))
    return {255, 0, 255};
  const double x = std::clamp(t, 0.0, 1.0) * static_cast<double>(VIRIDIS.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), VIRIDIS.size() - 2);
  const double f = x - static_cast<double>(i);
  const Rgb a = VIRIDIS[i];
  const Rgb b = VIRIDIS[i + 1];
  return {to_byte(a.r + f * (b.r - a.r)), to_byte(a.g + f * (b.g - a.g)), to_byte(a.b + f * (b.b - a.b))};
}

Rgb categorical(std::int64_t label) {
  if (label < 0)
    return {128, 128, 128};
  if (label < static_cast<std::int64_t>(TABLEAU.size()))
    return TABLEAU[static_cast<std::size_t>(label)];
  const std::uint64_t h = splitmix64(static_cast<std::uint64_t>(label));
  const double hue = static_cast<double>(h & 0xffff) / 65536.0;
  const double saturation = 0.45 + 0.4 * static_cast<double>((h >> 16) & 0xff) / 255.0;
  const double value = 0.65 + 0.3 * static_cast<double>((h >> 24) & 0xff) / 255.0;
  return from_hsv(hue, saturation, value);
}

double normalise(double value, double lo, double hi, bool log_scale) {
  if (std::isnan(value))
    return value;
  if (log_scale) {
    if (value <= 0.0)
      return 0.0;
    value = std::log10(value);
    lo = std::log10(lo);
    hi = std::log10(hi);
  }
  if (!(hi > lo))
    return 0.5;
  return std::clamp((value - lo) / (hi - lo), 0.0, 1.0);
}

} // namespace framesim::io
