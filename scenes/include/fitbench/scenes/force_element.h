// The one seam through which everything but contact applies forces to the
// simulated robot: the drive, joint friction and limits, the joint springs, the
// F/T sensor's and the grasp's elastic elements, the spindle, a connector's latch
// and a test's external force. Like MuJoCo's passive-force stage, every element
// runs once per physics substep, in the order it was added to the Arm:
// beforeSubstep() applies its forces (joint torques, body wrenches) or sets up its
// constraint rows, which Bullet's solver then resolves with the contacts;
// afterSubstep() reads back what the element reports (deflections, impulses).
//
// A new element is a class deriving from ForceElement, added with Arm::addElement
// (scenes do this for their own, e.g. the latch) or in Arm::addRobotElements (the
// robot's own chain, scenes/src/arm_elements.cpp: docs/compliance.md shows the
// order and where a new one goes).
#pragma once

namespace fitbench::scenes {

class ForceElement {
 public:
  virtual ~ForceElement() = default;
  virtual const char* name() const = 0;
  virtual void beforeSubstep(double dt_s) = 0;
  virtual void afterSubstep(double /*dt_s*/) {}
};

}  // namespace fitbench::scenes
