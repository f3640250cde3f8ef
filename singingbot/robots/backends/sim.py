"""the MuJoCo head (real time in a child process for perform/mirror; stepped per frame for play)"""

from singingbot.robots.backend import RobotBackend
from singingbot.robots.config_sim_head import SimHeadConfig
from singingbot.robots.sim_head import make_sim_head

PLUGIN = RobotBackend(config_class=SimHeadConfig, make=make_sim_head)
