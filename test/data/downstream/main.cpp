#include <iostream>
#include "vertebra/model/robot_model.h"
int main() {
  auto m = vertebra::LoadRobot("spot_articulated");
  if (!m.ok()) { std::cerr << m.status().message() << "\n"; return 1; }
  std::cout << (*m)->id() << " " << (*m)->total_mass() << "\n";
}
