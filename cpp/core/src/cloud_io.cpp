// SPDX-License-Identifier: Apache-2.0
// Point-cloud files through PCL's readers and writers. PCL types stay inside this file. PCL's
// readers trust their headers (null dereferences, double frees and header-sized allocations on
// malformed files), so every header is checked here first, against the file's size too, and PCL
// reads only files whose body can hold what the header claims.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "agronav/core/io.hpp"
#include "agronav/core/util.hpp"

namespace agronav {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("cloud file '" + path + "': " + what);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string lower_extension(const std::string& path) {
  return lower(fs::path(path).extension().string());
}

std::uintmax_t checked_size(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (!fs::is_regular_file(path, ec)) fail(path, "not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot be read: " + ec.message());
  if (size == 0) fail(path, "empty file");
  return size;
}

std::vector<std::string> tokens_of(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// A header integer: decimal digits only, at most `max`.
std::uint64_t header_uint(const std::string& path, const std::string& key, const std::string& text,
                          std::uint64_t max) {
  std::uint64_t v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || v > max) {
    fail(path, key + " '" + text + "' is not an integer in [0, " + std::to_string(max) + "]");
  }
  return v;
}

// Lines of a text header up to and including the line starting with `last` (lower case), with
// the byte offset just past it. Headers are small: more than 1 MiB of them is not a cloud file.
struct HeaderLines {
  std::vector<std::vector<std::string>> lines;  ///< tokens of each non-comment line
  std::uint64_t body_offset = 0;                ///< first byte after the header
};

// With `blank_ends`, a line of white space only (not empty) is refused: PCL's PCD reader skips
// empty lines but ends its header at such a line, and then reads the body with no fields.
HeaderLines read_header_lines(const std::string& path, std::ifstream& in, const std::string& last,
                              bool blank_ends = false) {
  constexpr std::uint64_t kMaxHeaderBytes = 1 << 20;
  HeaderLines h;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    h.body_offset += line.size() + (in.eof() ? 0 : 1);
    if (h.body_offset > kMaxHeaderBytes) fail(path, "no end of the header in its first 1 MiB");
    const auto t = tokens_of(line);
    if (blank_ends && t.empty() && !line.empty()) {
      fail(path, "malformed: header line " + std::to_string(line_no) +
                     " holds only white space (PCL ends the header there)");
    }
    if (t.empty() || t[0][0] == '#') continue;
    h.lines.push_back(t);
    if (t[0] == last) return h;
  }
  fail(path, "the header has no " + last + " line (truncated or not a cloud file)");
}

void check_point_count(const std::string& path, std::uint64_t points) {
  const std::size_t max = input_limits().max_points;
  if (points > max) {
    fail(path, "the header claims " + std::to_string(points) +
                   " points, over the limit of " + std::to_string(max) +
                   " (InputLimits::max_points)");
  }
}

// ---- PCD ------------------------------------------------------------------------------------------

struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<char> types;
  std::uint64_t width = 0, height = 0, points = 0, point_step = 0;
  std::string data;  ///< "ascii", "binary" or "binary_compressed"
  std::uint64_t body_offset = 0;
};

void check_pcd_fields(const std::string& path, PcdHeader* h) {
  const std::size_t n = h->fields.size();
  if (n == 0) fail(path, "the header has no FIELDS");
  if (n > 1024) fail(path, "FIELDS lists more than 1024 fields");
  if (h->counts.empty()) h->counts.assign(n, 1);  // COUNT is optional (PCD 0.6)
  if (h->sizes.size() != n || h->types.size() != n || h->counts.size() != n) {
    fail(path, "FIELDS names " + std::to_string(n) + " fields but SIZE has " +
                   std::to_string(h->sizes.size()) + ", TYPE " + std::to_string(h->types.size()) +
                   " and COUNT " + std::to_string(h->counts.size()) + " entries");
  }
  h->point_step = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint64_t sz = h->sizes[k];
    const char ty = h->types[k];
    const bool ok = ty == 'F' ? (sz == 4 || sz == 8)
                              : (ty == 'I' || ty == 'U') && (sz == 1 || sz == 2 || sz == 4 || sz == 8);
    if (!ok) {
      fail(path, "field '" + h->fields[k] + "' has TYPE " + std::string(1, ty) + " and SIZE " +
                     std::to_string(sz) + " (expected F 4/8, I or U 1/2/4/8)");
    }
    if (h->counts[k] == 0) fail(path, "field '" + h->fields[k] + "' has COUNT 0");
    h->point_step += sz * h->counts[k];
  }
  if (h->point_step > (1u << 20)) fail(path, "a point of more than 1 MiB (SIZE x COUNT)");
}

// One header line. Keys are exact and upper case, as PCL writes them (PCL's own reader matches
// prefixes, so that it reads every header accepted here the same way); FIELDS comes before the
// lines that give one value per field.
void read_pcd_key(const std::string& path, const std::vector<std::string>& t, PcdHeader* h) {
  constexpr std::uint64_t kU32 = std::numeric_limits<std::uint32_t>::max();
  const std::string& key = t[0];
  const std::vector<std::string> args(t.begin() + 1, t.end());
  if ((key == "SIZE" || key == "TYPE" || key == "COUNT") && h->fields.empty()) {
    fail(path, key + " before FIELDS");
  }
  if (key == "VERSION") {
    if (args.size() != 1) fail(path, "VERSION must hold one value");
  } else if (key == "VIEWPOINT") {
    if (args.size() != 7) fail(path, "VIEWPOINT must hold 7 numbers (tx ty tz qw qx qy qz)");
    for (const auto& a : args) {
      char* end = nullptr;
      std::strtod(a.c_str(), &end);
      if (end != a.c_str() + a.size()) fail(path, "VIEWPOINT value '" + a + "' is not a number");
    }
  } else if (key == "FIELDS" || key == "COLUMNS") {
    h->fields = args;
  } else if (key == "SIZE" || key == "COUNT") {
    auto& v = key == "SIZE" ? h->sizes : h->counts;
    for (const auto& a : args) v.push_back(header_uint(path, key, a, 1u << 20));
  } else if (key == "TYPE") {
    for (const auto& a : args) {
      if (a != "F" && a != "I" && a != "U") fail(path, "TYPE '" + a + "' is not one of F, I, U");
      h->types.push_back(a[0]);
    }
  } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
    if (args.size() != 1) fail(path, key + " must hold one integer");
    const std::uint64_t v = header_uint(path, key, args[0], kU32);
    (key == "WIDTH" ? h->width : key == "HEIGHT" ? h->height : h->points) = v;
  } else if (key == "DATA") {
    if (args.size() != 1) fail(path, "DATA must be ascii, binary or binary_compressed");
    h->data = args[0];
  } else {
    fail(path, "unknown PCD header line '" + key + "'");
  }
}

PcdHeader read_pcd_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be opened");
  const HeaderLines lines = read_header_lines(path, in, "DATA", true);
  PcdHeader h;
  std::vector<std::string> seen;
  for (const auto& t : lines.lines) {
    if (std::find(seen.begin(), seen.end(), t[0]) != seen.end()) {
      fail(path, "the header line " + t[0] + " appears twice");
    }
    seen.push_back(t[0]);
    read_pcd_key(path, t, &h);
  }
  h.body_offset = lines.body_offset;
  check_pcd_fields(path, &h);
  for (const char* key : {"WIDTH", "HEIGHT", "POINTS"}) {
    if (std::find(seen.begin(), seen.end(), key) == seen.end()) {
      fail(path, std::string("the header has no ") + key);
    }
  }
  if (h.width * h.height != h.points) {
    fail(path, "WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
                   ") differs from POINTS " + std::to_string(h.points));
  }
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
    fail(path, "DATA '" + h.data + "' is not ascii, binary or binary_compressed");
  }
  check_point_count(path, h.points);
  return h;
}

// An ascii body: at least POINTS non-empty lines, each with one value per field element.
void check_pcd_ascii_body(const std::string& path, const PcdHeader& h) {
  std::uint64_t elements = 0;
  for (const std::uint64_t c : h.counts) elements += c;
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.body_offset));
  std::string line;
  std::uint64_t rows = 0, line_no = 0;
  while (rows < h.points && std::getline(in, line)) {
    ++line_no;
    const auto t = tokens_of(line);
    if (t.empty()) continue;
    if (t.size() != elements) {
      fail(path, "body line " + std::to_string(line_no) + " holds " + std::to_string(t.size()) +
                     " values, the header's fields need " + std::to_string(elements));
    }
    for (const std::string& v : t) {
      char* end = nullptr;
      std::strtod(v.c_str(), &end);
      if (end != v.c_str() + v.size()) {
        fail(path, "body line " + std::to_string(line_no) + ": '" + v + "' is not a number");
      }
    }
    ++rows;
  }
  if (rows < h.points) {
    fail(path, "truncated: the header claims " + std::to_string(h.points) +
                   " points, the ascii body holds " + std::to_string(rows) + " lines");
  }
}

// PCL's header reader goes on after the DATA line: it skips empty and comment lines and reads
// any line that starts with a header key as one more header line (a second FIELDS or DATA), and
// then reads the body from a state that matches neither header. A binary body whose first lines
// read so is refused.
void check_pcd_binary_start(const std::string& path, const PcdHeader& h) {
  static const char* const kKeys[] = {"FIELDS", "COLUMNS", "SIZE",      "TYPE",   "COUNT",
                                      "WIDTH",  "HEIGHT",  "VIEWPOINT", "POINTS", "DATA"};
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.body_offset));
  std::string start(1 << 16, '\0');  // the first 64 KiB: PCL stops at the first other line
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  std::istringstream lines(start);
  std::string line;
  while (std::getline(lines, line)) {
    const auto t = tokens_of(line);
    if (t.empty() && !line.empty()) return;  // white space only: PCL stops there
    if (t.empty() || t[0][0] == '#' || t[0].rfind("VERSION", 0) == 0) continue;
    for (const char* key : kKeys) {
      if (t[0].rfind(key, 0) == 0) {
        fail(path, std::string("malformed: the binary body after DATA starts with a header line (") +
                       key + ")");
      }
    }
    return;
  }
}

// The body must hold what the header claims, so that nothing is allocated beyond the file.
void check_pcd_body(const std::string& path, const PcdHeader& h, std::uintmax_t file_size) {
  if (h.body_offset > file_size) fail(path, "truncated header");
  const std::uint64_t body = file_size - h.body_offset;
  const std::uint64_t need = h.points * h.point_step;
  if (h.points == 0) return;
  if (h.data != "ascii") check_pcd_binary_start(path, h);
  if (h.data == "binary") {
    if (body != need) {
      fail(path, std::string(body < need ? "truncated" : "malformed") + ": the header claims " +
                     std::to_string(h.points) + " points of " + std::to_string(h.point_step) +
                     " bytes (" + std::to_string(need) + " bytes), the binary body has " +
                     std::to_string(body) + " bytes");
    }
  } else if (h.data == "binary_compressed") {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(h.body_offset));
    std::uint32_t sizes[2] = {0, 0};
    if (body < 8 || !in.read(reinterpret_cast<char*>(sizes), sizeof sizes)) {
      fail(path, "truncated: no compressed-size header after DATA binary_compressed");
    }
    if (sizes[0] == 0 || sizes[0] > body - 8) {
      fail(path, "truncated: the compressed body claims " + std::to_string(sizes[0]) +
                     " bytes, the file holds " + std::to_string(body - 8));
    }
    if (sizes[1] != need) {
      fail(path, "the uncompressed size " + std::to_string(sizes[1]) + " differs from POINTS x " +
                     "point size = " + std::to_string(need) + " bytes");
    }
    // LZF expands at most 88-fold (a 3-byte back reference copies up to 264 bytes).
    if (static_cast<std::uint64_t>(sizes[1]) > 88ull * sizes[0] + 64) {
      fail(path, "the uncompressed size " + std::to_string(sizes[1]) +
                     " cannot come from " + std::to_string(sizes[0]) + " compressed bytes");
    }
  } else {
    if (h.points > body / 2 + 1) {
      fail(path, "truncated: the header claims " + std::to_string(h.points) +
                     " points, the ascii body has " + std::to_string(body) + " bytes");
    }
    check_pcd_ascii_body(path, h);
  }
}

// A cloud of no points: the fields of the header, no data (PCL's readers refuse some of these).
pcl::PCLPointCloud2 empty_cloud(const PcdHeader& h) {
  pcl::PCLPointCloud2 c;
  std::uint32_t offset = 0;
  for (std::size_t k = 0; k < h.fields.size(); ++k) {
    pcl::PCLPointField f;
    f.name = h.fields[k];
    f.offset = offset;
    f.count = static_cast<std::uint32_t>(h.counts[k]);
    f.datatype = h.types[k] == 'F' ? (h.sizes[k] == 4 ? pcl::PCLPointField::FLOAT32
                                                     : pcl::PCLPointField::FLOAT64)
                                   : pcl::PCLPointField::UINT8;  // only x, y, z are ever read
    offset += static_cast<std::uint32_t>(h.sizes[k] * h.counts[k]);
    c.fields.push_back(f);
  }
  c.point_step = offset;
  c.width = static_cast<std::uint32_t>(h.width);
  c.height = static_cast<std::uint32_t>(h.height);
  return c;
}

// ---- PLY ------------------------------------------------------------------------------------------

// Bytes of one PLY scalar type, 0 for an unknown type name.
std::uint64_t ply_type_size(const std::string& t) {
  static const std::pair<const char*, std::uint64_t> kTypes[] = {
      {"char", 1},  {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},  {"ushort", 2},
      {"int16", 2}, {"uint16", 2}, {"int", 4},    {"uint", 4},    {"int32", 4},  {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : kTypes) {
    if (t == name) return size;
  }
  return 0;
}

// Checks a PLY header and that the body can hold every element it declares (list properties
// count with their length field only, so this is a lower bound on the body's size).
void check_ply(const std::string& path, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be opened");
  std::string magic;
  if (!std::getline(in, magic) || (magic != "ply" && magic != "ply\r")) {
    fail(path, "not a PLY file (no 'ply' on the first line)");
  }
  const HeaderLines lines = read_header_lines(path, in, "end_header");
  std::string format;
  std::uint64_t min_bytes = 0, vertices = 0, element_count = 0, element_bytes = 0;
  std::uint64_t element_props = 0;
  bool any_vertex = false, in_element = false;
  auto close_element = [&] {
    const std::uint64_t per = format == "ascii" ? 2 * element_props : element_bytes;
    if (element_count > 0 && per > 0 && element_count > (file_size + 1) / per) {
      fail(path, "truncated: an element of " + std::to_string(element_count) +
                     " entries cannot fit in a file of " + std::to_string(file_size) + " bytes");
    }
    min_bytes += element_count * per;
  };
  for (const auto& t : lines.lines) {
    const std::string key = t[0];
    if (key == "comment" || key == "obj_info" || key == "end_header") continue;
    if (key == "format") {
      if (t.size() != 3 || (t[1] != "ascii" && t[1] != "binary_little_endian" &&
                            t[1] != "binary_big_endian") || t[2] != "1.0") {
        fail(path, "format must be ascii, binary_little_endian or binary_big_endian 1.0");
      }
      format = t[1];
    } else if (key == "element") {
      if (format.empty()) fail(path, "an element before the format line");
      if (t.size() != 3) fail(path, "an element line must be 'element NAME COUNT'");
      close_element();
      element_count = header_uint(path, "element " + t[1], t[2],
                                  std::numeric_limits<std::int32_t>::max());
      element_bytes = element_props = 0;
      in_element = true;
      if (t[1] == "vertex") {
        if (any_vertex) fail(path, "two vertex elements");
        any_vertex = true;
        vertices = element_count;
      }
    } else if (key == "property") {
      if (!in_element) fail(path, "a property before any element");
      const bool list = t.size() == 5 && t[1] == "list";
      if (!(t.size() == 3 || list)) fail(path, "a property line must be 'property TYPE NAME'");
      const std::uint64_t sz = ply_type_size(list ? t[2] : t[1]);
      if (sz == 0 || (list && ply_type_size(t[3]) == 0)) {
        fail(path, "property '" + t.back() + "' has an unknown type");
      }
      element_bytes += sz;
      ++element_props;
    } else {
      fail(path, "unknown PLY header line '" + key + "'");
    }
  }
  close_element();
  if (format.empty()) fail(path, "the header has no format line");
  if (!any_vertex) fail(path, "the header declares no vertex element");
  check_point_count(path, vertices);
  const std::uint64_t body = file_size - std::min<std::uint64_t>(file_size, lines.body_offset);
  if (min_bytes > body + 1) {
    fail(path, "truncated: the header's elements need at least " + std::to_string(min_bytes) +
                   " bytes, the body has " + std::to_string(body));
  }
}

// ---- both -----------------------------------------------------------------------------------------

struct Blob {
  pcl::PCLPointCloud2 cloud;
  std::string format;
};

void quiet_pcl() {
  static const bool once = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // errors come back as exceptions
    return true;
  }();
  (void)once;
}

// What PCL returned must match the header: every point's bytes, and each field inside a point.
void check_blob(const std::string& path, const pcl::PCLPointCloud2& c) {
  const std::uint64_t n = static_cast<std::uint64_t>(c.width) * c.height;
  if (c.data.size() != n * c.point_step || (n > 0 && c.point_step == 0)) {
    fail(path, "corrupt body: " + std::to_string(c.data.size()) + " bytes read for " +
                   std::to_string(n) + " points of " + std::to_string(c.point_step) + " bytes");
  }
  for (const auto& f : c.fields) {
    const std::uint64_t size = static_cast<std::uint64_t>(pcl::getFieldSize(f.datatype)) *
                               std::max<std::uint32_t>(1, f.count);
    if (static_cast<std::uint64_t>(f.offset) + size > c.point_step) {
      fail(path, "field '" + f.name + "' (offset " + std::to_string(f.offset) + ", " +
                     std::to_string(size) + " bytes) lies beyond the point size " +
                     std::to_string(c.point_step));
    }
  }
}

Blob read_pcd(const std::string& path, std::uintmax_t file_size) {
  const PcdHeader h = read_pcd_header(path);
  check_pcd_body(path, h, file_size);
  Blob blob;
  blob.format = "pcd/" + h.data;
  if (h.points == 0) {
    blob.cloud = empty_cloud(h);
    return blob;
  }
  pcl::PCDReader reader;
  if (reader.read(path, blob.cloud) < 0) fail(path, "corrupt or truncated PCD body");
  if (static_cast<std::uint64_t>(blob.cloud.width) * blob.cloud.height != h.points ||
      blob.cloud.point_step != h.point_step) {
    fail(path, "corrupt PCD body (PCL read a different cloud than the header describes)");
  }
  return blob;
}

// Reads any supported file into PCL's untyped cloud, checking that the body holds every point
// the header claims.
Blob read_blob(const std::string& path) {
  const std::uintmax_t size = checked_size(path);
  const std::string ext = lower_extension(path);
  quiet_pcl();
  Blob blob;
  if (ext == ".pcd") {
    blob = read_pcd(path, size);
  } else if (ext == ".ply") {
    check_ply(path, size);
    pcl::PLYReader reader;
    if (reader.read(path, blob.cloud) < 0) fail(path, "corrupt or truncated PLY file");
    blob.format = "ply";
  } else {
    fail(path, "unsupported extension '" + ext + "' (expected .pcd or .ply)");
  }
  check_blob(path, blob.cloud);
  return blob;
}

struct XyzLayout {
  std::uint32_t offset[3];
  std::uint8_t datatype[3];
};

XyzLayout find_xyz(const std::string& path, const pcl::PCLPointCloud2& cloud) {
  XyzLayout layout{};
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    auto it = std::find_if(cloud.fields.begin(), cloud.fields.end(),
                           [&](const pcl::PCLPointField& f) { return f.name == names[k]; });
    if (it == cloud.fields.end()) fail(path, std::string("no '") + names[k] + "' field");
    if (it->datatype != pcl::PCLPointField::FLOAT32 &&
        it->datatype != pcl::PCLPointField::FLOAT64) {
      fail(path, std::string("field '") + names[k] + "' is not float32 or float64");
    }
    const std::uint64_t size = it->datatype == pcl::PCLPointField::FLOAT32 ? 4 : 8;
    if (static_cast<std::uint64_t>(it->offset) + size > cloud.point_step) {
      fail(path, std::string("field '") + names[k] + "' lies beyond the point size " +
                     std::to_string(cloud.point_step));
    }
    layout.offset[k] = it->offset;
    layout.datatype[k] = it->datatype;
  }
  return layout;
}

inline double read_coord(const std::uint8_t* p, std::uint8_t datatype) {
  if (datatype == pcl::PCLPointField::FLOAT32) {
    float f;
    std::memcpy(&f, p, sizeof f);
    return f;
  }
  double d;
  std::memcpy(&d, p, sizeof d);
  return d;
}

PointCloud to_points(const std::string& path, const pcl::PCLPointCloud2& c, std::size_t* dropped) {
  const XyzLayout xyz = find_xyz(path, c);
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  if (c.data.size() < n * c.point_step) fail(path, "the body holds fewer points than the header");
  PointCloud out(static_cast<Eigen::Index>(n), 3);
  Eigen::Index kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* base = c.data.data() + i * c.point_step;
    const double x = read_coord(base + xyz.offset[0], xyz.datatype[0]);
    const double y = read_coord(base + xyz.offset[1], xyz.datatype[1]);
    const double z = read_coord(base + xyz.offset[2], xyz.datatype[2]);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    out.row(kept++) << static_cast<float>(x), static_cast<float>(y), static_cast<float>(z);
  }
  if (dropped) *dropped = n - static_cast<std::size_t>(kept);
  out.conservativeResize(kept, 3);
  return out;
}

CloudInfo inspect(const std::string& path) {
  const Blob blob = read_blob(path);
  CloudInfo info;
  info.format = blob.format;
  info.points = static_cast<std::size_t>(blob.cloud.width) * blob.cloud.height;
  for (const auto& f : blob.cloud.fields) info.fields.push_back(f.name);
  const PointCloud pts = to_points(path, blob.cloud, nullptr);
  info.finite_points = static_cast<std::size_t>(pts.rows());
  if (pts.rows() > 0) {
    info.min = pts.colwise().minCoeff().transpose().cast<double>();
    info.max = pts.colwise().maxCoeff().transpose().cast<double>();
  }
  return info;
}

}  // namespace

PointCloud read_cloud(const std::string& path, std::size_t* dropped) {
  return detail::guard_file("cloud file", path,
                            [&] { return to_points(path, read_blob(path).cloud, dropped); });
}

CloudInfo inspect_cloud(const std::string& path) {
  return detail::guard_file("cloud file", path, [&] { return inspect(path); });
}

void write_cloud_pcd(const std::string& path, const PointCloud& cloud, bool ascii) {
  pcl::PointCloud<pcl::PointXYZ> pc;
  pc.resize(static_cast<std::size_t>(cloud.rows()));
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    pc[static_cast<std::size_t>(i)] = pcl::PointXYZ(cloud(i, 0), cloud(i, 1), cloud(i, 2));
  }
  pc.width = static_cast<std::uint32_t>(pc.size());
  pc.height = 1;
  pcl::PCDWriter writer;
  const int rc = ascii ? writer.writeASCII(path, pc) : writer.writeBinary(path, pc);
  if (rc < 0) throw std::runtime_error("cannot write cloud file '" + path + "'");
}

}  // namespace agronav
