#pragma once
// The text side of the controls and trajectory files: parsing through the archive's
// strict parser with the file named in every message, and writing a record per line.
#include <string>

#include "common/json_archive.hpp"
#include "common/result.hpp"

namespace sinew {

// parse_json_text with `source` (the file) in front of each message; a syntax error also
// says what the file should look like (`shape`), since a file that is not JSON at all is
// usually the wrong file (a CSV with a .json name) rather than a damaged one
Result<Json> parse_file_json(const std::string& text, const std::string& source, const std::string& shape);

// `j` as indented JSON in which every record stays on one line: an array of scalars, or an
// object of scalars and such arrays (a motor's controls, a state, a step's report), so a
// file of thousands of numbers reads a line per motor or per step rather than per number
std::string json_with_records_on_lines(const Json& j);

}  // namespace sinew
