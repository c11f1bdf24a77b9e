"""The paper's Fig. 8: the user, turning away from the table, bumps the arm with the body.

No hand ever grasps the robot, so every frame is unintentional: with the safety stop on the arm
stays stiff and its end effector moves about 2 cm; with it off the arm gives way to the push.
"""
import math

from demo.recording.scenario_metrics import BODY_COLLISION
from demo.scenarios import Scenario
from demo.script import Script


def script(seed: int) -> Script:
    return (Script(seed)
            .at(0.0).stand_at((1.25, -0.45), yaw=math.pi).look_at("workpiece").mark("A")
            .at(1.0).walk_to((1.0, -0.38), speed=0.5).mark("B")
            .at(2.0).look_away("right").bump("torso", "right_wrist", duration=6.0, push_m=0.15,
                                             force_n=60.0).mark("C")
            .at(8.0).walk_to((1.3, -0.6), speed=0.5).mark("D")
            .end_at(10.0))


SCENARIO = Scenario("body_collision", "Body collision (paper Fig. 8)", script, build="female_p50",
                    metrics=BODY_COLLISION)
