#pragma once
// Strict parsing of numbers and comma-separated lists given on the command line.
#include <string>
#include <vector>

namespace trotlab {

/// Parses a finite double; `what` names the value in the error message ("--fs").
double parseDouble(const std::string& what, const std::string& text);

/// Parses "a,b,c" into finite doubles; if expected > 0 the count must match.
std::vector<double> parseDoubleList(const std::string& what, const std::string& text,
                                    std::size_t expected = 0);

}  // namespace trotlab
