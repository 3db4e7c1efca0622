#include "calib/tracking.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

namespace sinew {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  std::string t = s.substr(a, b - a);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// one CSV line split on commas (Motive quotes no field that holds a comma)
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::stringstream ss(text);
  while (std::getline(ss, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  // a UTF-8 byte-order mark (spreadsheet exports)
  if (!lines.empty() && lines[0].rfind("\xEF\xBB\xBF", 0) == 0) lines[0] = lines[0].substr(3);
  return lines;
}

std::string where(const std::string& name, size_t line, size_t column) {
  return name + ": line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1);
}

// a number, or nullopt-like NaN with ok=false when the cell is not one; blank is "missing"
bool parse_number(const std::string& cell, double& v) {
  if (cell.empty()) return false;
  char* end = nullptr;
  v = std::strtod(cell.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v);
}

Result<TrackingData> finish(TrackingData d, const std::string& name) {
  if (d.times.empty()) return Error::invalid(name + ": no frames");
  if (d.markers.empty()) return Error::invalid(name + ": no markers");
  for (size_t f = 1; f < d.times.size(); ++f)
    if (!(d.times[f] > d.times[f - 1]))
      return Error::invalid(name + ": frame times must increase (frame " + std::to_string(f + 1) + " at " +
                            std::to_string(d.times[f]) + " s after " + std::to_string(d.times[f - 1]) + " s)");
  if (d.observations() == 0) return Error::invalid(name + ": no marker is seen in any frame (every cell is blank)");
  return d;
}

// t,marker,x,y,z
Result<TrackingData> parse_plain(const std::vector<std::string>& lines, const std::string& name) {
  TrackingData d;
  d.format = "csv";
  std::map<std::string, int> index;
  struct Row { double t; int marker; Eigen::Vector3d p; };
  std::vector<Row> rows;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const auto cells = split(lines[i]);
    if (cells.size() != 5)
      return Error::invalid(where(name, i, std::min<size_t>(cells.size(), 5)) + ": expected 5 cells (t,marker,x,y,z), got " +
                            std::to_string(cells.size()));
    Row r;
    if (!parse_number(cells[0], r.t)) return Error::invalid(where(name, i, 0) + ": time \"" + cells[0] + "\" is not a number (seconds)");
    if (cells[1].empty()) return Error::invalid(where(name, i, 1) + ": the marker name is empty");
    auto [it, added] = index.emplace(cells[1], static_cast<int>(d.markers.size()));
    if (added) d.markers.push_back(cells[1]);
    r.marker = it->second;
    int blank = 0;
    for (int a = 0; a < 3; ++a) {
      if (cells[2 + a].empty()) {
        ++blank;
        r.p[a] = kNaN;
      } else if (!parse_number(cells[2 + a], r.p[a])) {
        return Error::invalid(where(name, i, 2 + a) + ": \"" + cells[2 + a] + "\" is not a number (metres; leave the cell blank where the marker was not seen)");
      }
    }
    if (blank != 0 && blank != 3)
      return Error::invalid(where(name, i, 2) + ": a marker is seen with all three coordinates or none");
    rows.push_back(r);
  }
  // frames: distinct times, in order
  std::vector<double> times;
  for (const Row& r : rows) times.push_back(r.t);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }), times.end());
  d.times = times;
  d.positions = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(times.size()), 3 * static_cast<Eigen::Index>(d.markers.size()), kNaN);
  for (const Row& r : rows) {
    const auto f = std::lower_bound(times.begin(), times.end(), r.t - 1e-9) - times.begin();
    d.positions.block<1, 3>(f, 3 * r.marker) = r.p.transpose();
  }
  return finish(std::move(d), name);
}

// OptiTrack Motive CSV export
Result<TrackingData> parse_motive(const std::vector<std::string>& lines, const std::string& name) {
  TrackingData d;
  d.format = "motive";
  // the take's settings row: "Length Units,Meters" (Motive 2+), else metres
  double scale = 1.0;
  {
    const auto cells = split(lines[0]);
    for (size_t c = 0; c + 1 < cells.size(); ++c)
      if (lower(cells[c]) == "length units") {
        const std::string u = lower(cells[c + 1]);
        if (u == "meters" || u == "metres" || u == "m") scale = 1.0;
        else if (u == "centimeters" || u == "centimetres" || u == "cm") scale = 0.01;
        else if (u == "millimeters" || u == "millimetres" || u == "mm") scale = 0.001;
        else return Error::invalid(where(name, 0, c + 1) + ": unknown length unit \"" + cells[c + 1] + "\" (Meters, Centimeters or Millimeters)");
      }
  }
  // the column-header row: Frame, Time (Seconds), X, Y, Z, ...
  size_t header = lines.size();
  for (size_t i = 1; i < lines.size() && i < 20; ++i) {
    const auto cells = split(lines[i]);
    if (cells.size() >= 2 && lower(cells[0]) == "frame" && lower(cells[1]).rfind("time", 0) == 0) {
      header = i;
      break;
    }
  }
  if (header == lines.size())
    return Error::invalid(name + ": no \"Frame,Time (Seconds),X,Y,Z,...\" row in the first 20 lines (is this a Motive CSV export of markers?)");
  const auto axes = split(lines[header]);
  std::vector<std::string> type_row, name_row, group_row;
  auto is_type = [](const std::string& c) {
    const std::string l = lower(c);
    return l == "marker" || l == "rigid body" || l == "rigid body marker" || l == "bone" || l == "bone marker" ||
           l == "markerset" || l == "trained markerset" || l == "trained markerset marker";
  };
  bool name_next = false;  // exports without row labels: the names follow the types
  for (size_t i = 1; i < header; ++i) {
    auto cells = split(lines[i]);
    if (cells.empty()) continue;
    // the row's label sits in column 0 or 1 ("Type", "Name", "ID", "Parent"); the group row has none
    const std::string label = lower(cells[0].empty() && cells.size() > 1 ? cells[1] : cells[0]);
    const bool unlabelled = cells[0].empty() && (cells.size() < 2 || cells[1].empty());
    if (label == "type") {
      type_row = cells;
      name_next = false;
    } else if (label == "name") {
      name_row = cells;
      name_next = false;
    } else if (unlabelled && std::any_of(cells.begin(), cells.end(), [](const std::string& c) {
                 const std::string l = lower(c);
                 return l == "position" || l == "rotation";
               })) {
      group_row = cells;
    } else if (unlabelled && cells.size() > 2 &&
               std::all_of(cells.begin() + 2, cells.end(), [&](const std::string& c) { return c.empty() || is_type(c); })) {
      type_row = cells;
      name_next = true;
    } else if (unlabelled && name_next && name_row.empty()) {
      name_row = cells;
      name_next = false;
    } else {
      name_next = false;
    }
  }
  if (name_row.empty())
    return Error::invalid(name + ": no \"Name\" row above line " + std::to_string(header + 1) +
                          ": the export has no header naming the markers; export again with the CSV header on");
  // marker columns: type Marker (if told), group Position (if told), axis X/Y/Z
  std::map<std::string, int> index;
  struct Column { int marker; int axis; size_t col; };
  std::vector<Column> columns;
  for (size_t c = 2; c < axes.size(); ++c) {
    const std::string axis = lower(axes[c]);
    if (axis != "x" && axis != "y" && axis != "z") continue;
    if (!type_row.empty() && (c >= type_row.size() || lower(type_row[c]) != "marker")) continue;
    if (!group_row.empty() && (c >= group_row.size() || lower(group_row[c]) != "position")) continue;
    if (c >= name_row.size() || name_row[c].empty())
      return Error::invalid(where(name, header, c) + ": this marker column has no name in the Name row");
    auto [it, added] = index.emplace(name_row[c], static_cast<int>(d.markers.size()));
    if (added) d.markers.push_back(name_row[c]);
    columns.push_back({it->second, axis[0] - 'x', c});
  }
  if (columns.empty())
    return Error::invalid(name + ": no marker position columns (type Marker, Position X/Y/Z); export with Markers on");
  std::vector<double> times;
  std::vector<Eigen::VectorXd> frames;
  const Eigen::Index width = 3 * static_cast<Eigen::Index>(d.markers.size());
  for (size_t i = header + 1; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const auto cells = split(lines[i]);
    double t;
    if (cells.size() < 2 || !parse_number(cells[1], t))
      return Error::invalid(where(name, i, 1) + ": the time \"" + (cells.size() > 1 ? cells[1] : std::string()) + "\" is not a number");
    Eigen::VectorXd row = Eigen::VectorXd::Constant(width, kNaN);
    for (const Column& col : columns) {
      if (col.col >= cells.size() || cells[col.col].empty()) continue;  // occluded: missing
      double v;
      if (!parse_number(cells[col.col], v))
        return Error::invalid(where(name, i, col.col) + ": \"" + cells[col.col] + "\" is not a number");
      row[3 * col.marker + col.axis] = v * scale;
    }
    // a marker is seen only with all three coordinates
    for (Eigen::Index m = 0; m < width / 3; ++m)
      if (row.segment<3>(3 * m).hasNaN()) row.segment<3>(3 * m).setConstant(kNaN);
    times.push_back(t);
    frames.push_back(std::move(row));
  }
  d.times = times;
  d.positions.resize(static_cast<Eigen::Index>(frames.size()), width);
  for (size_t f = 0; f < frames.size(); ++f) d.positions.row(static_cast<Eigen::Index>(f)) = frames[f].transpose();
  return finish(std::move(d), name);
}

}  // namespace

int TrackingData::marker_index(const std::string& name) const {
  for (size_t i = 0; i < markers.size(); ++i)
    if (markers[i] == name) return static_cast<int>(i);
  return -1;
}

bool TrackingData::seen(int frame, int marker) const { return !positions.block<1, 3>(frame, 3 * marker).hasNaN(); }

int TrackingData::observations() const {
  int n = 0;
  for (int f = 0; f < frames(); ++f)
    for (int m = 0; m < static_cast<int>(markers.size()); ++m) n += seen(f, m);
  return n;
}

Result<TrackingData> parse_tracking(const std::string& text, const std::string& name) {
  const auto lines = lines_of(text);
  if (lines.empty() || trim(lines[0]).empty()) return Error::invalid(name + ": empty file");
  const auto first = split(lines[0]);
  Result<TrackingData> d = Error::invalid("");
  if (first.size() == 5 && lower(first[0]) == "t" && lower(first[1]) == "marker" && lower(first[2]) == "x" &&
      lower(first[3]) == "y" && lower(first[4]) == "z") {
    d = parse_plain(lines, name);
  } else if (!first.empty() && lower(first[0]) == "format version") {
    d = parse_motive(lines, name);
  } else {
    return Error::invalid(where(name, 0, 0) + ": not a tracking file: expected the header \"t,marker,x,y,z\" or an OptiTrack Motive CSV export (first cell \"Format Version\"), got \"" + lines[0].substr(0, 60) + "\"");
  }
  if (d) d->path = name;
  return d;
}

Result<TrackingData> read_tracking_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error::io("cannot open tracking file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_tracking(ss.str(), path);
}

TrackingData synthetic_tracking(const Eigen::MatrixXd& markers, const std::vector<std::string>& names, double dt,
                                double noise, unsigned seed) {
  TrackingData d;
  d.format = "synthetic";
  d.markers = names;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  d.positions = markers;
  if (noise > 0)
    for (Eigen::Index i = 0; i < d.positions.size(); ++i) d.positions.data()[i] += noise * n(rng);
  for (Eigen::Index k = 0; k < markers.rows(); ++k) d.times.push_back(static_cast<double>(k) * dt);
  return d;
}

std::string tracking_to_csv(const TrackingData& d) {
  std::ostringstream out;
  out.precision(9);
  out << "t,marker,x,y,z\n";
  for (int f = 0; f < d.frames(); ++f)
    for (int m = 0; m < static_cast<int>(d.markers.size()); ++m) {
      if (!d.seen(f, m)) continue;
      out << d.times[f] << ',' << d.markers[m] << ',' << d.positions(f, 3 * m) << ',' << d.positions(f, 3 * m + 1) << ','
          << d.positions(f, 3 * m + 2) << '\n';
    }
  return out.str();
}

}  // namespace sinew
