"""the simulated MuJoCo head

In real time (``perform``, ``mirror``) its physics runs in a child process; stepped one frame per command in the
caller's process with ``SimHeadConfig(realtime=False)`` (``play``, ``calibrate``, ``latency``, ``dataset``).
"""

from singingbot.robots.backend import RobotBackend
from singingbot.robots.sim_head import make_sim_head
from singingbot.sim.head_config import SimHeadConfig

PLUGIN = RobotBackend(config_class=SimHeadConfig, make=make_sim_head)
