#include <halleyvs/format_number.h>

#include <charconv>

namespace hvs {

std::string formatNumber(double value)
{
  if (value == 0.0)
    return "0";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::general, 10);
  return std::string(buf, res.ptr); // as printf("%.10g"): no trailing zeros
}

} // namespace hvs
