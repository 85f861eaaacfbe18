#include "lib/io/vtk_xml.h"

#include <stdexcept>

#include "lib/io/number_text.h"

namespace shotdyn {
namespace {

/// XML attribute text: the five characters XML reserves, escaped.
std::string Escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

void AppendNumbers(std::string& out, const std::vector<double>& values, int per_line, bool integer) {
  for (size_t i = 0; i < values.size(); ++i) {
    out += (i % static_cast<size_t>(per_line) == 0) ? "\n          " : " ";
    out += integer ? std::to_string(static_cast<long long>(values[i])) : FormatDouble(values[i]);
  }
  out += "\n        ";
}

void AppendArray(std::string& out, const char* type, const std::string& name, int components,
                 const std::vector<double>& values, bool integer) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\" Name=\"" + Escaped(name) + "\" NumberOfComponents=\"" + std::to_string(components) +
         "\" format=\"ascii\">";
  AppendNumbers(out, values, components == 1 ? 6 : components, integer);
  out += "</DataArray>\n";
}

}  // namespace

std::string VtuText(const VtkPolylineGrid& grid) {
  const size_t n_points = grid.points.size();
  std::vector<double> coordinates, connectivity, offsets, types;
  coordinates.reserve(3 * n_points);
  for (const auto& p : grid.points) coordinates.insert(coordinates.end(), p.begin(), p.end());
  for (const std::vector<int>& cell : grid.cells) {
    if (cell.empty()) throw std::invalid_argument("VtuText: empty cell");
    for (int index : cell) {
      if (index < 0 || static_cast<size_t>(index) >= n_points)
        throw std::invalid_argument("VtuText: cell point " + std::to_string(index) + " of " +
                                    std::to_string(n_points));
      connectivity.push_back(index);
    }
    offsets.push_back(static_cast<double>(connectivity.size()));
    types.push_back(cell.size() == 1 ? kVtkVertex : kVtkPolyLine);
  }
  for (const VtkPointArray& a : grid.point_data)
    if (a.components < 1 || a.values.size() != static_cast<size_t>(a.components) * n_points)
      throw std::invalid_argument("VtuText: point array '" + a.name + "' has " + std::to_string(a.values.size()) +
                                  " values for " + std::to_string(n_points) + " points of " +
                                  std::to_string(a.components) + " components");

  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <UnstructuredGrid>\n"
      "    <Piece NumberOfPoints=\"" + std::to_string(n_points) + "\" NumberOfCells=\"" +
      std::to_string(grid.cells.size()) + "\">\n"
      "      <PointData>\n";
  for (const VtkPointArray& a : grid.point_data)
    AppendArray(out, a.integer ? "Int32" : "Float64", a.name, a.components, a.values, a.integer);
  out += "      </PointData>\n      <Points>\n";
  AppendArray(out, "Float64", "Points", 3, coordinates, false);
  out += "      </Points>\n      <Cells>\n";
  AppendArray(out, "Int64", "connectivity", 1, connectivity, true);
  AppendArray(out, "Int64", "offsets", 1, offsets, true);
  AppendArray(out, "UInt8", "types", 1, types, true);
  out += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

std::string PvdText(const std::vector<PvdEntry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries)
    out += "    <DataSet timestep=\"" + FormatDouble(e.time_s) + "\" group=\"\" part=\"" + std::to_string(e.part) +
           "\" file=\"" + Escaped(e.file) + "\"/>\n";
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace shotdyn
