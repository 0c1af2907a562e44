#pragma once
// Generic PLY container (internal to cine_core): the header's elements and properties, and a
// reader that walks the data section element by element. The 3DGS reader (ply.cpp) and the
// PlayCanvas compressed reader (compressed_ply.cpp) both build on it.
#include <cstdint>
#include <functional>
#include <istream>
#include <string>
#include <vector>

#include "cine/result.h"

namespace cine::ply {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };
int type_size(Type t);
const char* type_name(Type t);

enum class Encoding { ascii, binary_little_endian, binary_big_endian };
const char* encoding_name(Encoding e);

// One binary value of type t at p, in file byte order (swap: reverse the bytes), as double (exact).
double decode(Type t, const char* p, bool swap);

struct Property {
  std::string name;
  Type type = Type::f32;          // the value type (the item type for a list)
  bool is_list = false;
  Type count_type = Type::u8;     // list length type, when is_list
  size_t offset = 0;              // byte offset in a binary record (fixed-size elements only)
  int header_line = 0;            // for messages
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  bool has_list = false;
  size_t record_size = 0;         // bytes per binary row when !has_list
  int header_line = 0;

  int find(const std::string& property) const;  // index or -1
};

struct Header {
  Encoding encoding = Encoding::binary_little_endian;
  std::vector<Element> elements;
  uint64_t data_offset = 0;       // byte offset of the first data byte
  int header_lines = 0;           // lines up to and including end_header
  uint64_t file_size = 0;

  int find(const std::string& element) const;  // index or -1
};

// Parses the header from the start of `in`; leaves `in` at the first data byte. Checks that the
// elements the header promises can fit in a file of file_size bytes, so nothing absurd is allocated.
Result<Header> parse_header(const std::string& file, std::istream& in, uint64_t file_size);

// Walks the data section in order. Every element must be either read or skipped, in file order.
class DataReader {
 public:
  DataReader(const std::string& file, std::istream& in, const Header& header);

  // Calls on_row(row, values) for each row of a fixed-size element (no list properties), values
  // being the row's properties in header order, converted to double exactly (ASCII floats are
  // parsed with float precision when the property is float, so a value round-trips bit-exactly).
  Status read_element(const Element& element,
                      const std::function<Status(uint64_t row, const double* values)>& on_row);
  // Binary fixed-size elements only: hands out the raw records, many rows at a time, in order.
  Status read_raw(const Element& element,
                  const std::function<Status(const char* records, size_t count, uint64_t first_row)>& on_block);
  bool swaps_bytes() const { return swap_; }
  // Skips an element's data (list properties included).
  Status skip_element(const Element& element);

 private:
  bool fill(size_t need);  // makes at least `need` bytes available in buf_; false at end of file
  Status truncated(const Element& element, uint64_t row, const std::string& what);
  Status next_token(const Element& element, uint64_t row, const Property& p, double& value, bool first_in_row);
  Status end_row(const Element& element, uint64_t row);  // ASCII: nothing but spaces may follow a row
  bool read_binary(Type t, double& value);
  uint64_t offset() const { return consumed_ + pos_; }

  std::string file_;
  std::istream& in_;
  Encoding encoding_;
  bool swap_;
  std::vector<char> buf_;
  size_t pos_ = 0, end_ = 0;  // valid bytes are buf_[pos_, end_)
  uint64_t consumed_ = 0;     // file offset of buf_[0]
  uint64_t line_ = 0;         // ASCII: current line (1-based, counted in the whole file)
};

}  // namespace cine::ply
