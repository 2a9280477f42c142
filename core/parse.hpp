#pragma once
// Strict parsing of numbers and comma-separated lists given on the command line.
#include <string>
#include <vector>

namespace trotlab {

/// Parses a finite double; `what` names the value in the error message ("--fs").
double parseDouble(const std::string& what, const std::string& text);

/// Parses a whole number within [lo, hi]: "is not an integer" for 1.5 or text, "is outside
/// the allowed range" for a whole number beyond the bounds (never a wrapped value).
int parseInteger(const std::string& what, const std::string& text, int lo, int hi);

/// Parses "a,b,c" into finite doubles; if expected > 0 the count must match. With
/// `max_abs` > 0 every value must satisfy |x| <= max_abs (InputError naming the item).
std::vector<double> parseDoubleList(const std::string& what, const std::string& text,
                                    std::size_t expected = 0, double max_abs = 0.0);

}  // namespace trotlab
