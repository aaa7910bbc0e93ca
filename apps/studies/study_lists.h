// What the studies share to read their lists and summarise their samples.
#pragma once

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace hvs_studies {

/// "0.1,0.25,0.5" as numbers (std::atof of each comma-separated item).
inline std::vector<double> parseList(const std::string &text)
{
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    out.push_back(std::atof(item.c_str()));
  return out;
}

/// The root mean square of v (NaN when v is empty).
inline double rms(const std::vector<double> &v)
{
  double s = 0.0;
  for (double x : v)
    s += x * x;
  return v.empty() ? NAN : std::sqrt(s / static_cast<double>(v.size()));
}

} // namespace hvs_studies
