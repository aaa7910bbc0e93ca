/**
 * @file exception.h
 * @brief The single exception type of halleyvs.
 */
#pragma once

#include <string>

#include <visp3/core/vpException.h>

namespace hvs {

/**
 * @brief Thrown on a broken contract: wrong sizes, non-finite input, Z <= 0, an unknown law name.
 *
 * It derives from vpException, so that ViSP code that already catches vpException sees it. The
 * message always names the offending value. Expected outcomes of a servo (a rank drop, a local
 * minimum, a divergence) are never reported through it: they are values in the results.
 */
class Exception : public vpException
{
public:
  /// `code` is one of vpException's generalExceptionEnum values (dimensionError, badValue, ...).
  Exception(int code, const std::string &message) : vpException(code, message) {}
  /// An exception with code vpException::badValue.
  explicit Exception(const std::string &message) : vpException(vpException::badValue, message) {}
};

} // namespace hvs
