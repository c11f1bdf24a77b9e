"""The paper's Fig. 8: the user, turning away from the table, bumps the arm with the body.

No hand ever grasps the robot, so every frame is unintentional: with the safety stop on the arm
stays stiff and its end effector moves about 2 cm; with it off the arm gives way to the push.
"""
import math

from demo.scenarios import Scenario
from demo.script import Script


def script(seed: int) -> Script:
    return (Script(seed)
            .at(0.0).stand_at((1.35, -0.95), yaw=math.pi).look_at("workpiece").mark("A")
            .at(1.5).look_away("right").mark("B")
            .at(2.5).bump("torso", "right_lower_forearm", duration=4.0).mark("C")
            .at(7.0).walk_to((1.45, -1.2)).mark("D")
            .end_at(10.0))


SCENARIO = Scenario("body_collision", "Body collision (paper Fig. 8)", script, build="male_p50")
