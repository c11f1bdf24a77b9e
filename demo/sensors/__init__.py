"""The sensor layer: every stream the robot reads passes through a chain before perception.

Four streams (:data:`STREAMS`): the touch pads, the camera frame, the pose detections and the gaze
estimate. Each reading carries its stream, a sequence number and a capture time
(:class:`~demo.sensors.stream.Reading`); a :class:`~demo.sensors.stream.SensorChain` passes it
through the faults asked for (by name and time window, :mod:`demo.sensors.faults`), so a fault
joins a stream without touching the code that produces or consumes it.
"""
from .stream import STREAMS, Fault, Reading, SensorChain, SensorSuite

__all__ = ["STREAMS", "Fault", "Reading", "SensorChain", "SensorSuite"]
