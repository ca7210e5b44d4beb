#include "cspz/srdf.h"

#include <tinyxml.h>

#include <algorithm>
#include <string>

#include "robot/urdf_chain.h"

namespace cspz {

Result<SrdfPairs> read_srdf_pairs(const UrdfRobotSpec& spec, std::string_view srdf_text) {
  TiXmlDocument doc;
  doc.Parse(std::string(srdf_text).c_str());
  if (doc.Error()) {
    return Status::invalid_argument("the SRDF is not XML: " + std::string(doc.ErrorDesc()) + " (line " +
                                    std::to_string(doc.ErrorRow()) + ")");
  }
  const TiXmlElement* root = doc.RootElement();
  if (root == nullptr || root->ValueStr() != "robot") {
    return Status::invalid_argument("the SRDF's root element is not <robot>");
  }
  CSPZ_ASSIGN_OR_RETURN(const std::shared_ptr<urdf::ModelInterface> model, detail::parse_urdf(spec.urdf_text));
  CSPZ_ASSIGN_OR_RETURN(const auto path, detail::chain_path(*model, spec.base_link, spec.tip_link));
  auto on_chain = [&](const std::string& link) {
    return std::any_of(path.begin(), path.end(), [&](const auto& l) { return l->name == link; });
  };

  SrdfPairs out;
  for (const TiXmlElement* e = root->FirstChildElement("disable_collisions"); e != nullptr;
       e = e->NextSiblingElement("disable_collisions")) {
    const char* link1 = e->Attribute("link1");
    const char* link2 = e->Attribute("link2");
    if (link1 == nullptr || link2 == nullptr) {
      return Status::invalid_argument("the SRDF's disable_collisions element at line " + std::to_string(e->Row()) +
                                      " lacks link1 or link2");
    }
    const char* reason = e->Attribute("reason");
    SrdfDisabledPair pair{link1, link2, reason == nullptr ? "" : reason};
    for (const std::string& link : {pair.link1, pair.link2}) {
      if (!model->getLink(link)) {
        return Status::not_found("the SRDF's disable_collisions at line " + std::to_string(e->Row()) + " names link '" +
                                 link + "', which the URDF lacks");
      }
    }
    const std::string off = !on_chain(pair.link1) ? pair.link1 : pair.link2;
    if (on_chain(off)) {
      out.kept.push_back(std::move(pair));
    } else {
      out.ignored.push_back({std::move(pair), "link '" + off + "' is not on the chain from '" + spec.base_link +
                                                  "' to '" + spec.tip_link + "'"});
    }
  }
  return out;
}

}  // namespace cspz
