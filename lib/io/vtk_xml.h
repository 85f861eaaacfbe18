#pragma once
// VTK XML files for ParaView, written as ASCII text: an UnstructuredGrid (`.vtu`)
// of polylines with per-point data arrays, and a `.pvd` collection that lists the
// grids by time (and by `part`, which ParaView's PVD reader turns into the blocks
// of one multiblock data set), so a run opens as one animation.
//
// Format: VTK's "VTK File Formats" document, XML section (UnstructuredGrid:
// Points, Cells with connectivity / offsets / types, PointData; Collection of
// DataSet entries). Numbers are written with FormatDouble (the shortest text
// that reads back to the same double), so the files carry exactly the values
// the program computed.

#include <array>
#include <string>
#include <vector>

namespace shotdyn {

/// One named point-data array: `components` values per point, point-major.
struct VtkPointArray {
  std::string name;
  int components = 1;
  bool integer = false;  ///< written as Int32 (ids), else Float64
  std::vector<double> values;
};

/// An unstructured grid of polylines: each cell lists its points in order. A cell
/// of one point is written as a vertex (VTK cell type 1), of two or more as a
/// polyline (type 4).
struct VtkPolylineGrid {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<int>> cells;
  std::vector<VtkPointArray> point_data;
};

inline constexpr int kVtkVertex = 1;
inline constexpr int kVtkPolyLine = 4;

/// The `.vtu` text of `grid`. Throws std::invalid_argument when a cell names a
/// point that does not exist, a cell is empty, or an array's size is not
/// components × points.
[[nodiscard]] std::string VtuText(const VtkPolylineGrid& grid);

/// One entry of a `.pvd` collection: the grid `file` (relative to the `.pvd`) at
/// `time_s`, as block `part`.
struct PvdEntry {
  double time_s = 0.0;
  int part = 0;
  std::string file;
};

/// The `.pvd` text listing `entries` in the given order.
[[nodiscard]] std::string PvdText(const std::vector<PvdEntry>& entries);

}  // namespace shotdyn
