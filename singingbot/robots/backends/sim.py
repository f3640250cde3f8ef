"""the simulated MuJoCo head

In real time (``perform``, ``mirror``) its physics runs in a child process; stepped one frame per command in the
caller's process with ``SimHeadConfig(realtime=False)`` (``play``, ``calibrate``, ``latency``, ``dataset``).
"""

from singingbot.robots.backend import RobotBackend
from singingbot.robots.config_sim_head import SimHeadConfig
from singingbot.robots.sim_head import make_sim_head

PLUGIN = RobotBackend(config_class=SimHeadConfig, make=make_sim_head)
