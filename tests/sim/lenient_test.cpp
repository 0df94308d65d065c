// URDF leniencies of the public ecosystem, each accepted with a warning, and the strictness
// that stays: a malformed number is an error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "articover/sim/loader.h"
#include "test_util.h"

namespace articover {
namespace {

using test::ExpectInputError;
using test::TempDir;
using test::Urdf;

// The one warning containing `part`, or "" when none (and a failure when several do).
std::string WarningWith(const World& w, const std::string& part) {
  std::string found;
  int n = 0;
  for (const std::string& m : w.load_report.warnings) {
    if (m.find(part) != std::string::npos) found = m, ++n;
  }
  EXPECT_LE(n, 1) << part;
  return found;
}

std::string Joint(const std::string& type, const std::string& inner) {
  return "<joint name=\"j\" type=\"" + type + "\"><parent link=\"base\"/><child link=\"door\"/>" +
         inner + "</joint>";
}

const char* kLinks =
    "<link name=\"base\"><visual><geometry><box size=\"1 1 1\"/></geometry></visual></link>"
    "<link name=\"door\"/>";

TEST(LenientTest, CommaSeparatedNumbers) {
  TempDir dir;
  const World w = LoadWorld(dir.Write(
      "c.urdf", Urdf(std::string(kLinks) +
                     Joint("revolute",
                           "<origin xyz=\"0,0,1\" rpy=\"0, 0, 0\"/><axis xyz=\"0 0 1\"/>"
                           "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"))));
  EXPECT_TRUE(w.joints[0].X_PJ.translation().isApprox(Vec3(0, 0, 1)));
  const std::string m = WarningWith(w, "comma-separated numbers");
  EXPECT_NE(m.find("c.urdf: joint[j].origin.xyz"), std::string::npos) << m;
  EXPECT_NE(m.find("and 1 more like it"), std::string::npos) << m;  // reported once per file
}

TEST(LenientTest, MalformedNumbersStayErrors) {
  TempDir dir;
  for (const char* xyz : {"0,,1", "0,0", "1 2, 3", "0,0,x", "0,0,nan", "0 x 1", ",0,0,1"}) {
    const auto p = dir.Write(
        "m.urdf",
        Urdf(std::string(kLinks) + Joint("fixed", std::string("<origin xyz=\"") + xyz + "\"/>")));
    ExpectInputError([&] { LoadWorld(p); }, {"m.urdf", "joint[j].origin.xyz"});
  }
  // A decimal comma is not three numbers.
  const auto dec =
      dir.Write("d.urdf", Urdf("<link name=\"base\"><visual><geometry><box size=\"0,5 0,5 0,5\"/>"
                               "</geometry></visual></link>"));
  ExpectInputError([&] { LoadWorld(dec); }, {"d.urdf", "box.size", "not a list of numbers"});
}

TEST(LenientTest, UpperCaseMeshExtension) {
  TempDir dir;
  dir.Write("meshes/tri.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const World w = LoadWorld(dir.Write(
      "u.urdf", Urdf("<link name=\"base\"><visual><geometry><mesh filename=\"meshes/tri.OBJ\"/>"
                     "</geometry></visual></link>")));
  ASSERT_EQ(w.meshes.size(), 1u);
  EXPECT_EQ(w.meshes[0].triangle_count(), 1u);
  EXPECT_NE(WarningWith(w, "upper-case mesh extension '.OBJ'"), "");
}

TEST(LenientTest, ZeroAxisOnFixedJointOnly) {
  TempDir dir;
  const World w = LoadWorld(
      dir.Write("f.urdf", Urdf(std::string(kLinks) + Joint("fixed", "<axis xyz=\"0 0 0\"/>"))));
  EXPECT_NE(WarningWith(w, "zero axis on a fixed joint"), "");
  const auto rev = dir.Write(
      "r.urdf",
      Urdf(std::string(kLinks) + Joint("revolute",
                                       "<axis xyz=\"0 0 0\"/><limit lower=\"0\" upper=\"1\" "
                                       "effort=\"1\" velocity=\"1\"/>")));
  ExpectInputError([&] { LoadWorld(rev); }, {"r.urdf", "joint[j].axis.xyz", "must not be zero"});
}

TEST(LenientTest, LimitWithoutEffortOrVelocity) {
  TempDir dir;
  const World w = LoadWorld(dir.Write(
      "l.urdf",
      Urdf(std::string(kLinks) +
           Joint("prismatic", "<axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"0.4\"/>"))));
  EXPECT_DOUBLE_EQ(w.joints[0].upper, 0.4);
  EXPECT_EQ(w.joints[0].effort, 0.0);
  EXPECT_NE(WarningWith(w, "without effort or velocity"), "");
  // Both given: no warning.
  const World full = LoadWorld(dir.Write(
      "g.urdf",
      Urdf(std::string(kLinks) + Joint("prismatic",
                                       "<axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"0.4\" "
                                       "effort=\"1\" velocity=\"1\"/>"))));
  EXPECT_TRUE(full.load_report.warnings.empty());
}

TEST(LenientTest, JointsBeforeLinks) {
  TempDir dir;
  const World w =
      LoadWorld(dir.Write("o.urdf", Urdf(Joint("fixed", "<origin xyz=\"0 0 1\"/>") + kLinks)));
  ASSERT_EQ(w.links.size(), 2u);
  EXPECT_EQ(w.links[0].name, "base");
  EXPECT_NE(WarningWith(w, "written before its link"), "");
}

TEST(LenientTest, NegativeZero) {
  TempDir dir;
  const World w = LoadWorld(dir.Write(
      "z.urdf", Urdf(std::string(kLinks) +
                     Joint("revolute",
                           "<axis xyz=\"0 0 1\"/><limit lower=\"-0.0\" upper=\"1\" effort=\"1\" "
                           "velocity=\"1\"/>"))));
  EXPECT_EQ(w.joints[0].lower, 0.0);
  EXPECT_FALSE(std::signbit(w.joints[0].lower));
  EXPECT_NE(WarningWith(w, "'-0' read as 0"), "");
}

TEST(LenientTest, InfoPrintsTheWarnings) {
  TempDir dir;
  const auto p =
      dir.Write("i.urdf", Urdf(std::string(kLinks) + Joint("fixed", "<origin xyz=\"0, 0, 1\"/>")));
  const std::string cmd = std::string(ARTICOVER_BIN) + " info " + p.string() + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  EXPECT_EQ(pclose(f), 0) << out;
  EXPECT_NE(out.find("warning: "), std::string::npos) << out;
  EXPECT_NE(out.find("comma-separated numbers '0, 0, 1' accepted"), std::string::npos) << out;
}

}  // namespace
}  // namespace articover
