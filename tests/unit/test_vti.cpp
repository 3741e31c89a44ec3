// [[export]] format = "vti": a map [slice, z, x] as VTK ImageData per slice, read back with
// /usr/bin/python3's xml module (well-formed, extents, spacing = the pixel size, origin = the first pixel
// centre, the values and errors bit for bit, NaN kept) and a .pvd of the slices.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.hpp"
#include "io/vti.hpp"

using namespace vb;

namespace {

Field test_map() {
  Field f;
  f.name = "dn1";
  f.units = "hosts per pixel";
  Axis s{"slice", "", {0, 1, 2}, ""}, z{"z", "m", {}, "floor"}, x{"x", "m", {}, "intruder"};
  for (int i = 0; i < 4; ++i) z.coords.push_back(0.5e-3 + i * 1e-3);  // 1 mm pixels
  for (int i = 0; i < 5; ++i) x.coords.push_back(-4e-3 + i * 2e-3);   // 2 mm pixels
  f.axes = {s, z, x};
  for (std::size_t i = 0; i < f.size(); ++i) {
    f.value.push_back(0.1 * static_cast<double>(i) - 1.0 / 3.0);
    f.error.push_back(1e-3 * static_cast<double>(i + 1));
  }
  f.value[f.offset({1, 2, 3})] = std::numeric_limits<double>::quiet_NaN();
  return f;
}

}  // namespace

TEST(Vti, MapsParseAsImageDataWithTheirPixelSize) {
  const std::string dir = testing::TempDir() + "/vb_vti_test";
  std::filesystem::remove_all(dir);
  const Field f = test_map();
  const auto files = io::write_vti_map(dir, f);
  ASSERT_EQ(files.size(), 4u);  // 3 slices and the .pvd
  EXPECT_TRUE(std::filesystem::exists(dir + "/dn1_001.vti"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/dn1.pvd"));
  if (std::system("/usr/bin/python3 -c 'import xml.etree.ElementTree' 2>/dev/null") != 0)
    GTEST_SKIP() << "/usr/bin/python3 is missing: the files are not parsed";
  // Python checks the XML and decodes the arrays; it prints the values of slice 1 and its errors, which are
  // compared here with the field's.
  const std::string script = dir + "/check.py", out = dir + "/values.txt";
  std::ofstream(script) << R"(import base64, struct, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
root = ET.parse(d + "/dn1_001.vti").getroot()
assert root.get("type") == "ImageData" and root.get("header_type") == "UInt64", root.attrib
img = root.find("ImageData")
assert img.get("WholeExtent") == "0 4 0 3 0 0", img.get("WholeExtent")
sp = [float(v) for v in img.get("Spacing").split()]
org = [float(v) for v in img.get("Origin").split()]
assert abs(sp[0] - 2e-3) < 1e-15 and abs(sp[1] - 1e-3) < 1e-15, sp
assert abs(org[0] + 4e-3) < 1e-15 and abs(org[1] - 0.5e-3) < 1e-15 and org[2] == 0, org
fd = {a.get("Name"): a.text for a in img.find("FieldData")}
assert fd["slice"] == "1" and fd["slices"] == "3", fd
piece = img.find("Piece")
assert piece.get("Extent") == "0 4 0 3 0 0"
arrays = {a.get("Name"): a for a in piece.find("PointData")}
assert set(arrays) == {"dn1", "dn1_error"}, arrays.keys()
with open(sys.argv[2], "w") as o:
    for name in ("dn1", "dn1_error"):
        a = arrays[name]
        assert a.get("type") == "Float64" and a.get("format") == "binary"
        raw = base64.b64decode(a.text.strip())
        n = struct.unpack("<Q", raw[:8])[0]
        assert n == 20 * 8 and len(raw) == 8 + n, (n, len(raw))
        o.write(" ".join(repr(v) for v in struct.unpack("<20d", raw[8:])) + "\n")
pvd = ET.parse(d + "/dn1.pvd").getroot()
sets = pvd.find("Collection").findall("DataSet")
assert [s.get("file") for s in sets] == ["dn1_000.vti", "dn1_001.vti", "dn1_002.vti"]
assert abs(float(sets[1].get("timestep")) - 1 / 3) < 1e-15
)";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + script + " " + dir + " " + out).c_str()), 0);
  std::ifstream in(out);
  for (int a = 0; a < 2; ++a)
    for (std::size_t q = 0; q < 20; ++q) {
      std::string v;
      ASSERT_TRUE(in >> v);
      const double want = (a == 0 ? f.value : f.error)[20 + q];
      if (std::isnan(want))
        EXPECT_EQ(v, "nan");
      else
        EXPECT_EQ(std::stod(v), want) << a << " " << q;
    }
}

TEST(Vti, RefusesWhatIsNoMap) {
  Field f = test_map();
  f.axes[2].coords[3] += 0.5e-3;  // uneven pixels
  EXPECT_THROW(io::vti_text(f, 0), Error);
  Field series;
  series.name = "force_md";
  series.axes = {{"slice", "", {0, 1}, ""}};
  series.value = {1, 2};
  EXPECT_FALSE(io::is_vti_map(series));
  EXPECT_THROW(io::write_vti_map(testing::TempDir() + "/vb_vti_none", series), Error);
}
