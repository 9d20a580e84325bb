#include "binpick/kinematics/srdf.h"

#include <tinyxml.h>

#include <algorithm>

#include "binpick/core/error.h"
#include "kinematics/xml_text.h"

namespace binpick {

Srdf read_srdf(const std::string& path, const KinematicChain& chain) {
  const std::string text = kinematics_internal::read_xml_text(path);
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error()) {
    throw InputError(path, "line " + std::to_string(doc.ErrorRow()), std::string("malformed XML: ") + doc.ErrorDesc());
  }
  const TiXmlElement* root = doc.RootElement();
  if (!root || root->ValueStr() != "robot") throw InputError(path, "", "not an SRDF: the root element must be <robot>");
  Srdf srdf;
  srdf.source = path;
  if (const char* name = root->Attribute("name")) srdf.robot_name = name;
  const std::vector<std::string>& links = chain.urdf_links();
  for (const TiXmlElement* e = root->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    DisabledCollision d;
    d.line = e->Row();
    const std::string where = "line " + std::to_string(d.line);
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    if (!a || !b) throw InputError(path, where, "<disable_collisions> needs both link1 and link2");
    d.link1 = a;
    d.link2 = b;
    if (const char* r = e->Attribute("reason")) d.reason = r;
    for (const std::string* l : {&d.link1, &d.link2}) {
      if (std::find(links.begin(), links.end(), *l) == links.end()) {
        throw InputError(path, where, "link '" + *l + "' is not in " + chain.source() + " (the SRDF is for another robot?)");
      }
    }
    srdf.disabled.push_back(std::move(d));
  }
  return srdf;
}

}  // namespace binpick
