// The inchworm written as URDF (see robot.h for the frame conventions).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cspz/robot.h"

namespace cspz {
namespace {

// The shortest decimal that reads back as exactly v.
std::string num(double v) {
  char buf[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// Point masses m1 at x1 and m2 at x2 on a link's x axis, as URDF's mass, centre and inertia
// about the centre.
std::string inertial(double m1, double x1, double m2, double x2) {
  const double m = m1 + m2;
  const double c = m > 0 ? (m1 * x1 + m2 * x2) / m : 0.0;
  const double i = m1 * (x1 - c) * (x1 - c) + m2 * (x2 - c) * (x2 - c);
  return "    <inertial>\n      <origin xyz=\"" + num(c) + " 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"" + num(m) +
         "\"/>\n      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"" + num(i) + "\" iyz=\"0\" izz=\"" + num(i) +
         "\"/>\n    </inertial>\n";
}

std::string sphere(double x, double r) {
  return "    <collision>\n      <origin xyz=\"" + num(x) +
         " 0 0\" rpy=\"0 0 0\"/>\n      <geometry><sphere radius=\"" + num(r) + "\"/></geometry>\n    </collision>\n";
}

}  // namespace

std::string inchworm_urdf(const InchwormParams& p) {
  const double L = p.link_length, r = p.radius;
  const double deg = 3.14159265358979323846 / 180.0;
  std::string s = "<?xml version=\"1.0\"?>\n<!-- The cspz inchworm climber (doc/design.md), " +
                  std::to_string(p.links) +
                  " links, in the x-z plane (z up). Each capsule is a cylinder plus two end spheres. -->\n"
                  "<robot name=\"inchworm_" +
                  std::to_string(p.links) + "\">\n  <link name=\"foot\"/>\n";
  for (int k = 1; k <= p.links; ++k) {
    const std::string parent = k == 1 ? "foot" : "link_" + std::to_string(k - 1);
    s += "  <joint name=\"joint_" + std::to_string(k) + "\" type=\"revolute\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"link_" + std::to_string(k) + "\"/>\n    <origin xyz=\"" +
         num(k == 1 ? p.joint1_x : L) + " 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 -1 0\"/>\n    <limit lower=\"" +
         num(p.joint_min_deg * deg) + "\" upper=\"" + num(p.joint_max_deg * deg) +
         "\" effort=\"10\" velocity=\"1\"/>\n  </joint>\n";
    // The servo of joint k + 1 sits at this link's far end; the last link's end mass is the foot.
    s += "  <link name=\"link_" + std::to_string(k) + "\">\n" +
         inertial(p.link_mass, L / 2, k < p.links ? p.servo_mass : 0.0, L) + "    <collision>\n      <origin xyz=\"" +
         num(L / 2) + " 0 0\" rpy=\"0 1.5707963267948966 0\"/>\n      <geometry><cylinder radius=\"" + num(r) +
         "\" length=\"" + num(L) + "\"/></geometry>\n    </collision>\n" + sphere(0, r) + sphere(L, r) + "  </link>\n";
  }
  s += "  <joint name=\"free_foot_joint\" type=\"fixed\">\n    <parent link=\"link_" + std::to_string(p.links) +
       "\"/>\n    <child link=\"free_foot\"/>\n    <origin xyz=\"" + num(L) + " 0 0\" rpy=\"0 0 0\"/>\n  </joint>\n" +
       "  <link name=\"free_foot\">\n" + inertial(p.foot_mass, 0, 0, 0) + "  </link>\n</robot>\n";
  return s;
}

}  // namespace cspz
