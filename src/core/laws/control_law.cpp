#include <halleyvs/control_law.h>

#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/laws.h>

namespace hvs {

std::vector<std::string> lawNames()
{
  return {"D", "C", "M", "G", "N", "K", "Ks", "Ki", "DLS", "LM", "KDLS", "KiDLS"};
}

std::unique_ptr<ControlLaw> makeLaw(const std::string &name, const LawParams &params)
{
  if (name == "D")
    return std::make_unique<LawD>(params);
  if (name == "C")
    return std::make_unique<LawC>(params);
  if (name == "M")
    return std::make_unique<LawM>(params);
  if (name == "G")
    return std::make_unique<LawGradient>(params);
  if (name == "N")
    return std::make_unique<LawNewton>(params);
  if (name == "K")
    return std::make_unique<LawK>(params);
  if (name == "Ks")
    return std::make_unique<LawKStar>(params);
  if (name == "Ki")
    return std::make_unique<LawKi>(params);
  if (name == "DLS")
    return std::make_unique<LawDLS>(params);
  if (name == "LM")
    return std::make_unique<LawLM>(params);
  if (name == "KDLS")
    return std::make_unique<LawKDLS>(params);
  if (name == "KiDLS")
    return std::make_unique<LawKiDLS>(params);
  std::string valid;
  for (const std::string &n : lawNames())
    valid += (valid.empty() ? "" : ", ") + n;
  throw Exception(vpException::badValue,
                  "hvs::makeLaw: unknown law name '" + excerpt(name) + "'; valid names are " + valid);
}

} // namespace hvs
