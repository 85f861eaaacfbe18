// VtuText / PvdText: the structure VTK's XML readers need (a vertex for a one-point cell,
// a polyline otherwise, offsets that end each cell), exact number text, and the
// rejection of grids that do not hang together. Reading real files back with VTK itself
// is tests/apps/paraview_readback.py (ctest apps.paraview.*).

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "lib/io/vtk_xml.h"

namespace shotdyn {
namespace {

/// The text between the opening tag of the DataArray named `name` and its closing tag.
std::string ArrayText(const std::string& xml, const std::string& name) {
  const size_t open = xml.find("Name=\"" + name + "\"");
  if (open == std::string::npos) return "<missing>";
  const size_t start = xml.find('>', open) + 1;
  std::string body = xml.substr(start, xml.find("</DataArray>", start) - start);
  std::string words;  // whitespace collapsed to single spaces
  for (char c : body) {
    const bool blank = c == ' ' || c == '\n';
    if (!blank) words += c;
    else if (!words.empty() && words.back() != ' ') words += ' ';
  }
  if (!words.empty() && words.back() == ' ') words.pop_back();
  return words;
}

VtkPolylineGrid TwoCells() {
  VtkPolylineGrid g;
  g.points = {{0, 0, 0}, {0.1, 1e-5, -2e-5}, {0.2, 0, 0}, {5.3, 0, 0}};
  g.cells = {{0, 1, 2}, {3}};
  g.point_data = {{"radius", 1, false, {0.0115, 0.0115, 0.03, 0.0}}, {"part_id", 1, true, {0, 0, 0, 1}}};
  return g;
}

TEST(VtkXml, CellsAreAPolylineAndAVertexWithRunningOffsets) {
  const std::string xml = VtuText(TwoCells());
  EXPECT_NE(xml.find("NumberOfPoints=\"4\" NumberOfCells=\"2\""), std::string::npos);
  EXPECT_EQ(ArrayText(xml, "connectivity"), "0 1 2 3");
  EXPECT_EQ(ArrayText(xml, "offsets"), "3 4");  // VTK: the end of each cell in connectivity
  EXPECT_EQ(ArrayText(xml, "types"), "4 1");    // polyline, vertex
  EXPECT_EQ(ArrayText(xml, "Points"), "0 0 0 0.1 1e-05 -2e-05 0.2 0 0 5.3 0 0");  // shortest exact text
  EXPECT_EQ(ArrayText(xml, "part_id"), "0 0 0 1");
  EXPECT_NE(xml.find("type=\"Int32\" Name=\"part_id\""), std::string::npos);
  EXPECT_NE(xml.find("type=\"Float64\" Name=\"radius\""), std::string::npos);
}

TEST(VtkXml, RejectsACellOutsideThePointsAnEmptyCellAndAMisSizedArray) {
  VtkPolylineGrid g = TwoCells();
  g.cells[1] = {4};
  EXPECT_THROW((void)VtuText(g), std::invalid_argument);
  g = TwoCells();
  g.cells[1].clear();
  EXPECT_THROW((void)VtuText(g), std::invalid_argument);
  g = TwoCells();
  g.point_data[0].components = 3;  // 4 values for 4 points of 3 components
  EXPECT_THROW((void)VtuText(g), std::invalid_argument);
}

TEST(VtkXml, CollectionListsEveryEntryWithItsTimePartAndEscapedFile) {
  const std::string pvd = PvdText({{0.0015, 0, "shot_001.vtu"}, {0.0015, 1, "a&b.vtu"}});
  EXPECT_NE(pvd.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(pvd.find("timestep=\"0.0015\" group=\"\" part=\"0\" file=\"shot_001.vtu\""), std::string::npos);
  EXPECT_NE(pvd.find("part=\"1\" file=\"a&amp;b.vtu\""), std::string::npos);
}

}  // namespace
}  // namespace shotdyn
