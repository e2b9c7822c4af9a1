"""wrenchwalk: stable walking patterns for biped robots on uneven terrain.

Contact wrench cones with exact friction cones and their certified distance and ray queries
(batched over numpy arrays), static CoM domains, URDF kinematics, and the walking-pattern
generator of Zheng, Lin, Manocha, Adiwahono & Chew with its auditor and physics replay. Each
answer is the one the ``wrenchwalk`` command line gives for the same input.
"""

from ._native import (
    BUILT_IN,
    Contacts,
    Pattern,
    Robot,
    WrenchCone,
    __version__,
    check,
    pose_matrix,
    replay,
    static_domain,
    walk,
    walk_many,
)

__all__ = [
    "BUILT_IN",
    "Contacts",
    "Pattern",
    "Robot",
    "WrenchCone",
    "__version__",
    "check",
    "pose_matrix",
    "replay",
    "static_domain",
    "walk",
    "walk_many",
]
