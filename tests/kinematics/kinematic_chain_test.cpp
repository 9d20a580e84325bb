#include "binpick/kinematics/kinematic_chain.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <limits>

#include "binpick/core/error.h"
#include "kinematics/test_util.h"

namespace binpick {
namespace {

using test::kr30_urdf;
using test::kr5_urdf;
using test::write_scratch;

constexpr double kDeg = M_PI / 180.0;

// The KR 5 sixx R650 composed by hand from its published dimensions and KUKA's axis
// directions, without the URDF: A1 about -z at the base, A2 at (a1, 0, c1), A3 c2 along
// the upper arm, the A4 axis -a2 above it, the wrist c3 along the forearm, the flange c4
// further, flange z along the forearm.
Pose kr5_by_hand(const JointVector& q) {
  const double a1 = 0.075, a2 = -0.090, c1 = 0.335, c2 = 0.270, c3 = 0.295, c4 = 0.080;
  using Eigen::AngleAxisd;
  using Eigen::Translation3d;
  using Eigen::Vector3d;
  const Pose T = Pose(AngleAxisd(-q[0], Vector3d::UnitZ())) * Translation3d(a1, 0, c1) *
                 AngleAxisd(q[1], Vector3d::UnitY()) * Translation3d(c2, 0, 0) * AngleAxisd(q[2], Vector3d::UnitY()) *
                 Translation3d(0, 0, -a2) * AngleAxisd(-q[3], Vector3d::UnitX()) * Translation3d(c3, 0, 0) *
                 AngleAxisd(q[4], Vector3d::UnitY()) * Translation3d(c4, 0, 0) * AngleAxisd(-q[5], Vector3d::UnitX()) *
                 AngleAxisd(M_PI / 2, Vector3d::UnitY());
  return T;
}

TEST(KinematicChain, LoadsKr5WithPublishedLimits) {
  const KinematicChain c = KinematicChain::from_urdf(kr5_urdf());
  EXPECT_EQ(c.dof(), 6);
  EXPECT_EQ(c.base_link(), "base_link");
  EXPECT_EQ(c.tip_link(), "flange");
  ASSERT_EQ(c.links().size(), 8u);
  EXPECT_EQ(c.links()[1].name, "link_1");
  EXPECT_EQ(c.links()[7].name, "flange");
  const double lower[6] = {-170, -190, -119, -190, -120, -358};
  const double upper[6] = {170, 45, 165, 190, 120, 358};
  const double speed[6] = {375, 300, 375, 410, 410, 660};
  for (int i = 0; i < 6; ++i) {
    const JointInfo& j = c.joints()[static_cast<size_t>(i)];
    EXPECT_EQ(j.name, "joint_a" + std::to_string(i + 1));
    EXPECT_NEAR(j.lower, lower[i] * kDeg, 1e-12);
    EXPECT_NEAR(j.upper, upper[i] * kDeg, 1e-12);
    EXPECT_NEAR(j.max_velocity, speed[i] * kDeg, 1e-12);
    EXPECT_EQ(j.max_acceleration, 0.0);
  }
  for (size_t i = 0; i + 1 < c.links().size(); ++i) {
    EXPECT_FALSE(c.links()[i].collision.empty()) << c.links()[i].name << " has no collision shapes";
  }
  EXPECT_TRUE(c.warnings().empty());
}

TEST(KinematicChain, Kr30LimitsAndSpeeds) {
  const KinematicChain c = KinematicChain::from_urdf(kr30_urdf());
  ASSERT_EQ(c.dof(), 6);
  const double lower[6] = {-185, -135, -120, -350, -119, -350};
  const double upper[6] = {185, 35, 158, 350, 119, 350};
  const double speed[6] = {140, 126, 140, 260, 245, 322};
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(c.joints()[i].lower, lower[i] * kDeg, 1e-12);
    EXPECT_NEAR(c.joints()[i].upper, upper[i] * kDeg, 1e-12);
    EXPECT_NEAR(c.joints()[i].max_velocity, speed[i] * kDeg, 1e-12);
  }
}

TEST(KinematicChain, FkMatchesHandComposedTransforms) {
  const KinematicChain c = KinematicChain::from_urdf(kr5_urdf());
  std::mt19937_64 rng(7);
  for (int k = 0; k < 1000; ++k) {
    const JointVector q = random_configuration(c, rng);
    const Pose a = c.fk(q), b = kr5_by_hand(q);
    ASSERT_LT(translation_distance(a, b), 1e-12) << test::format_q(q);
    ASSERT_LT(rotation_distance(a, b), 1e-12) << test::format_q(q);
  }
}

TEST(KinematicChain, HomePoseFromDimensions) {
  // A2 = -90 deg, A3 = +90 deg: upper arm vertical, forearm horizontal; the flange sits at
  // x = a1 + c3 + c4, z = c1 + c2 - a2, its z axis pointing forward.
  const KinematicChain c = KinematicChain::from_urdf(kr5_urdf());
  JointVector q = JointVector::Zero(6);
  q[1] = -M_PI / 2;
  q[2] = M_PI / 2;
  const Pose p = c.fk(q);
  EXPECT_NEAR(p.translation().x(), 0.075 + 0.295 + 0.080, 1e-12);
  EXPECT_NEAR(p.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(p.translation().z(), 0.335 + 0.270 + 0.090, 1e-12);
  EXPECT_NEAR(p.linear().col(2).x(), 1.0, 1e-12);
}

TEST(KinematicChain, LinkPosesEndAtTipAndStartAtBase) {
  const KinematicChain c = KinematicChain::from_urdf(kr30_urdf());
  std::mt19937_64 rng(3);
  const JointVector q = random_configuration(c, rng);
  std::vector<Pose> poses;
  c.link_poses(q, &poses);
  ASSERT_EQ(poses.size(), c.links().size());
  EXPECT_LT(translation_distance(poses.front(), Pose::Identity()), 1e-15);
  EXPECT_LT(translation_distance(poses.back(), c.fk(q)), 1e-12);
  EXPECT_LT(rotation_distance(poses.back(), c.fk(q)), 1e-12);
  // link_1 turns about the A1 axis only: its origin stays at the base.
  EXPECT_LT(poses[1].translation().norm(), 1e-12);
  // link_2's origin is the A2 axis: c1 = 0.815 above the base, a1 = 0.35 out.
  EXPECT_NEAR(poses[2].translation().z(), 0.815, 1e-12);
  EXPECT_NEAR(poses[2].translation().head<2>().norm(), 0.350, 1e-12);
}

TEST(KinematicChain, JacobianMatchesFiniteDifferences) {
  const KinematicChain c = KinematicChain::from_urdf(kr5_urdf());
  std::mt19937_64 rng(11);
  const JointVector q = random_configuration(c, rng);
  const auto J = c.jacobian(q);
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    JointVector qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Pose p = c.fk(qp), m = c.fk(qm);
    const Eigen::Vector3d v = (p.translation() - m.translation()) / (2 * h);
    const Eigen::AngleAxisd w(p.linear() * m.linear().transpose());
    const Eigen::Vector3d omega = w.angle() * w.axis() / (2 * h);
    EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-8) << "joint " << i;
    EXPECT_LT((J.col(i).tail<3>() - omega).norm(), 1e-8) << "joint " << i;
  }
}

TEST(KinematicChain, WithinLimits) {
  const KinematicChain c = KinematicChain::from_urdf(kr5_urdf());
  JointVector q = JointVector::Zero(6);
  EXPECT_TRUE(c.within_limits(q));
  q[1] = 46 * kDeg;  // A2 upper limit is +45 deg
  EXPECT_FALSE(c.within_limits(q));
  q[1] = 45 * kDeg + 1e-10;
  EXPECT_TRUE(c.within_limits(q));
  EXPECT_FALSE(c.within_limits(q, 0.0));
  q[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.within_limits(q));
  EXPECT_FALSE(c.within_limits(JointVector::Zero(5)));
}

TEST(KinematicChain, RandomConfigurationIsSeededAndWithinLimits) {
  const KinematicChain c = KinematicChain::from_urdf(kr30_urdf());
  std::mt19937_64 a(42), b(42), other(43);
  for (int k = 0; k < 200; ++k) {
    const JointVector qa = random_configuration(c, a);
    EXPECT_TRUE(c.within_limits(qa, 0.0));
    EXPECT_EQ(qa, random_configuration(c, b));
    if (k == 0) {
      EXPECT_NE(qa, random_configuration(c, other));
    }
  }
}

TEST(KinematicChain, ExplicitBaseAndTip) {
  const KinematicChain c = KinematicChain::from_urdf(kr5_urdf(), "link_2", "link_5");
  EXPECT_EQ(c.dof(), 3);  // A3, A4, A5
  EXPECT_EQ(c.joints().front().name, "joint_a3");
  EXPECT_EQ(c.links().size(), 4u);
  // At zero: A5's frame lies c2 forward, -a2 up and c3 forward from A2.
  const Pose p = c.fk(JointVector::Zero(3));
  EXPECT_NEAR(p.translation().x(), 0.270 + 0.295, 1e-12);
  EXPECT_NEAR(p.translation().z(), 0.090, 1e-12);
}

TEST(KinematicChain, ContinuousAndPrismaticJoints) {
  const std::string path = write_scratch("mixed.urdf", R"(<?xml version="1.0"?>
<robot name="mixed">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.5" velocity="0.2" effort="1"/></joint>
</robot>)");
  const KinematicChain c = KinematicChain::from_urdf(path);
  ASSERT_EQ(c.dof(), 2);
  EXPECT_TRUE(std::isinf(c.joints()[0].lower));
  EXPECT_EQ(c.joints()[1].type, JointType::kPrismatic);
  JointVector q(2);
  q << M_PI / 2, 0.25;
  const Pose p = c.fk(q);
  EXPECT_NEAR(p.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(p.translation().y(), 1.0, 1e-12);
  EXPECT_NEAR(p.translation().z(), 0.25, 1e-12);
  std::mt19937_64 rng(1);
  for (int k = 0; k < 50; ++k) {
    const JointVector r = random_configuration(c, rng);
    EXPECT_LE(std::abs(r[0]), M_PI);
    EXPECT_TRUE(c.within_limits(r));
  }
}

TEST(KinematicChain, UnresolvedCollisionMeshIsAnErrorOrWithPermissionAWarning) {
  const std::string path = write_scratch("mesh.urdf", R"(<?xml version="1.0"?>
<robot name="m">
  <link name="a"><collision><geometry><mesh filename="package://nowhere/a.stl"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>)");
  try {
    KinematicChain::from_urdf(path);
    ADD_FAILURE() << "an unresolved mesh must be an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(e.where().find("link 'a'"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("package 'nowhere'"), std::string::npos) << e.what();
  }
  UrdfOptions o;
  o.allow_missing_meshes = true;
  const KinematicChain c = KinematicChain::from_urdf(path, o);
  ASSERT_EQ(c.warnings().size(), 1u);
  EXPECT_NE(c.warnings()[0].find("a.stl"), std::string::npos);
  EXPECT_NE(c.warnings()[0].find(path), std::string::npos);
  ASSERT_EQ(c.missing_meshes().size(), 1u);
  EXPECT_EQ(c.missing_meshes()[0].link, "a");
  EXPECT_TRUE(c.links()[0].collision.empty());
  ASSERT_EQ(c.links()[1].collision.size(), 1u);
  EXPECT_NEAR(std::get<Sphere>(c.links()[1].collision[0].shape).radius, 0.05, 1e-15);
  EXPECT_NEAR(c.links()[1].collision[0].parent_from_shape.translation().z(), 0.1, 1e-15);
  // Kinematics only: meshes are not even looked for.
  o.allow_missing_meshes = false;
  o.load_meshes = false;
  EXPECT_TRUE(KinematicChain::from_urdf(path, o).warnings().empty());
}

// --- bad input: every message names the file -------------------------------------------

void expect_input_error(const std::string& path, const std::string& base, const std::string& tip,
                        const std::string& fragment) {
  try {
    KinematicChain::from_urdf(path, base, tip);
    ADD_FAILURE() << "expected InputError for " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << "message: " << msg;
  }
}

const char* kTwoJoints = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="%s"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    <limit lower="%s" upper="1" velocity="1" effort="1"/></joint>
</robot>)";

std::string two_joints(const std::string& origin, const std::string& lower) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, kTwoJoints, origin.c_str(), lower.c_str());
  return buf;
}

TEST(KinematicChainBadInput, MissingFile) {
  expect_input_error(test::source_path("robots/no_such_robot.urdf"), "", "", "no such file");
}

TEST(KinematicChainBadInput, EmptyFile) { expect_input_error(write_scratch("empty.urdf", "\n"), "", "", "empty"); }

TEST(KinematicChainBadInput, MalformedXmlNamesTheLine) {
  expect_input_error(write_scratch("bad.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"x\">\n  <link name=\"a\">\n</robot"),
                     "", "", "line 4: malformed XML");
}

TEST(KinematicChainBadInput, NotAUrdf) {
  expect_input_error(write_scratch("notes.urdf", "<notes><note>hi</note></notes>"), "", "", "not a valid URDF");
}

TEST(KinematicChainBadInput, NanInOrigin) {
  expect_input_error(write_scratch("nan.urdf", two_joints("0 nan 0", "-1")), "", "", "");
}

TEST(KinematicChainBadInput, InfInLimit) {
  // Whatever urdfdom makes of "inf", it must not become a joint limit.
  expect_input_error(write_scratch("inf.urdf", two_joints("0 0 0", "-inf")), "", "", "");
}

TEST(KinematicChainBadInput, LowerAboveUpper) {
  expect_input_error(write_scratch("lim.urdf", two_joints("0 0 0", "2")), "", "", "joint 'j2'");
}

// Unit mistakes in an otherwise valid URDF: the bundled KR 5 with one value changed.
std::string kr5_with(const std::string& from, const std::string& to) {
  std::string text = test::read_file(kr5_urdf());
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(KinematicChainBadInput, MillimetresInsteadOfMetres) {
  expect_input_error(write_scratch("mm.urdf", kr5_with("<origin xyz=\"0.075 0 0.335\"", "<origin xyz=\"75 0 335\"")),
                     "", "", "joint 'joint_a2' origin");
}

TEST(KinematicChainBadInput, DegreesInsteadOfRadians) {
  expect_input_error(write_scratch("deg.urdf", kr5_with("upper=\"0.7853981633974483\"", "upper=\"45\"")), "", "",
                     "degrees instead of radians");
}

TEST(KinematicChainBadInput, DegreesPerSecond) {
  expect_input_error(write_scratch("dps.urdf", kr5_with("velocity=\"5.235987755982989\"", "velocity=\"300\"")), "",
                     "", "joint 'joint_a2' limit");
}

TEST(KinematicChainBadInput, CollisionBoxInMillimetres) {
  expect_input_error(write_scratch("box.urdf", kr5_with("<box size=\"0.32 0.32 0.05\"/>", "<box size=\"320 320 50\"/>")),
                     "", "", "link 'base_link'");
}

TEST(KinematicChainBadInput, UnknownTipLink) {
  expect_input_error(kr5_urdf(), "", "tool_9", "tip link 'tool_9'");
}

TEST(KinematicChainBadInput, UnknownBaseLink) {
  expect_input_error(kr5_urdf(), "world", "", "base link 'world'");
}

TEST(KinematicChainBadInput, NoChainBetweenBaseAndTip) {
  expect_input_error(kr5_urdf(), "link_4", "link_2", "no chain");
}

TEST(KinematicChainBadInput, SeveralLeaves) {
  const std::string path = write_scratch("tree.urdf", R"(<?xml version="1.0"?>
<robot name="tree">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j2" type="fixed"><parent link="a"/><child link="c"/></joint>
</robot>)");
  expect_input_error(path, "", "", "several leaves");
  EXPECT_EQ(KinematicChain::from_urdf(path, "", "c").dof(), 0);  // naming the tip resolves it
}

TEST(KinematicChainBadInput, FloatingJointOnChain) {
  const std::string path = write_scratch("float.urdf", R"(<?xml version="1.0"?>
<robot name="f">
  <link name="a"/><link name="b"/>
  <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint>
</robot>)");
  expect_input_error(path, "", "", "joint 'free'");
}

TEST(KinematicChainBadInput, ZeroAxis) {
  const std::string path = write_scratch("axis.urdf", R"(<?xml version="1.0"?>
<robot name="z">
  <link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>)");
  expect_input_error(path, "", "", "joint 'j'");
}

}  // namespace
}  // namespace binpick

namespace binpick {
namespace {

// 120,000 nested elements overflowed TinyXML's stack; refused before it parses.
TEST(KinematicChainBadInput, DeeplyNestedXmlIsRefusedBeforeParsing) {
  std::string text = "<?xml version=\"1.0\"?>\n<robot name=\"deep\">\n<link name=\"a\"/>\n";
  for (int i = 0; i < 120000; ++i) text += "<x>";
  for (int i = 0; i < 120000; ++i) text += "</x>";
  text += "\n</robot>\n";
  expect_input_error(write_scratch("deep.urdf", text), "", "", "line 4: XML nested more than 32 levels deep");
}

// A cycle of joints beside the root's tree passed urdfdom: every link has a parent but
// one, so it found a root and never looked at the rest.
TEST(KinematicChainBadInput, LinkThatIsItsOwnAncestorIsRefused) {
  const std::string path = write_scratch("cycle.urdf", R"(<?xml version="1.0"?>
<robot name="cycle">
  <link name="base"/><link name="tool"/><link name="b"/><link name="c"/>
  <joint name="j0" type="revolute"><parent link="base"/><child link="tool"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j1" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint>
</robot>)");
  expect_input_error(path, "", "", "not connected to the root link 'base'");
  expect_input_error(path, "", "", "a link that is its own ancestor");
}

// (1e308, 1e308, 0) has an infinite norm: normalised naively it became a zero axis.
TEST(KinematicChain, HugeButFiniteAxisKeepsItsDirection) {
  const KinematicChain c = KinematicChain::from_urdf(write_scratch("huge_axis.urdf", R"(<?xml version="1.0"?>
<robot name="h">
  <link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="1e308 1e308 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>)"));
  const Pose p = c.fk(JointVector::Constant(1, M_PI));
  // A half turn about (1, 1, 0)/sqrt(2) maps x to y.
  EXPECT_NEAR((p.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace binpick
