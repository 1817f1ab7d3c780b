#include "gauntlet/reports/pcd.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "gauntlet/core/error.h"

namespace gauntlet::reports {
namespace {

// One field of a point record: its name, its size in bytes and PCD type.
struct Field {
  const char* name;
  int size;
  char type;  // F float, U unsigned
};

constexpr Field kFields[] = {{"x", 4, 'F'},         {"y", 4, 'F'}, {"z", 4, 'F'},
                             {"intensity", 4, 'F'}, {"t", 4, 'F'}, {"ring", 2, 'U'},
                             {"return", 1, 'U'},    {"label", 1, 'U'}};
constexpr int kRecordBytes = 4 * 5 + 2 + 1 + 1;

template <typename T>
void Put(char*& at, T value) {
  std::memcpy(at, &value, sizeof value);
  at += sizeof value;
}

template <typename T>
T Get(const char* at) {
  T value;
  std::memcpy(&value, at, sizeof value);
  return value;
}

[[noreturn]] void Bad(const std::filesystem::path& path, const std::string& field,
                      const std::string& value, const std::string& rule) {
  throw InputError(path.string() + ": " + field + " = " + value + ": " + rule);
}

}  // namespace

void WritePcd(const std::filesystem::path& path, const LidarScan& scan,
              const std::vector<std::uint8_t>& labels) {
  if (labels.size() != scan.points.size()) {
    throw RunError(path.string() + ": " + std::to_string(scan.points.size()) + " points but " +
                   std::to_string(labels.size()) + " labels");
  }
  std::ostringstream header;
  const std::size_t n = scan.points.size();
  header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const Field& f : kFields) header << ' ' << f.name;
  header << "\nSIZE";
  for (const Field& f : kFields) header << ' ' << f.size;
  header << "\nTYPE";
  for (const Field& f : kFields) header << ' ' << f.type;
  header << "\nCOUNT";
  for (std::size_t i = 0; i < std::size(kFields); ++i) header << " 1";
  header << "\nWIDTH " << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  const std::string head = header.str();
  std::string body(n * kRecordBytes, '\0');
  char* at = body.data();
  for (std::size_t i = 0; i < n; ++i) {
    const LidarPoint& p = scan.points[i];
    Put(at, p.x);
    Put(at, p.y);
    Put(at, p.z);
    Put(at, p.intensity);
    Put(at, p.t);
    Put(at, p.ring);
    Put(at, p.return_index);
    Put(at, labels[i]);
  }
  std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(head.data(), static_cast<std::streamsize>(head.size()));
    out.write(body.data(), static_cast<std::streamsize>(body.size()));
    out.close();  // flushes: a full disk shows here
    if (!out) {
      std::filesystem::remove(tmp, ec);
      throw RunError(tmp.string() + ": cannot write");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw RunError(path.string() + ": cannot rename " + tmp.string() + ": " + ec.message());
  }
}

PcdScan ReadPcd(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read file");
  std::map<std::string, std::vector<std::string>> header;
  std::vector<std::string> field_order;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    std::vector<std::string> values;
    for (std::string w; words >> w;) values.push_back(w);
    header[key] = values;
    if (key == "DATA") break;
  }
  const auto need = [&](const std::string& key) -> const std::vector<std::string>& {
    const auto found = header.find(key);
    if (found == header.end() || found->second.empty()) Bad(path, key, "(missing)", "the PCD header needs it");
    return found->second;
  };
  if (need("VERSION")[0] != "0.7" && need("VERSION")[0] != ".7") {
    Bad(path, "VERSION", need("VERSION")[0], "must be 0.7 (the PCD format this reads)");
  }
  if (need("DATA")[0] != "binary") Bad(path, "DATA", need("DATA")[0], "only binary PCD is read");
  const auto& names = need("FIELDS");
  const auto& sizes = need("SIZE");
  const auto& types = need("TYPE");
  if (sizes.size() != names.size() || types.size() != names.size()) {
    Bad(path, "SIZE", std::to_string(sizes.size()), "SIZE and TYPE need one entry per field");
  }
  if (const auto found = header.find("COUNT"); found != header.end()) {
    for (const auto& c : found->second) {
      if (c != "1") Bad(path, "COUNT", c, "every field must have COUNT 1");
    }
  }
  std::size_t points = 0;
  {
    const std::string& text = need("POINTS")[0];
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), points);
    if (ec != std::errc() || end != text.data() + text.size()) {
      Bad(path, "POINTS", text, "must be a whole number >= 0");
    }
  }
  // Offsets of the known fields (-1: absent or of another type).
  std::map<std::string, int> offset;
  int record = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    int size = 0;
    try {
      size = std::stoi(sizes[i]);
    } catch (const std::exception&) {
      Bad(path, "SIZE", sizes[i], "must be a whole number");
    }
    if (size <= 0 || size > 8) Bad(path, "SIZE", sizes[i], "must be 1 to 8 bytes");
    for (const Field& f : kFields) {
      if (names[i] != f.name) continue;
      // A field of a known name read as another type would be garbage.
      if (size != f.size || types[i].size() != 1 || types[i][0] != f.type) {
        Bad(path, "FIELDS", names[i],
            "must have SIZE " + std::to_string(f.size) + " and TYPE " + std::string(1, f.type) + ", not SIZE " +
                sizes[i] + " TYPE " + types[i]);
      }
      offset[f.name] = record;
    }
    record += size;
  }
  for (const char* axis : {"x", "y", "z"}) {
    if (!offset.count(axis)) Bad(path, "FIELDS", axis, "x, y and z must be float32 fields");
  }
  // The body must hold every point before anything is allocated for it.
  const std::streampos body_start = in.tellg();
  in.seekg(0, std::ios::end);
  const auto available = static_cast<std::size_t>(in.tellg() - body_start);
  in.seekg(body_start);
  if (available != points * static_cast<std::size_t>(record)) {
    Bad(path, "POINTS", std::to_string(points),
        "the data hold " + std::to_string(available) + " bytes, " + std::to_string(points) + " points of " +
            std::to_string(record) + " bytes need " + std::to_string(points * static_cast<std::size_t>(record)));
  }
  if (const auto width = header.find("WIDTH"), height = header.find("HEIGHT");
      width != header.end() && height != header.end() && !width->second.empty() && !height->second.empty() &&
      !(height->second[0] == "1" && width->second[0] == std::to_string(points))) {
    Bad(path, "WIDTH", width->second[0], "an unorganised scan is WIDTH = POINTS and HEIGHT 1");
  }
  std::string body(points * static_cast<std::size_t>(record), '\0');
  in.read(body.data(), static_cast<std::streamsize>(body.size()));
  if (static_cast<std::size_t>(in.gcount()) != body.size()) {
    Bad(path, "POINTS", std::to_string(points),
        "the file holds " + std::to_string(in.gcount() / record) + " complete points");
  }
  PcdScan out;
  out.scan.points.resize(points);
  out.labels.resize(points);
  const auto at = [&](const char* name) { return offset.count(name) ? offset[name] : -1; };
  const int ox = at("x"), oy = at("y"), oz = at("z"), oi = at("intensity"), ot = at("t"),
            orr = at("ring"), oret = at("return"), ol = at("label");
  for (std::size_t i = 0; i < points; ++i) {
    const char* r = body.data() + i * static_cast<std::size_t>(record);
    LidarPoint& p = out.scan.points[i];
    p.x = Get<float>(r + ox);
    p.y = Get<float>(r + oy);
    p.z = Get<float>(r + oz);
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
      Bad(path, "point " + std::to_string(i), std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z),
          "a return's coordinates must be finite");
    }
    if (oi >= 0) p.intensity = Get<float>(r + oi);
    if (ot >= 0) p.t = Get<float>(r + ot);
    if (orr >= 0) p.ring = Get<std::uint16_t>(r + orr);
    if (oret >= 0) p.return_index = Get<std::uint8_t>(r + oret);
    if (ol >= 0) out.labels[i] = Get<std::uint8_t>(r + ol);
  }
  return out;
}

}  // namespace gauntlet::reports
