// The page writer of graspq view (web/cpp/view_page.h) called directly: base64 of every length
// against an independent decoder, results matched by id with repeated and missing ids, the PLY
// reader on fan-triangulated and colourless faces.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "graspq/types.h"
#include "view_page.h"

namespace graspq::view {
namespace {

/// Base64 decoding by the definition (RFC 4648): 6 bits a character, '=' pads to 4.
std::vector<unsigned char> referenceDecode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<int> bits;
  for (char c : text) {
    if (c == '=') break;
    const int v = static_cast<int>(alphabet.find(c));
    for (int b = 5; b >= 0; --b) bits.push_back((v >> b) & 1);
  }
  std::vector<unsigned char> out;
  for (std::size_t i = 0; i + 8 <= bits.size(); i += 8) {
    int byte = 0;
    for (std::size_t b = 0; b < 8; ++b) byte = (byte << 1) | bits[i + b];
    out.push_back(static_cast<unsigned char>(byte));
  }
  return out;
}

TEST(ViewPage, Base64RoundTripsEveryLength) {
  std::mt19937 random(7);
  for (std::size_t size = 0; size < 200; ++size) {
    std::vector<unsigned char> bytes(size);
    for (unsigned char& b : bytes) b = static_cast<unsigned char>(random() & 0xff);
    const std::string text = base64Encode(bytes.data(), bytes.size());
    ASSERT_EQ(text.size(), (size + 2) / 3 * 4) << size;
    EXPECT_EQ(referenceDecode(text), bytes) << size;
    EXPECT_EQ(base64Decode(text), bytes) << size;
  }
  EXPECT_EQ(base64Encode("Man", 3), "TWFu");
  EXPECT_EQ(base64Encode("Ma", 2), "TWE=");
  EXPECT_EQ(base64Encode("M", 1), "TQ==");
  EXPECT_THROW(base64Decode("TWF"), InputError);
  EXPECT_THROW(base64Decode("TW=u"), InputError);
  EXPECT_THROW(base64Decode("T*Fu"), InputError);
}

ViewGrasp graspWithId(const std::string& id) {
  ViewGrasp g;
  g.grasp.id = id;
  return g;
}

TEST(ViewPage, ResultsAreMatchedByIdInOrder) {
  std::vector<ViewGrasp> grasps = {graspWithId("a"), graspWithId("b"), graspWithId("a"), graspWithId("c")};
  const std::vector<nlohmann::json> results = {
      {{"id", "a"}, {"q1", 1}}, {{"id", "x"}, {"q1", 9}}, {{"id", "a"}, {"q1", 2}}, {{"id", "b"}, {"q1", 3}},
      {{"id", "b"}, {"q1", 4}}};
  std::vector<std::string> warnings;
  matchResults(grasps, results, warnings);
  EXPECT_EQ(grasps[0].result["q1"], 1);  // the first grasp of id a gets the first record of id a
  EXPECT_EQ(grasps[1].result["q1"], 3);
  EXPECT_EQ(grasps[2].result["q1"], 2);
  EXPECT_TRUE(grasps[3].result.is_null());
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], "1 grasp(s) have no result record (the first: 'c')");
  EXPECT_EQ(warnings[1], "2 result record(s) match no grasp id");  // x, and the second b
}

TEST(ViewPage, SurfacePlyFacesAreFanTriangulatedAndGreyWithoutColours) {
  const auto path = std::filesystem::temp_directory_path() / ("graspq-view-page-" + std::to_string(getpid()) + ".ply");
  std::ofstream(path) << "ply\nformat ascii 1.0\ncomment mesh m.off, grasp g7, friction 0.5\nelement vertex 4\n"
                         "property double x\nproperty double y\nproperty double z\nproperty double intensity\n"
                         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 5\n4 0 1 2 3\n";
  const ViewSurface s = readSurfacePly(path);
  std::filesystem::remove(path);
  EXPECT_EQ(s.grasp, "g7");
  EXPECT_EQ(s.triangles, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(s.intensity, (std::vector<float>{1, 2, 3, 5}));
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 5);
  ASSERT_EQ(s.colors.size(), 12u);
  EXPECT_EQ(s.colors[0], 0);      // min intensity: black
  EXPECT_EQ(s.colors[9], 255);    // max intensity: white
  EXPECT_EQ(s.colors[3], 64);     // 1/4 of the way
}

TEST(ViewPage, APageNeedsAnObject) {
  if (!viewerAvailable()) {
    EXPECT_THROW(requireViewer(), InputError);
    GTEST_SKIP() << "graspq was built without the viewer (GRASPQ_BUILD_VIEWER OFF): only the error is checked";
  }
  EXPECT_FALSE(threeVersion().empty());
  EXPECT_THROW(viewPage(ViewInput{}), InputError);
}

}  // namespace
}  // namespace graspq::view
