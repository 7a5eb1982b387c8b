#include "munes/eval/demo_run.hpp"

namespace munes::eval {

// building1's tour (stairs up, elevator down). The paper's example: the same
// spot on both floors, in the corridor between the stairwell (x 1-3.6 m)
// and the elevator (x 12.3 m), where the stairs take about as long as a ride
// with the car at hand (20.9 s against 22.5 s on the mapped map), so the
// car's floor decides. The tour's stops lie along the corridors walked.
DemoRun demo_run() {
  return {"building1", "tour", 1, "1:6,8", "2:6,8", {"1:7,8", "2:13,8", "1:30,8", "2:4,8"}};
}

}  // namespace munes::eval
