#pragma once
// Reading JSON input files with errors that name the file and the JSON pointer of the bad value,
// e.g. "transforms_train.json: /frames/3/transform_matrix: expected a 4x4 array of numbers".
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cine/result.h"

namespace cine::json_file {

using Json = nlohmann::json;

// Parses the file; a syntax error names the byte offset (and line/column where nlohmann gives it).
Result<Json> read(const std::filesystem::path& path);

// Where a value is: the file and its JSON pointer ("" for the root).
struct Where {
  std::string file;
  std::string pointer;
  Where operator/(const std::string& key) const { return {file, pointer + "/" + key}; }
  Where operator/(size_t index) const { return {file, pointer + "/" + std::to_string(index)}; }
  Error error(const std::string& what) const { return Error{file + ": " + (pointer.empty() ? "/" : pointer) + ": " + what}; }
};

// obj[key] as a finite number; absent -> nullopt; present with another type -> error.
Result<std::optional<double>> optional_number(const Json& obj, const Where& where, const std::string& key);
Result<double> number(const Json& obj, const Where& where, const std::string& key);
Result<std::string> string(const Json& obj, const Where& where, const std::string& key);

}  // namespace cine::json_file
