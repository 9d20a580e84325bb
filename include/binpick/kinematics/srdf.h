// The part of a MoveIt SRDF that binpick uses: the link pairs whose collisions are never
// checked (<disable_collisions link1="..." link2="..." reason="..."/>). Given in a cell
// (robot.srdf), these pairs replace the sampled guess for the robot's own links; pairs
// with binpick's tool are still classified by sampling, since the SRDF does not know it.
//
//   const KinematicChain robot = KinematicChain::from_urdf("support/urdf/r.urdf");
//   const Srdf srdf = read_srdf("support/config/r.srdf", robot);
#pragma once

#include <string>
#include <vector>

#include "binpick/kinematics/kinematic_chain.h"

namespace binpick {

struct DisabledCollision {
  std::string link1, link2;
  std::string reason;  // "Adjacent", "Never", "Default", ... as written
  int line = 0;
};

struct Srdf {
  std::string source;
  std::string robot_name;
  std::vector<DisabledCollision> disabled;
};

// Throws InputError naming the file and line: missing or malformed file, a root that is
// not <robot>, a pair without both links, a link the URDF does not have. A robot name
// different from the URDF's is accepted (vendors rename) but left in the result.
Srdf read_srdf(const std::string& path, const KinematicChain& chain);

}  // namespace binpick
