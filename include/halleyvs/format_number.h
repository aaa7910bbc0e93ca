/**
 * @file format_number.h
 * @brief How the library writes a number, in its error messages and in the CSV files of the simulation: locale
 *        independent, byte-identical for identical values.
 */
#pragma once

#include <string>

namespace hvs {

/// A double as text: 10 significant digits, shortest form, "0" for -0. Never called with non-finite values.
std::string formatNumber(double value);

} // namespace hvs
