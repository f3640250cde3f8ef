"""BS2Action: semantic piecewise mapping from ARKit blendshapes to Hobbs motor commands."""

from singingbot.mapping.bs2action import BS2Action, load_mapping, retarget
from singingbot.mapping.config import MappingConfig, load_mapping_config
from singingbot.mapping.piecewise import PiecewiseLinear
from singingbot.mapping.slew import limit_slew

__all__ = [
    "BS2Action",
    "MappingConfig",
    "PiecewiseLinear",
    "limit_slew",
    "load_mapping",
    "load_mapping_config",
    "retarget",
]
