"""The paper's Fig. 7: guiding the tool along the workpiece, then pushing on while looking away.

A the user stands beside the robot; B grabs the arm; C guides the tool along the workpiece while
watching it, with two brief gaze switches to the screen (t = 3.1 s and 10.1 s, which the 1 s
smoothing must hide); D looks away but keeps pushing toward the workpiece; E looks back and
takes the tool up and away again. Case 1 stiffens from D and the tool never touches the
workpiece; Case 2 follows the push into it.
"""
import math

from demo.recording.scenario_metrics import DISTRACTED_GUIDANCE
from demo.scenarios import Scenario
from demo.script import Script

ALONG = (0.012, 0.0, 0.0)    # guiding speed (m/s): the tool runs along the workpiece's length
LIFT = (-0.01, 0.0, 0.035)   # after E: the user takes the tool up and back


def script(seed: int) -> Script:
    return (Script(seed)
            .at(0.0).stand_at((1.2, -0.3), yaw=math.radians(-171)).look_at("tool_tip").mark("A")
            .at(0.6).reach("right", "right_wrist", duration=1.2)
            .at(2.0).grasp("right").mark("B")
            .at(2.4).look_at("workpiece").guide("right", velocity=ALONG, duration=9.0).mark("C")
            .at(3.1).glance("tool_tip", duration=0.35)
            .at(10.1).glance("tool_tip", duration=0.35)
            .at(11.5).look_away(1.0).guide("right", toward="workpiece", speed=0.05, duration=4.0).mark("D")
            .at(15.5).look_at("workpiece").mark("E")
            .at(15.6).guide("right", velocity=LIFT, duration=2.5)
            .at(18.5).release("right")
            .end_at(20.0))


SCENARIO = Scenario("distracted_guidance", "Distracted guidance (paper Fig. 7)", script, build="male_p50",
                    metrics=DISTRACTED_GUIDANCE)
