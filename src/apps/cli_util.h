#pragma once

// Helpers shared by the vantage subcommands: argument pre-processing and flag checks.

#include <string>
#include <vector>

namespace vantage::cli {

/// Rewrites "--flag -1,2,0" as "--flag=-1,2,0" for the value-taking flags listed, so that values
/// starting with a minus sign are not taken for options.
std::vector<std::string> JoinNegativeValues(int argc, char** argv,
                                            const std::vector<std::string>& value_flags);

/// Parses "a,b,c" into exactly `count` finite numbers.
/// @throws InputError naming `flag` and the text when it does not parse.
std::vector<double> ParseNumberList(const std::string& text, size_t count, const std::string& flag);

}  // namespace vantage::cli
