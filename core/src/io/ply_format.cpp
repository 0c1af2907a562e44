#include "io/ply_format.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include "cine/assert.h"

namespace cine::ply {
namespace {

constexpr size_t kMaxHeaderBytes = 1 << 20;  // a real header is a few kB
constexpr size_t kBufferBytes = 1 << 20;

Result<Type> parse_type(const std::string& s) {
  static const std::map<std::string, Type> table = {
      {"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
      {"short", Type::i16},  {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
      {"int", Type::i32},    {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
      {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64}};
  auto it = table.find(s);
  if (it == table.end()) return Error{"unknown property type '" + s + "'"};
  return it->second;
}

bool is_integer(Type t) { return t != Type::f32 && t != Type::f64; }

// a * b + c with overflow detection.
bool mul_add(uint64_t a, uint64_t b, uint64_t c, uint64_t& out) {
  uint64_t m = 0;
  if (__builtin_mul_overflow(a, b, &m)) return false;
  return !__builtin_add_overflow(m, c, &out);
}

}  // namespace

int type_size(Type t) {
  switch (t) {
    case Type::i8: case Type::u8: return 1;
    case Type::i16: case Type::u16: return 2;
    case Type::i32: case Type::u32: case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 0;
}

const char* type_name(Type t) {
  switch (t) {
    case Type::i8: return "char";
    case Type::u8: return "uchar";
    case Type::i16: return "short";
    case Type::u16: return "ushort";
    case Type::i32: return "int";
    case Type::u32: return "uint";
    case Type::f32: return "float";
    case Type::f64: return "double";
  }
  return "?";
}

const char* encoding_name(Encoding e) {
  switch (e) {
    case Encoding::ascii: return "ascii";
    case Encoding::binary_little_endian: return "binary_little_endian";
    case Encoding::binary_big_endian: return "binary_big_endian";
  }
  return "?";
}

int Element::find(const std::string& property) const {
  for (size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == property) return int(i);
  return -1;
}

int Header::find(const std::string& element) const {
  for (size_t i = 0; i < elements.size(); ++i)
    if (elements[i].name == element) return int(i);
  return -1;
}

namespace {

// The header's lines, read byte by byte and bounded, so a binary file without end_header cannot
// make us read gigabytes into one "line".
struct HeaderLines {
  std::istream& in;
  size_t total = 0;  // bytes read
  int line_no = 0;
  bool next(std::string& out) {
    out.clear();
    char c;
    while (in.get(c)) {
      if (++total > kMaxHeaderBytes) return false;
      if (c == '\n') {
        if (!out.empty() && out.back() == '\r') out.pop_back();
        ++line_no;
        return true;
      }
      out.push_back(c);
    }
    return false;
  }
};

// "format ascii|binary_little_endian|binary_big_endian VERSION"
Status parse_format(std::istringstream& ls, const std::string& where, Header& h) {
  std::string f, version;
  ls >> f >> version;
  if (f == "ascii") h.encoding = Encoding::ascii;
  else if (f == "binary_little_endian") h.encoding = Encoding::binary_little_endian;
  else if (f == "binary_big_endian") h.encoding = Encoding::binary_big_endian;
  else return fail(where, "unknown format '", f, "' (expected ascii, binary_little_endian or binary_big_endian)");
  return ok_status();
}

// "element NAME COUNT"
Status parse_element(std::istringstream& ls, const std::string& where, int line_no, Header& h) {
  Element e;
  std::string count;
  ls >> e.name >> count;
  if (e.name.empty()) return fail(where, "'element' without a name");
  auto [ptr, ec] = std::from_chars(count.data(), count.data() + count.size(), e.count);
  if (count.empty() || ec != std::errc() || ptr != count.data() + count.size())
    return fail(where, "element '", e.name, "' count '", count, "' is not a non-negative integer");
  if (h.find(e.name) >= 0) return fail(where, "element '", e.name, "' is declared twice");
  e.header_line = line_no;
  h.elements.push_back(std::move(e));
  return ok_status();
}

// "property TYPE NAME" or "property list COUNT_TYPE ITEM_TYPE NAME", of the last element.
Status parse_property(std::istringstream& ls, const std::string& where, int line_no, Header& h) {
  if (h.elements.empty()) return fail(where, "'property' before any 'element'");
  Element& e = h.elements.back();
  Property p;
  p.header_line = line_no;
  std::string type;
  ls >> type;
  if (type == "list") {
    std::string count_type, item_type;
    ls >> count_type >> item_type;
    auto ct = parse_type(count_type);
    if (!ct) return fail(where, ct.message());
    if (!is_integer(*ct)) return fail(where, "list length type '", count_type, "' is not an integer type");
    auto it = parse_type(item_type);
    if (!it) return fail(where, it.message());
    p.is_list = true;
    p.count_type = *ct;
    p.type = *it;
    e.has_list = true;
  } else {
    auto t = parse_type(type);
    if (!t) return fail(where, t.message());
    p.type = *t;
    p.offset = e.record_size;
    e.record_size += size_t(type_size(*t));
  }
  ls >> p.name;
  if (p.name.empty()) return fail(where, "property without a name");
  if (e.find(p.name) >= 0) return fail(where, "property '", p.name, "' of element '", e.name, "' is declared twice");
  e.properties.push_back(std::move(p));
  return ok_status();
}

// A lower bound of the data size the header promises, against what the file holds: a header
// claiming more rows than the file can have is refused before anything is allocated for them.
Status check_data_fits(const std::string& file, const Header& h) {
  const uint64_t available = h.file_size > h.data_offset ? h.file_size - h.data_offset : 0;
  uint64_t needed = 0;
  for (const Element& e : h.elements) {
    uint64_t per_row = 0;
    for (const Property& p : e.properties) {
      if (h.encoding == Encoding::ascii) per_row += 2;  // at least one character and a separator
      else per_row += uint64_t(type_size(p.is_list ? p.count_type : p.type));
    }
    uint64_t total_needed = 0;
    if (!mul_add(e.count, per_row, needed, total_needed))
      return fail(file, ": header line ", e.header_line, ": element '", e.name, "' promises ", e.count,
                  " rows, more than any file can hold");
    if (total_needed - (h.encoding == Encoding::ascii && total_needed > 0 ? 1 : 0) > available)
      return fail(file, ": byte ", h.file_size, ": file is truncated or its header is corrupt: element '", e.name,
                  "' (header line ", e.header_line, ") promises ", e.count, " rows, which need at least ",
                  total_needed, " bytes of data, but the file ends ", available, " bytes after the header");
    needed = total_needed;
  }
  return ok_status();
}

}  // namespace

Result<Header> parse_header(const std::string& file, std::istream& in, uint64_t file_size) {
  Header h;
  HeaderLines lines{in};
  std::string line;
  bool have_format = false;
  if (!lines.next(line) || line != "ply") return fail(file, ": not a PLY file (it does not start with the line 'ply')");
  while (true) {
    if (!lines.next(line)) {
      if (lines.total > kMaxHeaderBytes)
        return fail(file, ": PLY header has no 'end_header' in its first ", kMaxHeaderBytes, " bytes");
      return fail(file, ": PLY header is not terminated by 'end_header' (file ends at byte ", lines.total, ")");
    }
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    const std::string where = file + ": header line " + std::to_string(lines.line_no) + ": ";
    Status st = ok_status();
    if (word == "end_header") break;
    if (word == "format") st = parse_format(ls, where, h), have_format = true;
    else if (word == "element") st = parse_element(ls, where, lines.line_no, h);
    else if (word == "property") st = parse_property(ls, where, lines.line_no, h);
    else if (word != "comment" && word != "obj_info" && !word.empty())
      return fail(where, "unexpected '", word, "' (expected element, property, comment or end_header)");
    if (!st) return st.error();
  }
  if (!have_format) return fail(file, ": PLY header has no 'format' line");
  h.data_offset = lines.total;
  h.header_lines = lines.line_no;
  h.file_size = file_size;
  if (auto st = check_data_fits(file, h); !st) return st.error();
  return h;
}

DataReader::DataReader(const std::string& file, std::istream& in, const Header& header)
    : file_(file), in_(in), encoding_(header.encoding),
      swap_((header.encoding == Encoding::binary_big_endian) != (std::endian::native == std::endian::big)),
      buf_(size_t(std::min<uint64_t>(kBufferBytes, header.file_size - std::min(header.file_size, header.data_offset) + 16))),
      consumed_(header.data_offset), line_(uint64_t(header.header_lines) + 1) {
  in_.clear();
  in_.seekg(std::streamoff(header.data_offset));
}

bool DataReader::fill(size_t need) {
  if (end_ - pos_ >= need) return true;
  // Move the unread tail to the front and top the buffer up.
  std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
  consumed_ += pos_;
  end_ -= pos_;
  pos_ = 0;
  if (buf_.size() < need) buf_.resize(need);
  while (end_ < need && in_) {
    in_.read(buf_.data() + end_, std::streamsize(buf_.size() - end_));
    end_ += size_t(in_.gcount());
  }
  return end_ >= need;
}

Status DataReader::truncated(const Element& element, uint64_t row, const std::string& what) {
  if (encoding_ == Encoding::ascii)
    return fail(file_, ": line ", line_, ": file ends inside element '", element.name, "' at row ", row, " of ",
                element.count, " (", what, ")");
  return fail(file_, ": byte ", offset() + (end_ - pos_), ": file is truncated inside element '", element.name,
              "' at row ", row, " of ", element.count, " (", what, ")");
}

double decode(Type t, const char* p, bool swap) {
  unsigned char b[8];
  const int n = type_size(t);
  std::memcpy(b, p, size_t(n));
  if (swap) std::reverse(b, b + n);
  switch (t) {
    case Type::i8: { int8_t v; std::memcpy(&v, b, 1); return v; }
    case Type::u8: { uint8_t v; std::memcpy(&v, b, 1); return v; }
    case Type::i16: { int16_t v; std::memcpy(&v, b, 2); return v; }
    case Type::u16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
    case Type::i32: { int32_t v; std::memcpy(&v, b, 4); return v; }
    case Type::u32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
    case Type::f32: { float v; std::memcpy(&v, b, 4); return v; }
    case Type::f64: { double v; std::memcpy(&v, b, 8); return v; }
  }
  return 0;
}

bool DataReader::read_binary(Type t, double& value) {
  const size_t n = size_t(type_size(t));
  if (!fill(n)) return false;
  value = decode(t, buf_.data() + pos_, swap_);
  pos_ += n;
  return true;
}

Status DataReader::read_raw(const Element& element,
                            const std::function<Status(const char* records, size_t count, uint64_t first_row)>& on_block) {
  CINE_ASSERT(encoding_ != Encoding::ascii && !element.has_list);
  const size_t rs = element.record_size;
  if (rs == 0) return element.count ? on_block(buf_.data(), size_t(element.count), 0) : ok_status();
  const size_t per_block = std::max<size_t>(1, buf_.size() / rs);
  for (uint64_t row = 0; row < element.count;) {
    const size_t want = size_t(std::min<uint64_t>(per_block, element.count - row));
    fill(want * rs);  // stops short at the end of the file
    const size_t have = std::min(want, (end_ - pos_) / rs);
    if (have == 0)
      return truncated(element, row, std::to_string(element.count) + " rows of " + std::to_string(rs) + " bytes expected");
    Status s = on_block(buf_.data() + pos_, have, row);
    if (!s) return s;
    pos_ += have * rs;
    row += have;
  }
  return ok_status();
}

Status DataReader::next_token(const Element& element, uint64_t row, const Property& p, double& value,
                              bool first_in_row) {
  // Skip whitespace. A row is one line: its first value may follow newlines, the others may not.
  while (true) {
    if (!fill(1)) return truncated(element, row, "expected property '" + p.name + "'");
    const char c = buf_[pos_];
    if (c == '\n') {
      if (!first_in_row)
        return fail(file_, ": line ", line_, ": element '", element.name, "' row ", row,
                    ": line ends before property '", p.name, "' (fewer values than properties)");
      ++line_;
    }
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') break;
    ++pos_;
  }
  std::string tok;
  while (fill(1)) {
    const char c = buf_[pos_];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') break;
    tok.push_back(c);
    ++pos_;
    if (tok.size() > 64) break;
  }
  char* end = nullptr;
  if (p.type == Type::f32 && !p.is_list) value = double(std::strtof(tok.c_str(), &end));
  else value = std::strtod(tok.c_str(), &end);
  if (end == tok.c_str() || *end)
    return fail(file_, ": line ", line_, ": element '", element.name, "' row ", row, ": property '", p.name, "' is '",
                tok.substr(0, 64), "', expected a number");
  return ok_status();
}

Status DataReader::end_row(const Element& element, uint64_t row) {
  while (fill(1)) {
    const char c = buf_[pos_];
    if (c == '\n') return ok_status();
    if (c != ' ' && c != '\t' && c != '\r')
      return fail(file_, ": line ", line_, ": element '", element.name, "' row ", row, " has more values than its ",
                  element.properties.size(), " properties");
    ++pos_;
  }
  return ok_status();  // end of file
}

Status DataReader::read_element(const Element& element,
                                const std::function<Status(uint64_t row, const double* values)>& on_row) {
  if (element.has_list) return fail(file_, ": element '", element.name, "' has list properties and cannot be read as a table");
  const size_t np = element.properties.size();
  std::vector<double> values(np);
  if (encoding_ == Encoding::ascii) {
    for (uint64_t row = 0; row < element.count; ++row) {
      for (size_t p = 0; p < np; ++p) {
        Status s = next_token(element, row, element.properties[p], values[p], p == 0);
        if (!s) return s;
      }
      Status e = end_row(element, row);
      if (!e) return e;
      Status s = on_row(row, values.data());
      if (!s) return s;
    }
    return ok_status();
  }
  return read_raw(element, [&](const char* records, size_t count, uint64_t first_row) -> Status {
    for (size_t j = 0; j < count; ++j) {
      const char* rec = records + j * element.record_size;
      for (size_t p = 0; p < np; ++p) values[p] = decode(element.properties[p].type, rec + element.properties[p].offset, swap_);
      Status s = on_row(first_row + j, values.data());
      if (!s) return s;
    }
    return ok_status();
  });
}

Status DataReader::skip_element(const Element& element) {
  if (encoding_ == Encoding::ascii) {
    double v = 0;
    for (uint64_t row = 0; row < element.count; ++row) {
      bool first = true;
      for (const Property& p : element.properties) {
        if (!p.is_list) {
          Status s = next_token(element, row, p, v, first);
          if (!s) return s;
          first = false;
          continue;
        }
        Property len = p;
        len.name = p.name + " (list length)";
        len.is_list = false;
        len.type = p.count_type;
        Status s = next_token(element, row, len, v, first);
        if (!s) return s;
        first = false;
        if (!(v >= 0) || v != std::floor(v) || v > 4294967295.0)
          return fail(file_, ": line ", line_, ": element '", element.name, "' row ", row, ": list '", p.name,
                      "' has length ", v);
        const uint64_t length = uint64_t(v);
        for (uint64_t k = 0; k < length; ++k) {
          Status si = next_token(element, row, p, v, false);
          if (!si) return si;
        }
      }
      Status e = end_row(element, row);
      if (!e) return e;
    }
    return ok_status();
  }
  if (!element.has_list) {
    // Skip whole records without decoding them.
    for (uint64_t row = 0; row < element.count; ++row) {
      if (!fill(element.record_size))
        return truncated(element, row, std::to_string(element.count) + " rows of " + std::to_string(element.record_size) + " bytes expected");
      pos_ += element.record_size;
    }
    return ok_status();
  }
  for (uint64_t row = 0; row < element.count; ++row)
    for (const Property& p : element.properties) {
      double v = 0;
      if (!p.is_list) {
        if (!read_binary(p.type, v)) return truncated(element, row, "expected property '" + p.name + "'");
        continue;
      }
      if (!read_binary(p.count_type, v)) return truncated(element, row, "expected the length of list '" + p.name + "'");
      if (v < 0) return fail(file_, ": byte ", offset(), ": element '", element.name, "' row ", row, ": list '", p.name, "' has negative length ", v);
      // Skip the items a buffer at a time: a corrupt length must not make us allocate it.
      for (uint64_t left = uint64_t(v) * uint64_t(type_size(p.type)); left > 0;) {
        if (!fill(1)) return truncated(element, row, "list '" + p.name + "' of " + std::to_string(uint64_t(v)) + " items");
        const size_t step = size_t(std::min<uint64_t>(left, end_ - pos_));
        pos_ += step;
        left -= step;
      }
    }
  return ok_status();
}

}  // namespace cine::ply

