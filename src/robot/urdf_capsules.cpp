#include "robot/urdf_capsules.h"

#include <tinyxml.h>

#include <cmath>
#include <locale>
#include <sstream>

namespace cspz::detail {
namespace {

// Three finite numbers separated by spaces; zeros when the attribute (or the origin) is absent,
// as urdfdom reads it.
Result<KDL::Vector> three_numbers(const TiXmlElement* e, const char* name, const std::string& where) {
  const char* text = e == nullptr ? nullptr : e->Attribute(name);
  if (text == nullptr) return KDL::Vector::Zero();
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double v[3];
  for (double& x : v) {
    if (!(in >> x) || !std::isfinite(x)) {
      return Status::invalid_argument(where + ": origin " + name + " \"" + text + "\" is not three finite numbers");
    }
  }
  std::string rest;
  if (in >> rest) {
    return Status::invalid_argument(where + ": origin " + name + " \"" + text + "\" is not three finite numbers");
  }
  return KDL::Vector(v[0], v[1], v[2]);
}

Result<double> number(const TiXmlElement& e, const char* name, const std::string& where) {
  double v = 0;
  if (e.QueryDoubleAttribute(name, &v) != TIXML_SUCCESS || !std::isfinite(v)) {
    return Status::invalid_argument(where + ": capsule " + name + " is not a finite number");
  }
  return v;
}

Result<CollisionShape> capsule_shape(const TiXmlElement& collision, const TiXmlElement& capsule,
                                     const std::string& where) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::kCapsule;
  CSPZ_ASSIGN_OR_RETURN(s.size[0], number(capsule, "radius", where));
  CSPZ_ASSIGN_OR_RETURN(s.size[1], number(capsule, "length", where));
  if (!(s.size[0] > 0)) return Status::invalid_argument(where + ": capsule radius must be positive");
  if (!(s.size[1] >= 0)) return Status::invalid_argument(where + ": capsule length must not be negative");
  const TiXmlElement* origin = collision.FirstChildElement("origin");
  CSPZ_ASSIGN_OR_RETURN(const KDL::Vector xyz, three_numbers(origin, "xyz", where));
  CSPZ_ASSIGN_OR_RETURN(const KDL::Vector rpy, three_numbers(origin, "rpy", where));
  s.origin = KDL::Frame(KDL::Rotation::RPY(rpy.x(), rpy.y(), rpy.z()), xyz);
  return s;
}

}  // namespace

Result<UrdfWithoutCapsules> take_urdf_capsules(const std::string& urdf_text) {
  UrdfWithoutCapsules out;
  TiXmlDocument doc;
  doc.Parse(urdf_text.c_str());
  if (doc.Error() || doc.RootElement() == nullptr) {
    // urdfdom reports what is wrong with it.
    out.urdf_text = urdf_text;
    return out;
  }
  bool taken = false;
  for (TiXmlElement* link = doc.RootElement()->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    const std::string where = std::string("link '") + (name == nullptr ? "" : name) + "'";
    for (TiXmlElement* c = link->FirstChildElement("collision"); c != nullptr;) {
      TiXmlElement* next = c->NextSiblingElement("collision");
      const TiXmlElement* geometry = c->FirstChildElement("geometry");
      const TiXmlElement* capsule = geometry == nullptr ? nullptr : geometry->FirstChildElement("capsule");
      if (capsule != nullptr) {
        CSPZ_ASSIGN_OR_RETURN(CollisionShape s, capsule_shape(*c, *capsule, where));
        out.shapes[name == nullptr ? "" : name].push_back(s);
        link->RemoveChild(c);
        taken = true;
      }
      c = next;
    }
  }
  if (!taken) {
    out.urdf_text = urdf_text;
    return out;
  }
  TiXmlPrinter printer;
  doc.Accept(&printer);
  out.urdf_text = printer.CStr();
  return out;
}

}  // namespace cspz::detail
