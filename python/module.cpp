// The Python module cspz: numpy arrays in and out of the cspz library (doc/python.md).
#include "bindings.h"
#include "cspz/robot.h"

PYBIND11_MODULE(cspz, m) {
  m.doc() =
      "cspz: compressed robot configuration spaces (a weight field and a forbidden mask over a grid of joint "
      "angles in degrees). cspz.sample a robot, cspz.compress numpy arrays into a .cspz file, cspz.open it and "
      "ask the Map for values and free-ness of batches of configurations.";
  // Files whose mask is analytic are read by rerunning the robot model stored in them.
  cspz::install_robot_models();
  cspz::python::bind_errors(m);
  cspz::python::bind_map(m);
  cspz::python::bind_compress(m);
  cspz::python::bind_sample(m);
}
